// `reachlab-cli reanalyze <session> --solver analytic|pik|both --pik-steps 1,5,10,20 --name N`:
// reruns the IK on the stored goals into /analyses/N (the recording is not modified).
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <iostream>

#include "cli/command.h"
#include "cli/session_cli.h"
#include "cli/session_recording.h"
#include "reachlab/sessions/reanalysis.h"

namespace reachlab::cli {
namespace {

struct ReanalyzeArgs {
  std::string path, solver = "both", name;
  std::vector<int> pik_steps{5};
  bool overwrite = false;
};

void runReanalyze(const ReanalyzeArgs& a, bool json) {
  sessions::ReanalysisOptions options;
  options.name = a.name;
  options.analytic = a.solver == "analytic" || a.solver == "both";
  if (a.solver == "pik" || a.solver == "both") options.pik_steps = a.pik_steps;
  options.overwrite = a.overwrite;
  const bool progress = !json && isatty(STDERR_FILENO);
  sessions::ReanalysisResult result;
  {
    const auto reader = openSession(a.path);  // validated; InputError (exit 3) when invalid
  }
  try {
    result = sessions::reanalyze(a.path, options, [&](double f) {
      if (progress) printProgress("reanalysis", f);
      return true;
    });
  } catch (const sessions::FormatError& e) {
    throw InputError(e.what());
  } catch (const std::invalid_argument& e) {
    throw CLI::ValidationError("reanalyze", e.what());
  }
  const double fps =
      result.solve_seconds > 0 ? result.frames * result.analysis.tracks.size() / result.solve_seconds : 0;
  if (json) {
    nlohmann::json out;
    out["session"] = a.path;
    out["analysis"] = a.name;
    out["frames"] = result.frames;
    out["tracks"] = nlohmann::json::array();
    for (const auto& t : result.analysis.tracks) out["tracks"].push_back(t.name);
    out["solve_seconds"] = result.solve_seconds;
    out["frames_per_second"] = fps;
    std::cout << out.dump() << '\n';
    return;
  }
  std::cout << "wrote /analyses/" << a.name << " (";
  for (std::size_t i = 0; i < result.analysis.tracks.size(); ++i)
    std::cout << (i ? ", " : "") << result.analysis.tracks[i].name;
  std::cout << ") to " << a.path << ": " << result.frames << " frames, " << result.solve_seconds
            << " s solving (" << fps << " solves/s)\n";
}

const CommandRegistration registration(61, [](CLI::App& root, const GlobalOptions& options) {
  auto* cmd = root.add_subcommand("reanalyze", "Rerun IK on a session's stored goals into a named analysis");
  auto a = std::make_shared<ReanalyzeArgs>();
  cmd->add_option("session", a->path, "Session file (.h5)")->required();
  cmd->add_option("--solver", a->solver, "analytic, pik or both")
      ->check(CLI::IsMember({"analytic", "pik", "both"}))
      ->capture_default_str();
  cmd->add_option("--pik-steps", a->pik_steps, "PIK convergence steps, one track each (e.g. 1,5,10,20)")
      ->delimiter(',')
      ->check(CLI::Range(1, 1000));
  cmd->add_option("--name", a->name, "Name of the analysis group")->required();
  cmd->add_flag("--overwrite", a->overwrite, "Replace an analysis of the same name");
  cmd->callback([a, &options] { runReanalyze(*a, options.json); });
});

}  // namespace
}  // namespace reachlab::cli
