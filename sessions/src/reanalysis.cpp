#include "reachlab/sessions/reanalysis.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "h5_io.h"
#include "hdf5_errors.h"
#include "reachlab/sessions/errors.h"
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
  const ik::AnalyticSettings& a = o.analytic_settings;
  j["analytic_settings"] = {{"use_cog", a.use_cog},
                            {"trunk_hand_weight", a.trunk_hand_weight},
                            {"swivel_coarse_step", a.swivel_coarse_step},
                            {"swivel_fine_step", a.swivel_fine_step},
                            {"swivel_fine_half_range", a.swivel_fine_half_range},
                            {"swivel_refined_minima", a.swivel_refined_minima},
                            {"elbow_min", a.elbow_min},
                            {"elbow_max", a.elbow_max},
                            {"reach_tolerance", a.reach_tolerance}};
  const ik::PikSettings& p = o.pik_settings;
  j["pik_settings"] = {{"tolerance", p.tolerance},
                       {"stall_threshold", p.stall_threshold},
                       {"com", {p.com.damping, p.com.max_error_norm}},
                       {"wrist", {p.wrist.damping, p.wrist.max_error_norm}},
                       {"shoulder", {p.shoulder.damping, p.shoulder.max_error_norm}},
                       {"rest_gain", p.rest_gain},
                       {"max_optimisation_norm", p.max_optimisation_norm},
                       {"observer_enabled", p.observer.enabled}};
  j["source"] = "stored goals (/frames/goals)";
  return j.dump();
}

}  // namespace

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

void writeAnalysis(const std::string& path, const Analysis& analysis, bool overwrite) {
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
    result = computeIkReanalysis(reader, options, progress);
  }
  if (!result.cancelled) writeAnalysis(path, result.analysis, options.overwrite);
  return result;
}

}  // namespace reachlab::sessions
