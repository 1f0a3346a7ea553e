// `reachlab-cli synth`: plays a built-in motion or a BVH clip on the synthetic performer and
// writes the rendered stereo pairs (PNG), the per-frame ground truth and the rig calibration.
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include <unistd.h>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>

#include "cli/cli_values.h"
#include "cli/command.h"
#include "cli/session_recording.h"
#include "reachlab/pipeline/performer/bvh.h"
#include "reachlab/pipeline/performer/performer_motion.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/pipeline/performer/synthetic_source.h"

namespace reachlab::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct SynthArgs {
  std::string motion = "imaginary-box";
  std::string out;
  std::string resolution = "640x480";
  double seconds = 0.0;
  std::uint64_t seed = 1;
  std::string skeleton_map;
  double height = 1.75;
  double fps = 30.0;
  double noise = 2.0;
  double blur = 0.0;
  double brightness = 0.0;
  double skin_tone = 0.35;
  bool skin_variation = false;
  bool no_chroma = false;
  int room_style = 0;
  bool no_shadows = false;
  double empty_seconds = -1.0;  // -1: 1 s in the room, none in the studio
  std::string light_step;       // "SECONDS:GAIN"
  bool distortion = false;
  std::string truth_format = "json";
  std::string images = "jpeg";
  bool images_given = false;  // --images on the command line (it applies to a session file only)
  std::string scene;
  bool real_time = false;
  bool loop = false;
  pipeline::OperatorOptions calibration;  // sessions: the skeleton clicked on a frame of the clip
};

json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

json calibrationJointsJson(const ik::CalibrationJoints& j, const ik::Skeleton& s) {
  json out;
  out["shoulder_left_W"] = vec(j.shoulder_left_W);
  out["shoulder_right_W"] = vec(j.shoulder_right_W);
  out["elbow_left_W"] = vec(j.elbow_left_W);
  out["elbow_right_W"] = vec(j.elbow_right_W);
  out["wrist_left_W"] = vec(j.wrist_left_W);
  out["wrist_right_W"] = vec(j.wrist_right_W);
  if (j.back_W) out["back_W"] = vec(*j.back_W);
  if (j.head_W) out["head_W"] = vec(*j.head_W);
  if (j.subject_height) out["subject_height"] = *j.subject_height;
  out["skeleton"] = {{"subject_height", s.subject_height},
                     {"shoulder_width", s.shoulder_width},
                     {"upper_arm_length", {s.upper_arm_length[0], s.upper_arm_length[1]}},
                     {"forearm_length", {s.forearm_length[0], s.forearm_length[1]}},
                     {"foot_to_back", s.foot_to_back},
                     {"back_to_thorax", s.back_to_thorax},
                     {"thorax_to_neck", s.thorax_to_neck},
                     {"neck_to_head", s.neck_to_head}};
  return out;
}

constexpr std::array<const char*, 3> kEffectorNames = {"head", "hand_left", "hand_right"};

json frameJson(const pipeline::StereoFrame& f, const std::string& left, const std::string& right) {
  json j;
  j["index"] = f.index;
  j["t_s"] = f.t_s;
  j["left_image"] = left;
  j["right_image"] = right;
  j["performer"] = f.truth.has_value();  // false: the empty scene before the performer steps in
  if (!f.truth) return j;
  const pipeline::GroundTruth& t = *f.truth;
  for (std::size_t k = 0; k < ik::kJointCount; ++k) {
    const std::string name(ik::jointName(static_cast<ik::Joint>(k)));
    j["p_W"][name] = vec(t.p_W[k]);
    j["left_px"][name] = {t.left_px[k].x, t.left_px[k].y};
    j["right_px"][name] = {t.right_px[k].x, t.right_px[k].y};
  }
  j["com_W"] = vec(t.com_W);
  for (int e = 0; e < 3; ++e)
    j["visible"][kEffectorNames[e]] = {t.effector_visible[e][0], t.effector_visible[e][1]};
  return j;
}

std::string csvHeader() {
  std::ostringstream h;
  h << "index,t_s,left_image,right_image";
  for (std::size_t k = 0; k < ik::kJointCount; ++k) {
    const std::string n(ik::jointName(static_cast<ik::Joint>(k)));
    h << ',' << n << "_x," << n << "_y," << n << "_z";
  }
  h << ",com_x,com_y,com_z";
  for (const char* view : {"left", "right"})
    for (std::size_t k = 0; k < ik::kJointCount; ++k) {
      const std::string n(ik::jointName(static_cast<ik::Joint>(k)));
      h << ',' << view << '_' << n << "_u," << view << '_' << n << "_v";
    }
  for (const char* e : kEffectorNames) h << ',' << e << "_visible_left," << e << "_visible_right";
  return h.str();
}

std::string csvRow(const pipeline::StereoFrame& f, const std::string& left, const std::string& right) {
  std::ostringstream r;
  r << std::setprecision(9) << f.index << ',' << f.t_s << ',' << left << ',' << right;
  if (!f.truth) return r.str();  // the empty scene: no truth columns
  const pipeline::GroundTruth& t = *f.truth;
  for (const auto& p : t.p_W) r << ',' << p.x() << ',' << p.y() << ',' << p.z();
  r << ',' << t.com_W.x() << ',' << t.com_W.y() << ',' << t.com_W.z();
  for (const auto* px : {&t.left_px, &t.right_px})
    for (const auto& p : *px) r << ',' << p.x << ',' << p.y;
  for (const auto& v : t.effector_visible) r << ',' << int(v[0]) << ',' << int(v[1]);
  return r.str();
}

// The synthetic source the options describe.
pipeline::SyntheticSourceOptions synthSourceOptions(const SynthArgs& a) {
  pipeline::SyntheticSourceOptions o;
  o.motion = a.motion;
  o.skeleton_map = a.skeleton_map;
  o.subject_height = a.height;
  o.frame_rate = a.fps;
  o.seconds = a.seconds;
  o.loop = a.loop;
  if (a.loop && a.seconds <= 0.0) throw InputError("--loop needs --seconds (how long to render)");
  o.rig.image_size = parseResolution(a.resolution);
  o.rig.distortion = a.distortion;
  o.appearance.seed = a.seed;
  o.appearance.noise_sigma = a.noise;
  o.appearance.blur_sigma_px = a.blur;
  o.appearance.brightness_variation = a.brightness;
  o.appearance.skin_tone = a.skin_tone;
  o.appearance.skin_tone_variation = a.skin_variation;
  o.appearance.chroma_key = !a.no_chroma;
  o.appearance.room_style = a.room_style;
  o.appearance.shadows = !a.no_shadows;
  o.empty_seconds = a.empty_seconds >= 0.0 ? a.empty_seconds : (a.no_chroma ? 1.0 : 0.0);
  if (!a.light_step.empty()) {
    const LightStep step = parseLightStep(a.light_step);
    o.appearance.light_step_frame = static_cast<std::int64_t>(std::lround(step.seconds * a.fps));
    o.appearance.light_step_gain = step.gain;
  }
  return o;
}

// A session: the full pipeline recorded (cli/session_recording.h).
void recordSynth(const SynthArgs& a, const GlobalOptions& global,
                 std::unique_ptr<pipeline::SyntheticSource> source) {
  RecordingRequest request;
  request.writer.images = sessions::parseImageStorage(a.images);
  pipeline::OperatorOptions clicking = a.calibration;
  clicking.seed = a.seed;
  try {
    request.skeleton = pipeline::clickCalibration(*source, clicking).skeleton;
  } catch (const std::invalid_argument& e) {
    throw InputError(std::string("--calibration-frame: ") + e.what());
  }
  request.source = std::move(source);
  request.path = a.out;
  request.progress = !global.json && isatty(STDERR_FILENO);
  request.real_time = a.real_time;
  if (!a.scene.empty()) request.scene = sceneArgument(a.scene);
  const auto r = recordSession(std::move(request));
  const json s = recordingJson(a.out, r);
  std::cout << (global.json ? s.dump() : "recorded " + s.dump()) << '\n';
}

// What the folder output wrote.
struct FolderWritten {
  std::int64_t frames = 0;
  double render_s = 0.0;  // rendering alone
  double elapsed_s = 0.0;
  fs::path folder, truth_path, calib_path;
};

// PNG pairs, ground truth (JSON or CSV), the rig's calibration file and the true calibration.
FolderWritten writeFolder(const SynthArgs& a, const GlobalOptions& global,
                          const pipeline::SyntheticSourceOptions& o, pipeline::SyntheticSource& source) {
  const fs::path out(a.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec || !fs::is_directory(out)) throw std::runtime_error("cannot create output folder " + out.string());

  const bool csv = a.truth_format == "csv";
  const fs::path truth_path = out / (csv ? "ground_truth.csv" : "ground_truth.json");
  std::ofstream csv_out;
  if (csv) {
    csv_out.open(truth_path);
    csv_out << csvHeader() << '\n';
  }
  json frames = json::array();
  const bool progress = !global.json && isatty(STDERR_FILENO);
  const std::int64_t total = source.frameCount();
  pipeline::StereoFrame frame;
  std::int64_t written = 0;
  double render_s = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (;;) {
    const auto t0 = std::chrono::steady_clock::now();
    const pipeline::SourceStatus status = source.next(frame);
    render_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (status.state == pipeline::SourceState::EndOfStream) break;
    if (status.state != pipeline::SourceState::Ok) throw std::runtime_error(status.message);
    char name[64];
    std::snprintf(name, sizeof name, "left_%06lld.png", static_cast<long long>(frame.index));
    const std::string left = name;
    std::snprintf(name, sizeof name, "right_%06lld.png", static_cast<long long>(frame.index));
    const std::string right = name;
    if (!cv::imwrite((out / left).string(), frame.left) || !cv::imwrite((out / right).string(), frame.right))
      throw std::runtime_error("cannot write images into " + out.string());
    if (csv)
      csv_out << csvRow(frame, left, right) << '\n';
    else
      frames.push_back(frameJson(frame, left, right));
    ++written;
    if (progress && (written % 5 == 0 || written == total))
      std::cerr << "\rsynth: frame " << written << " / " << total << std::flush;
  }
  if (progress) std::cerr << '\n';

  // The same file format as a real stereo calibration, so the pipeline cannot tell them apart.
  const fs::path calib_path = out / "rig_calibration.yml";
  pipeline::saveStereoCalibration(source.rig(), calib_path.string());
  const json truth_calib = calibrationJointsJson(source.trueCalibration(), source.trueSkeleton());
  std::ofstream(out / "true_calibration.json") << truth_calib.dump(2) << '\n';
  if (!csv) {
    json doc;
    doc["motion"] = source.motion().name();
    doc["frame_rate"] = o.frame_rate;
    doc["image_size"] = {o.rig.image_size.width, o.rig.image_size.height};
    doc["seed"] = a.seed;
    doc["world_frame"] =
        "z up, x forward from the subject toward the cameras, y to the subject's left, metres";
    doc["true_calibration"] = truth_calib;
    doc["frames"] = std::move(frames);
    std::ofstream(truth_path) << doc.dump() << '\n';
  }
  FolderWritten w;
  w.frames = written;
  w.render_s = render_s;
  w.elapsed_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  w.folder = out;
  w.truth_path = truth_path;
  w.calib_path = calib_path;
  return w;
}

void runSynth(const SynthArgs& a, const GlobalOptions& global) {
  const pipeline::SyntheticSourceOptions o = synthSourceOptions(a);

  // A folder gets PNG pairs and ground_truth.json: the session-file options would be ignored
  // silently (`--images none` still wrote every PNG).
  if (fs::path(a.out).extension() != ".h5") {
    const char* session_only = a.images_given     ? "--images"
                               : !a.scene.empty() ? "--scene"
                               : a.real_time      ? "--real-time"
                                                  : nullptr;
    if (session_only)
      throw CLI::ValidationError(
          session_only, std::string("applies to a session file (--out NAME.h5); the folder ") + a.out +
                            " gets PNG pairs and ground_truth.json");
  }

  std::unique_ptr<pipeline::SyntheticSource> source;
  try {
    source = std::make_unique<pipeline::SyntheticSource>(o);
  } catch (const pipeline::BvhError& e) {
    throw InputError(e.what());
  } catch (const std::invalid_argument& e) {
    throw InputError(e.what());
  }

  if (fs::path(a.out).extension() == ".h5") {
    recordSynth(a, global, std::move(source));
    return;
  }
  const FolderWritten w = writeFolder(a, global, o, *source);
  if (global.json) {
    json s;
    s["motion"] = source->motion().name();
    s["frames"] = w.frames;
    s["out"] = w.folder.string();
    s["ground_truth"] = w.truth_path.string();
    s["calibration"] = w.calib_path.string();
    s["image_size"] = {o.rig.image_size.width, o.rig.image_size.height};
    s["render_fps"] = w.render_s > 0 ? w.frames / w.render_s : 0.0;
    s["elapsed_s"] = w.elapsed_s;
    std::cout << s.dump() << '\n';
  } else {
    std::cout << "wrote " << w.frames << " stereo pairs of '" << source->motion().name() << "' to "
              << w.folder.string() << " (ground truth " << w.truth_path.filename().string() << ", rig "
              << w.calib_path.filename().string() << "); rendering " << std::fixed << std::setprecision(0)
              << (w.render_s > 0 ? w.frames / w.render_s : 0.0) << " pairs/s\n";
  }
}

const CommandRegistration registration(10, [](CLI::App& root, const GlobalOptions& options) {
  auto* cmd =
      root.add_subcommand("synth", "Render the synthetic performer: PNG stereo pairs + ground truth + rig");
  auto a = std::make_shared<SynthArgs>();
  cmd->add_option("--motion", a->motion,
                  "Built-in motion (" + pipeline::motionNamesText() + ") or a .bvh file")
      ->capture_default_str();
  cmd->add_option("--out", a->out, "Output folder, or a session file x.h5 (full pipeline recorded)")
      ->required();
  CLI::Option* images =
      cmd->add_option("--images", a->images, "Session file only: images stored, none, raw, jpeg, png")
          ->check(CLI::IsMember({"none", "raw", "jpeg", "png"}))
          ->capture_default_str();
  cmd->add_option("--scene", a->scene,
                  "Session file only: collision + reach stage with a built-in scene or a scene file");
  cmd->add_flag("--real-time", a->real_time,
                "Session file only: render at the frame rate (as a camera would deliver), not as fast as "
                "possible");
  cmd->add_option("--resolution", a->resolution, "Image size WxH (640x480, or 320x240 as in the paper)")
      ->capture_default_str();
  cmd->add_option("--seconds", a->seconds, "Length to render (default: the whole motion)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--loop", a->loop, "Repeat the motion until --seconds have been rendered");
  cmd->add_option("--seed", a->seed, "Seed of every random effect (same seed, same images)")
      ->capture_default_str();
  // Checked by the map reader (exit 3 naming the file: missing, a directory, malformed), not
  // by CLI11's ExistingFile (exit 2, a usage error, for a directory).
  cmd->add_option("--skeleton-map", a->skeleton_map, "BVH joint mapping file for non-CMU skeletons");
  cmd->add_option("--height", a->height, "Subject height in metres")
      ->check(CLI::Range(1.0, 2.5))
      ->capture_default_str();
  cmd->add_option("--fps", a->fps, "Frames per second")->check(CLI::Range(1.0, 240.0))->capture_default_str();
  cmd->add_option("--noise", a->noise, "Sensor noise sigma, grey levels")
      ->check(CLI::Range(0.0, 50.0))
      ->capture_default_str();
  cmd->add_option("--blur", a->blur, "Gaussian blur sigma, pixels")->check(CLI::Range(0.0, 10.0));
  cmd->add_option("--brightness", a->brightness, "Amplitude of the per-frame brightness change (0.1 = 10 %)")
      ->check(CLI::Range(0.0, 0.5));
  cmd->add_option("--skin-tone", a->skin_tone, "Skin tone, 0 light .. 1 dark")->check(CLI::Range(0.0, 1.0));
  cmd->add_flag("--skin-variation", a->skin_variation, "Draw the skin tone from the seed");
  cmd->add_flag("--no-chroma", a->no_chroma, "A textured room instead of the chroma-key background");
  cmd->add_option("--room-style", a->room_style, "With --no-chroma: 0 office, 1 workshop, 2 lab")
      ->check(CLI::Range(0, 2));
  cmd->add_flag("--no-shadows", a->no_shadows, "With --no-chroma: no shadow of the performer");
  cmd->add_option("--empty-seconds", a->empty_seconds,
                  "The empty scene for this long before the performer steps in (default: 1 with --no-chroma, "
                  "else 0); frames without truth, for `track --background first:SECONDS`")
      ->check(CLI::Range(0.0, 60.0));
  cmd->add_option("--light-step", a->light_step,
                  "SECONDS:GAIN: from then on the light is GAIN times as bright (0.7: 30 % darker)");
  cmd->add_flag("--distortion", a->distortion, "Lens distortion in the virtual cameras");
  addCalibrationOptions(*cmd, a->calibration);  // the session's skeleton (x.h5 only)
  cmd->add_option("--truth-format", a->truth_format, "Ground truth file format")
      ->check(CLI::IsMember({"json", "csv"}))
      ->capture_default_str();
  cmd->callback([a, images, &options] {
    a->images_given = images->count() > 0;
    runSynth(*a, options);
  });
});

}  // namespace
}  // namespace reachlab::cli
