// reachlab-cli: every pipeline stage headless, for batch work, scripting and CI.
#include <algorithm>
#include <iostream>

#include "cli/command.h"

namespace reachlab::cli {
std::vector<CommandInfo>& commandRegistry() {
  static std::vector<CommandInfo> registry;
  return registry;
}
}  // namespace reachlab::cli

int main(int argc, char** argv) {
  using namespace reachlab::cli;
  CLI::App app{"reachlab-cli — ReachLab's headless tool: synthetic performer, vision, IK, sessions"};
  app.set_version_flag("--version", std::string("reachlab-cli ") + REACHLAB_VERSION);
  app.require_subcommand(1);
  app.fallthrough();
  GlobalOptions options;
  app.add_flag("--json", options.json, "Print a single JSON object instead of text");

  auto& registry = commandRegistry();
  std::stable_sort(registry.begin(), registry.end(),
                   [](const CommandInfo& a, const CommandInfo& b) { return a.order < b.order; });
  for (const CommandInfo& command : registry) command.setup(app, options);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  } catch (const InputError& e) {
    std::cerr << "reachlab-cli: invalid input: " << e.what() << '\n';
    return kExitInvalidInput;
  } catch (const std::exception& e) {
    std::cerr << "reachlab-cli: error: " << e.what() << '\n';
    return kExitFailure;
  }
  return kExitOk;
}
