#include "reachlab/sessions/reanalysis.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include <filesystem>

#include "h5_io.h"
#include "hdf5_errors.h"
#include "reachlab/pipeline/frame/collision_stage.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/pipeline_builder.h"
#include "reachlab/pipeline/scene/scene_file.h"
#include "reachlab/pipeline/settings/solver_settings_json.h"
#include "reachlab/sessions/errors.h"
#include "session_frame_source.h"
#include "session_schema.h"

namespace reachlab::sessions {

namespace {

void validateOptions(const ReanalysisOptions& options) {
  if (options.name.empty()) throw std::invalid_argument("reanalysis needs a --name for the analysis");
  for (char c : options.name)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == '.'))
      throw std::invalid_argument("analysis name '" + options.name +
                                  "' may only hold letters, digits, '-', '_' and '.'");
  if (!options.analytic && options.pik_steps.empty())
    throw std::invalid_argument("reanalysis needs at least one solver (analytic or PIK step counts)");
  for (int steps : options.pik_steps)
    if (steps < 1 || steps > 1000)
      throw std::invalid_argument("PIK step count " + std::to_string(steps) + " is outside 1..1000");
}

std::string settingsJson(const ReanalysisOptions& o) {
  nlohmann::json j;
  j["analytic"] = o.analytic;
  j["pik_steps"] = o.pik_steps;
  // Every solver setting, as the live recorder stores /settings (a reanalysis is reproducible
  // from its own record).
  j["analytic_settings"] = nlohmann::json::parse(pipeline::analyticSettingsToJson(o.analytic_settings));
  j["pik_settings"] = nlohmann::json::parse(pipeline::pikSettingsToJson(o.pik_settings));
  if (o.vision) {
    j["source"] = "stored stereo frames (/frames/images): vision rerun";
    j["pipeline"] = nlohmann::json::parse(pipeline::settingsToJson(o.pipeline_settings));
    j["live_pik_steps"] = o.pik_settings.steps;
    j["scene"] = o.scene ? nlohmann::json(o.scene->name) : nlohmann::json(nullptr);
  } else {
    j["source"] = "stored goals (/frames/goals)";
  }
  return j.dump();
}

// The values of a frame's result the analysis keeps: everything but images, silhouettes and
// blob lists (which would allocate per frame and are not stored).
void keepForAnalysis(const pipeline::FrameResult& from, pipeline::FrameResult& to) {
  to.index = from.index;
  to.t_s = from.t_s;
  to.goals = from.goals;
  to.analytic = from.analytic;
  to.numeric = from.numeric;
  to.truth = from.truth;
  to.collision_analytic = from.collision_analytic;
  to.collision_numeric = from.collision_numeric;
  to.collision_truth = from.collision_truth;
  to.reach = from.reach;
  to.timings = from.timings;
  const pipeline::VisionResult& v = from.vision;
  pipeline::VisionResult& w = to.vision;
  w.valid = v.valid;
  w.effectors = v.effectors;
  w.wrist_W = v.wrist_W;
  w.wrist_found = v.wrist_found;
  w.wrist_px_reprojected = v.wrist_px_reprojected;
  w.cog_W = v.cog_W;
  w.cog_found = v.cog_found;
  w.cog_px_reprojected = v.cog_px_reprojected;
  w.chroma_key = v.chroma_key;
  for (std::size_t k = 0; k < 2; ++k) {
    w.views[k].silhouette_box = v.views[k].silhouette_box;
    w.views[k].wrist_px = v.views[k].wrist_px;
    w.views[k].wrist_found = v.views[k].wrist_found;
    w.views[k].elbow_px = v.views[k].elbow_px;
    w.views[k].cog_px = v.views[k].cog_px;
    w.views[k].cog_found = v.views[k].cog_found;
  }
}

std::string describeSettingsError(const std::string& path, const std::string& stage,
                                  const std::exception& e) {
  return path + ": /settings attribute " + stage + " is not usable: " + e.what();
}

}  // namespace

RecordedSettings recordedSettings(const SessionReader& reader) {
  RecordedSettings out;
  const auto& stored = reader.metadata().settings_json;
  const auto parse = [&](const char* stage, auto&& from_json) {
    const auto it = stored.find(stage);
    if (it == stored.end()) return;
    try {
      from_json(it->second);
    } catch (const std::exception& e) {
      throw FormatError(describeSettingsError(reader.path(), stage, e));
    }
  };
  parse("pipeline", [&](const std::string& j) { out.pipeline = pipeline::settingsFromJson(j); });
  parse("analytic", [&](const std::string& j) { out.analytic = pipeline::analyticSettingsFromJson(j); });
  parse("pik", [&](const std::string& j) { out.pik = pipeline::pikSettingsFromJson(j); });
  return out;
}

std::optional<ik::Scene> recordedScene(const SessionReader& reader) {
  const std::string& text = reader.metadata().scene_json;
  if (text.empty() || nlohmann::json::parse(text, nullptr, false) == nlohmann::json::object())
    return std::nullopt;
  const std::filesystem::path dir = std::filesystem::path(reader.path()).parent_path();
  // The stored copy of each mesh; a session recorded before meshes were stored falls back to
  // the file, next to the session.
  const auto& stored = reader.metadata().scene_meshes;
  const pipeline::MeshLoader load = [&stored](const std::string& file, const std::string& resolved,
                                              double scale) {
    for (const StoredMesh& m : stored)
      if (m.file == file && m.scale == scale) return *m.mesh;
    return pipeline::readMeshFile(resolved, scale);
  };
  try {
    return pipeline::parseScene(text, reader.path() + ": /scene", dir.string(), load);
  } catch (const pipeline::SceneError& e) {
    throw FormatError(e.what());
  }
}

ReanalysisOptions recordedReanalysisOptions(const SessionReader& reader) {
  const RecordedSettings recorded = recordedSettings(reader);
  ReanalysisOptions o;
  o.analytic_settings = recorded.analytic;
  o.pik_settings = recorded.pik;
  o.pipeline_settings = recorded.pipeline;
  o.scene = recordedScene(reader);
  return o;
}

ReanalysisResult computeVisionReanalysis(const SessionReader& reader, const ReanalysisOptions& options,
                                         const ProgressCallback& progress) {
  validateOptions(options);
  if (!options.vision) throw std::invalid_argument("computeVisionReanalysis: options.vision is not set");
  const SessionMetadata& meta = reader.metadata();
  if (reader.imageStorage() == ImageStorage::None)
    throw std::invalid_argument(reader.path() +
                                " stores no stereo frames (image_storage none): vision reanalysis needs a "
                                "session recorded with images raw, jpeg or png");
  if (!meta.skeleton)
    throw FormatError(reader.path() + " has no /skeleton: the solvers cannot be rebuilt for reanalysis");
  if (!meta.calibration)
    throw FormatError(reader.path() + " has no /calibration: vision cannot triangulate for reanalysis");
  try {
    pipeline::validateSettings(options.pipeline_settings);
  } catch (const pipeline::SettingsError& e) {
    throw std::invalid_argument(std::string("reanalysis pipeline settings: ") + e.what());
  }
  const ik::Skeleton& skeleton = *meta.skeleton;
  const std::size_t n = reader.frameCount();
  ReanalysisResult result;
  result.frames = n;
  result.analysis.name = options.name;
  result.analysis.created_utc = detail::utcNow();
  result.analysis.settings_json = settingsJson(options);

  // The live configuration: both solvers in the pipeline (the analytic elbows steer the next
  // frame's wrist search), collision + reach after them when there is a scene.
  pipeline::PipelineSettings settings = options.pipeline_settings;
  settings.solvers.mode = pipeline::SolverMode::Both;
  const int live_steps = std::max(1, options.pik_settings.steps);
  ik::PikSettings live_pik = options.pik_settings;
  live_pik.steps = live_steps;
  if (settings.segmentation.method == pipeline::SegmentationMethod::EmptyScene && !meta.background)
    throw std::invalid_argument(
        reader.path() +
        " holds no /background: vision with segmentation.method empty_scene needs the empty "
        "scene captured before recording");
  pipeline::PipelineSpec spec;
  spec.calibration = *meta.calibration;
  spec.skeleton = skeleton;
  spec.settings = settings;
  spec.analytic = options.analytic_settings;
  spec.numeric = live_pik;
  // The empty scene the recording segmented against (the reader checked it fits the rig).
  spec.background = meta.background;
  spec.scene = options.scene;
  spec.truth_skeleton = meta.truth_skeleton;  // the recorded truth's own sizes, as live
  spec.collision.expected_samples = 4 * n + 4;
  pipeline::BuiltPipeline built;
  try {
    built = pipeline::buildFramePipeline(spec);
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(std::string("reanalysis ") + e.what());
  }
  if (!built.background_problem.empty())
    throw std::invalid_argument(reader.path() + ": /background: " + built.background_problem);
  pipeline::FramePipeline& pipe = *built.pipeline;

  // Tracks: the pipeline's analytic and live PIK, and every other PIK budget on the new goals.
  struct Extra {
    AnalysisTrack track;
    std::unique_ptr<ik::PikSolver> solver;
  };
  std::optional<AnalysisTrack> analytic_track, live_track;
  if (options.analytic) analytic_track = AnalysisTrack{"analytic", ik::SolverKind::Analytic, 0, {}};
  std::vector<Extra> extras;
  for (int steps : options.pik_steps) {
    AnalysisTrack track{"pik_" + std::to_string(steps), ik::SolverKind::Numeric, steps, {}};
    if (steps == live_steps && !live_track) {
      live_track = std::move(track);
      continue;
    }
    ik::PikSettings s = options.pik_settings;
    s.steps = steps;
    extras.push_back({std::move(track), std::make_unique<ik::PikSolver>(skeleton, s)});
  }
  for (AnalysisTrack* t : {analytic_track ? &*analytic_track : nullptr, live_track ? &*live_track : nullptr})
    if (t) t->postures.resize(n);
  for (Extra& e : extras) e.track.postures.resize(n);
  result.frame_results.resize(n);

  // A non-owning view of the caller's reader: the source replays its frames in order.
  SessionFrameSource source(
      std::shared_ptr<const SessionReader>(std::shared_ptr<const SessionReader>(), &reader));
  pipeline::StereoFrame frame;
  pipeline::FrameResult work;  // reused: the pipeline's per-frame buffers stay warm
  pipe.reset();
  const std::size_t report_every = std::clamp<std::size_t>(n / 100, 1, 64);
  const auto t0 = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    const pipeline::SourceStatus status = source.next(frame);
    if (status.state != pipeline::SourceState::Ok)
      throw FormatError(reader.path() + ": replaying frame row " + std::to_string(i) +
                        " failed: " + status.message);
    pipeline::FrameResult& r = result.frame_results[i];
    if (frame.left.empty() || frame.right.empty()) {
      ++result.frames_without_images;  // the row keeps its defaults: no goals, solvers not run
      r.index = frame.index;
      r.t_s = frame.t_s;
      r.truth = frame.truth;
      continue;
    }
    work.index = frame.index;
    work.t_s = frame.t_s;
    work.truth = frame.truth;
    work.timings = {};
    const auto f0 = std::chrono::steady_clock::now();
    pipe.process(frame, work);
    work.timings.total_us =
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - f0).count();
    keepForAnalysis(work, r);
    if (analytic_track) analytic_track->postures[i] = r.analytic;
    if (live_track) live_track->postures[i] = r.numeric;
    for (Extra& e : extras) e.track.postures[i] = e.solver->solve(r.goals);
    if ((i + 1) % report_every == 0 && progress && !progress(static_cast<double>(i + 1) / n)) {
      result.cancelled = true;
      result.frame_results.clear();
      result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      return result;
    }
  }
  result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  {  // kept with the analysis, so a reader sees why some rows have no goals
    nlohmann::json settings = nlohmann::json::parse(result.analysis.settings_json);
    settings["frames_without_images"] = result.frames_without_images;
    result.analysis.settings_json = settings.dump();
  }
  if (analytic_track) result.analysis.tracks.push_back(std::move(*analytic_track));
  // Tracks in the order of options.pik_steps, the live one among them.
  for (int steps : options.pik_steps) {
    if (live_track && steps == live_steps) {
      result.analysis.tracks.push_back(std::move(*live_track));
      live_track.reset();
      continue;
    }
    for (Extra& e : extras)
      if (e.track.pik_steps == steps && !e.track.postures.empty()) {
        result.analysis.tracks.push_back(std::move(e.track));
        e.track.postures.clear();
        break;
      }
  }
  AnalysisFrames frames;
  frames.goals.reserve(n);
  frames.timings.reserve(n);
  for (const pipeline::FrameResult& r : result.frame_results) {
    frames.goals.push_back(r.goals);
    frames.timings.push_back(r.timings);
    if (options.scene) frames.reach.push_back(r.reach);
  }
  result.analysis.frames = std::move(frames);
  if (progress) progress(1.0);
  return result;
}

ReanalysisResult computeIkReanalysis(const SessionReader& reader, const ReanalysisOptions& options,
                                     const ProgressCallback& progress) {
  validateOptions(options);
  const auto& skeleton = reader.metadata().skeleton;
  if (!skeleton)
    throw FormatError(reader.path() + " has no /skeleton: the solvers cannot be rebuilt for reanalysis");
  const FrameColumns& frames = reader.frames();
  const std::size_t n = frames.size();
  ReanalysisResult result;
  result.frames = n;
  result.analysis.name = options.name;
  result.analysis.created_utc = detail::utcNow();
  result.analysis.settings_json = settingsJson(options);

  struct Job {
    AnalysisTrack track;
    std::unique_ptr<ik::PostureSolver> solver;
  };
  std::vector<Job> jobs;
  if (options.analytic) {
    Job job;
    job.track.name = "analytic";
    job.track.solver = ik::SolverKind::Analytic;
    job.solver = std::make_unique<ik::AnalyticSolver>(*skeleton, options.analytic_settings);
    jobs.push_back(std::move(job));
  }
  for (int steps : options.pik_steps) {
    Job job;
    job.track.name = "pik_" + std::to_string(steps);
    job.track.solver = ik::SolverKind::Numeric;
    job.track.pik_steps = steps;
    ik::PikSettings settings = options.pik_settings;
    settings.steps = steps;
    job.solver = std::make_unique<ik::PikSolver>(*skeleton, settings);
    jobs.push_back(std::move(job));
  }
  const std::size_t total = n * jobs.size();
  const std::size_t report_every = std::clamp<std::size_t>(total / 100, 1, 512);
  std::size_t done = 0;
  const auto t0 = std::chrono::steady_clock::now();
  for (Job& job : jobs) {
    job.track.postures.resize(n);
    job.solver->reset();
    for (std::size_t i = 0; i < n; ++i) {
      job.track.postures[i] = job.solver->solve(frames.goals[i]);
      if (++done % report_every == 0 && progress && !progress(static_cast<double>(done) / total)) {
        result.cancelled = true;
        result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        return result;
      }
    }
    result.analysis.tracks.push_back(std::move(job.track));
  }
  result.solve_seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (progress) progress(1.0);
  return result;
}

void writeAnalysis(const std::string& path, const Analysis& analysis, bool overwrite,
                   const std::vector<pipeline::FrameResult>* frame_results) {
  detail::silenceHdf5();
  try {
    H5::H5File file;
    try {
      file = H5::H5File(path, H5F_ACC_RDWR);
    } catch (const H5::Exception& e) {
      const std::string why = detail::describe(e);
      if (why.find("already open for read-only") != std::string::npos)
        throw IoError(
            path + " is open for reading elsewhere in this program; close it before writing an analysis (" +
            why + ")");
      if (why.find("already open") != std::string::npos || why.find("consistency flags") != std::string::npos)
        throw IoError(path +
                      " is still marked open by the recorder (it crashed or was killed); run `h5clear -s " +
                      path + "` once, then reanalyze (" + why + ")");
      throw IoError(path + ": cannot open for writing the analysis: " + why);
    }
    H5::Group root = file.openGroup("/");
    H5::Group analyses = detail::openOrCreateGroup(root, "analyses");
    if (analyses.nameExists(analysis.name)) {
      if (!overwrite)
        throw std::invalid_argument(path + " already has an analysis named '" + analysis.name +
                                    "' (choose another --name or overwrite)");
      analyses.unlink(analysis.name);
    }
    H5::Group group = detail::createGroup(analyses, analysis.name);
    detail::writeStringAttribute(group, "created_utc", analysis.created_utc);
    detail::writeStringAttribute(group, "settings_json", analysis.settings_json);
    for (const AnalysisTrack& track : analysis.tracks) {
      H5::Group g = detail::createGroup(group, track.name);
      detail::writeStringAttribute(g, "solver",
                                   track.solver == ik::SolverKind::Analytic ? "analytic" : "numeric");
      detail::writeIntAttribute(g, "pik_steps", track.pik_steps);
      detail::PostureColumnsWriter writer(g, 1024, 1);
      for (const ik::Posture& p : track.postures) writer.append(p);
      writer.write();
    }
    if (frame_results) {
      H5::Group frames = detail::createGroup(group, "frames");
      detail::FrameColumnsWriter writer(frames, false, 1024, 1, false);
      for (const pipeline::FrameResult& r : *frame_results) writer.append(r);
      writer.write();
    }
    file.close();
  } catch (const H5::Exception& e) {
    throw IoError(path + ": writing analysis '" + analysis.name + "' failed: " + detail::describe(e));
  }
}

ReanalysisResult reanalyze(const std::string& path, const ReanalysisOptions& options,
                           const ProgressCallback& progress) {
  ReanalysisResult result;
  {
    const SessionReader reader(path);  // closed before the file is reopened for writing
    const auto names = reader.analysisNames();
    validateOptions(options);
    if (!options.overwrite && std::find(names.begin(), names.end(), options.name) != names.end())
      throw std::invalid_argument(path + " already has an analysis named '" + options.name + "'");
    result = options.vision ? computeVisionReanalysis(reader, options, progress)
                            : computeIkReanalysis(reader, options, progress);
  }
  if (!result.cancelled)
    writeAnalysis(path, result.analysis, options.overwrite, options.vision ? &result.frame_results : nullptr);
  return result;
}

}  // namespace reachlab::sessions
