// Vision: the orchestrator of the stages of one stereo pair (ARCHITECTURE.md, ALGORITHMS.md §2):
// segmentation into silhouettes and skin blobs, the effector tracker, the wrist locator, the
// elbow cue and the silhouette CoG, into the goals and the overlays.
#include "reachlab/pipeline/vision/vision.h"

#include "effector_tracker.h"
#include "vision_internal.h"
#include "wrist_locator.h"

namespace reachlab::pipeline {

Vision::Vision(const StereoCalibration& calibration, const ik::Skeleton& skeleton,
               const PipelineSettings& settings)
    : m_calib(calibration),
      m_skeleton(skeleton),
      m_tracker(std::make_unique<EffectorTracker>(m_calib, m_skeleton)),
      m_wrists(std::make_unique<WristLocator>(m_calib, m_skeleton)) {
  for (int v = 0; v < 2; ++v) m_segmenters[v].setSceneModel(&m_scene.view(v));
  for (auto& b : m_blobs) b.reserve(16);
  applySettings(settings);
  reset();
}

Vision::~Vision() = default;

void Vision::applySettings(const PipelineSettings& settings) {
  validateSettings(settings);
  m_settings = settings;
  m_classifier.configure(settings.segmentation, settings.skin);
  m_elbow_cue.configure(settings.elbows);
  m_foot_cue.configure(settings.feet);
  m_hip_band.configure(settings.hips);
  for (auto& s : m_segmenters) s.configure(settings);
  m_scene.configure(settings.segmentation);
  m_tracker->configure(settings.tracking2d, settings.tracking3d);
  m_wrists->configure(settings.wrists);
}

void Vision::setElbows(const std::array<Eigen::Vector3d, 2>& elbow_W) {
  m_wrists->setElbows(elbow_W);
}

void Vision::setShoulders(const std::array<Eigen::Vector3d, 2>& shoulder_W) {
  m_wrists->setShoulders(shoulder_W);
}

void Vision::reset() {
  m_tracker->reset();
  m_wrists->reset();
  m_elbow_cue.reset();
  m_foot_cue.reset();
  m_hip_band.reset();
  m_prior_ankles = {m_skeleton.rest(ik::Joint::AnkleLeft), m_skeleton.rest(ik::Joint::AnkleRight)};
  m_prior_hips = {m_skeleton.rest(ik::Joint::HipLeft), m_skeleton.rest(ik::Joint::HipRight)};
  for (auto& s : m_segmenters) s.reset();
  m_scene.restore();
}

ModelFitResult Vision::trainSkin(const cv::Mat& bgr, const cv::Mat& selection) {
  PipelineSettings s = m_settings;
  ModelFitResult r = trainSkinModel(bgr, selection, s.skin);
  if (r.ok) applySettings(s);
  return r;
}

ModelFitResult Vision::learnChromaKey(const std::vector<cv::Mat>& frames) {
  PipelineSettings s = m_settings;
  ModelFitResult r = pipeline::learnChromaKey(frames, s.segmentation);
  if (r.ok) applySettings(s);
  return r;
}

void Vision::process(const StereoFrame& frame, VisionResult& out, ik::EffectorGoals& goals,
                     bool publish_images) {
  goals = ik::EffectorGoals{};
  out.valid = true;
  out.chroma_key = m_settings.segmentation.method == SegmentationMethod::ChromaKey;

  if (m_scene.capturing()) m_scene.captureFrame(frame.left, frame.right);
  out.segmentation = m_settings.segmentation.method;
  out.scene_ready = hasBackground();
  out.capturing_background = capturingBackground();
  const std::array<const cv::Mat*, 2> images = {&frame.left, &frame.right};
  for (int v = 0; v < 2; ++v) {
    if (images[v]->empty() || images[v]->type() != CV_8UC3) {
      m_blobs[v].clear();
      continue;
    }
    m_segmenters[v].process(*images[v], m_classifier, m_blobs[v]);
  }

  const std::array<int, 2> image_width = {images[0]->cols > 0 ? images[0]->cols : 640,
                                          images[1]->cols > 0 ? images[1]->cols : 640};
  m_tracker->setHandAxes(m_wrists->handAxes());
  m_tracker->track(frame.t_s, m_blobs, m_segmenters, image_width);
  // A hand found again has no wrist direction worth keeping: the one it had is from before.
  if (m_tracker->acquired(Effector::HandLeft)) m_wrists->forgetDirection(0);
  if (m_tracker->acquired(Effector::HandRight)) m_wrists->forgetDirection(1);
  m_tracker->report(out.effectors);
  const EffectorMeasurement head = m_tracker->measurement(Effector::Head);
  if (head.active) goals.head_W = head.filtered_W;

  if (m_settings.wrists.enabled) {
    m_wrists->locate(
        {m_tracker->measurement(Effector::HandLeft), m_tracker->measurement(Effector::HandRight)}, out);
    if (out.wrist_found[0]) goals.wrist_left_W = out.wrist_W[0];
    if (out.wrist_found[1]) goals.wrist_right_W = out.wrist_W[1];
  } else {
    out.wrist_found = {false, false};
  }
  cueElbows(m_elbow_cue, {&m_segmenters[0].silhouette(), &m_segmenters[1].silhouette()}, m_calib, m_skeleton,
            m_wrists->shoulders(), m_wrists->elbows(), out, goals);
  for (ViewOverlay& view : out.views) view.toe_found = {false, false};
  if (m_settings.feet.enabled)
    cueFeet(m_foot_cue, {&m_segmenters[0].silhouette(), &m_segmenters[1].silhouette()},
            {&m_blobs[0], &m_blobs[1]}, m_calib, m_skeleton, m_prior_ankles, out, goals);

  out.pelvis_found = false;
  for (ViewOverlay& view : out.views) view.hip_edges_found = false;
  if (m_settings.hips.enabled) {
    // The arms from the IK shoulders and elbows and this frame's wrists (the hand beyond, along
    // the forearm); an arm without a wrist is checked from its last IK posture's elbow down.
    std::array<HipBandArm, 2> arms;
    for (int s = 0; s < 2; ++s) {
      const Eigen::Vector3d& shoulder = m_wrists->shoulders()[s];
      const Eigen::Vector3d& elbow = m_wrists->elbows()[s];
      const Eigen::Vector3d wrist = out.wrist_found[s] ? out.wrist_W[s] : elbow;
      const Eigen::Vector3d forearm = wrist - elbow;
      const Eigen::Vector3d hand =
          forearm.norm() > 1e-6
              ? Eigen::Vector3d(wrist + 0.1 * m_skeleton.subject_height * forearm.normalized())
              : wrist;
      arms[s] = {{shoulder, elbow, wrist, hand}, true};
    }
    const HipBandResult& band =
        m_hip_band.process({&m_segmenters[0].silhouette(), &m_segmenters[1].silhouette()}, m_calib,
                           m_prior_hips, arms, m_skeleton.subject_height);
    for (int v = 0; v < 2; ++v) {
      out.views[v].hip_edges_found = band.rows > 0;
      out.views[v].hip_edge_px = band.edge_px[v];
    }
    if (band.found) {
      out.pelvis_W = band.p_W;
      out.pelvis_found = true;
      goals.pelvis_W = band.p_W;
    }
  }

  out.cog_found = false;
  for (int v = 0; v < 2; ++v) {
    const SilhouetteMoments& m = m_segmenters[v].moments();
    out.views[v].cog_found = m.found();
    if (m.found()) out.views[v].cog_px = m.centroid();
  }
  if (m_settings.cog.enabled && out.views[0].cog_found && out.views[1].cog_found) {
    const Triangulation t = triangulate(m_calib, out.views[0].cog_px, out.views[1].cog_px);
    if (t.valid) {
      out.cog_W = t.p_W;
      out.cog_found = true;
      out.cog_px_reprojected = {detail::project(m_calib, 0, t.p_W), detail::project(m_calib, 1, t.p_W)};
      goals.cog_W = t.p_W;
    }
  }

  for (auto& s : m_segmenters) s.releaseFrame();  // the frame's images are the caller's
  for (int v = 0; v < 2; ++v) {
    ViewOverlay& o = out.views[v];
    o.scene_gain = m_scene.view(v).gain();
    o.blobs.assign(m_blobs[v].begin(), m_blobs[v].end());
    o.silhouette_box = m_segmenters[v].silhouetteBox();
    if (publish_images && !m_segmenters[v].silhouette().empty())
      m_segmenters[v].silhouette().copyTo(o.silhouette);
    else
      o.silhouette.release();  // `out` may be recycled: never leave an older frame's mask in it
  }
}

}  // namespace reachlab::pipeline
