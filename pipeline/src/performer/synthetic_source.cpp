#include "reachlab/pipeline/performer/synthetic_source.h"

#include <cmath>
#include <filesystem>
#include <sstream>
#include <stdexcept>
#include <string>

#include "reachlab/pipeline/performer/bvh.h"
#include "reachlab/pipeline/sources/frame_source_spec.h"

namespace reachlab::pipeline {
namespace {

const SyntheticSourceOptions& validated(const SyntheticSourceOptions& o) {
  if (!(o.frame_rate > 0.0 && o.frame_rate <= 1000.0))
    throw std::invalid_argument("synthetic source: frame rate must be in (0, 1000] frames per second");
  if (!(o.seconds >= 0.0) || !std::isfinite(o.seconds))
    throw std::invalid_argument("synthetic source: seconds must be a non-negative number");
  if (!(o.empty_seconds >= 0.0 && o.empty_seconds <= 3600.0))
    throw std::invalid_argument("synthetic source: empty_seconds must be in [0, 3600]");
  return o;
}

}  // namespace

GroundTruth groundTruthOf(const PerformerModel& model, const PerformerPose& pose,
                          const StereoCalibration& rig) {
  GroundTruth truth;
  truth.p_W = jointCentres(model, pose);
  truth.com_W = centreOfMass(model, pose);
  for (std::size_t j = 0; j < ik::kJointCount; ++j) {
    truth.left_px[j] = projectLeft(rig, truth.p_W[j]);
    truth.right_px[j] = projectRight(rig, truth.p_W[j]);
  }
  return truth;
}

SyntheticSource::SyntheticSource(const SyntheticSourceOptions& options)
    : SyntheticSource(options, makeMotion(validated(options))) {}

SyntheticSource::SyntheticSource(const SyntheticSourceOptions& options,
                                 std::unique_ptr<PerformerMotion> motion)
    : m_options(validated(options)),
      m_model(makePerformerModel(motion ? motion->subjectHeight() : options.subject_height)),
      m_motion(std::move(motion)),
      m_rig(makeStereoRig(options.rig)),
      m_renderer(m_model, m_rig, options.appearance),
      m_pose(calibrationPose(m_model)) {
  if (!m_motion) throw std::invalid_argument("synthetic source: no motion given");
}

std::int64_t SyntheticSource::emptyFrameCount() const {
  return static_cast<std::int64_t>(std::floor(m_options.empty_seconds * m_options.frame_rate + 1e-9));
}

std::int64_t SyntheticSource::frameCount() const {
  const double seconds =
      m_options.seconds > 0.0 ? m_options.seconds : (m_options.loop ? -1.0 : m_motion->duration());
  if (seconds < 0.0) return -1;
  return emptyFrameCount() + static_cast<std::int64_t>(std::floor(seconds * m_options.frame_rate + 1e-9)) + 1;
}

double SyntheticSource::motionTime(std::int64_t index) const {
  const double t = static_cast<double>(index - emptyFrameCount()) / m_options.frame_rate;
  const double duration = m_motion->duration();
  return m_options.loop && duration > 0.0 ? std::fmod(t, duration) : t;
}

GroundTruth SyntheticSource::truthAtFrame(std::int64_t index) const {
  const std::int64_t count = frameCount(), empty = emptyFrameCount();
  if (index < empty || (count >= 0 && index >= count))
    throw std::invalid_argument("synthetic source: frame " + std::to_string(index) + " is not in '" +
                                m_motion->name() + "' (the performer is in frames " + std::to_string(empty) +
                                " to " + std::to_string(count - 1) + ")");
  PerformerPose pose;
  m_motion->evaluate(motionTime(index), pose);
  return groundTruthOf(m_model, pose, m_rig);
}

SourceStatus SyntheticSource::next(StereoFrame& frame) {
  const std::int64_t count = frameCount();
  if (count >= 0 && m_index >= count) {
    return {SourceState::EndOfStream, "synthetic: end of motion '" + m_motion->name() + "'"};
  }
  const double t = static_cast<double>(m_index) / m_options.frame_rate;
  if (m_index < emptyFrameCount()) {
    m_renderer.renderEmpty(m_index, frame.left, frame.right);
    frame.truth.reset();
    frame.index = m_index;
    frame.t_s = t;
    ++m_index;
    return {};
  }
  m_motion->evaluate(motionTime(m_index), m_pose);
  m_renderer.render(m_pose, m_index, frame.left, frame.right, m_visibility);
  if (!frame.truth) frame.truth.emplace();
  *frame.truth = groundTruthOf(m_model, m_pose, m_rig);
  for (int e = 0; e < 3; ++e)
    for (int v = 0; v < 2; ++v) frame.truth->effector_visible[e][v] = m_visibility[v].effector_visible[e];
  frame.index = m_index;
  frame.t_s = t;
  ++m_index;
  return {};
}

SourceStatus SyntheticSource::restart() {
  m_index = 0;
  return {};
}

std::string SyntheticSource::describe() const {
  std::ostringstream out;
  out << "synthetic: " << m_motion->name() << " (" << m_rig.image_size.width << "x" << m_rig.image_size.height
      << ", " << m_options.frame_rate << " fps" << (m_options.loop ? ", looping" : "") << ")";
  if (const std::string note = m_motion->note(); !note.empty()) out << "; " << note;
  return out.str();
}

std::unique_ptr<PerformerMotion> makeMotion(const SyntheticSourceOptions& options) {
  const std::string& m = options.motion;
  // A name that is no built-in motion but a path (a folder in it, or something on disk) is a
  // file the user meant: its reader says what is wrong with it ("is a directory", "no such
  // file") instead of "unknown motion".
  const bool path_like =
      !isBuiltinMotion(m) && (m.find('/') != std::string::npos || std::filesystem::exists(m));
  const bool bvh =
      path_like ||
      (m.size() > 4 && (m.compare(m.size() - 4, 4, ".bvh") == 0 || m.compare(m.size() - 4, 4, ".BVH") == 0));
  if (bvh)
    return loadBvhMotion(m, options.skeleton_map.empty() ? skeletonMapBeside(m) : options.skeleton_map,
                         options.subject_height);
  return makeBuiltinMotion(m, makePerformerModel(options.subject_height));
}

void registerSyntheticFrameSource() {
  registerFrameSourceKind(
      "synth",
      [](const std::string& argument) -> std::unique_ptr<FrameSource> {
        SyntheticSourceOptions options;
        if (!argument.empty()) options.motion = argument;
        try {
          return std::make_unique<SyntheticSource>(options);
        } catch (const std::exception& e) {
          throw FrameSourceError(std::string("synth:") + argument + ": " + e.what());
        }
      },
      "MOTION   the synthetic performer playing a built-in motion (imaginary-box, arm-flex, ...) or a .bvh "
      "file");
}

}  // namespace reachlab::pipeline
