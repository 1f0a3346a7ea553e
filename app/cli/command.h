// How a reachlab-cli command plugs in: each cli/*.cpp defines one command and registers it
// with a static CommandRegistration, so the command list needs no shared edits.
#pragma once

#include <CLI/CLI.hpp>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

namespace reachlab::cli {

// Exit codes of the CLI contract (ARCHITECTURE.md): 0 ok, 1 failure, 2 usage, 3 bad input file.
inline constexpr int kExitOk = 0;
inline constexpr int kExitFailure = 1;
inline constexpr int kExitUsage = 2;
inline constexpr int kExitInvalidInput = 3;

// Thrown by a command when an input file or value is invalid (exit status 3).
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Options shared by every command.
struct GlobalOptions {
  bool json = false;  // print one JSON object instead of human-readable text
};

using CommandSetup = std::function<void(CLI::App& root, const GlobalOptions& options)>;

struct CommandInfo {
  int order;  // position in --help
  CommandSetup setup;
};

std::vector<CommandInfo>& commandRegistry();

struct CommandRegistration {
  CommandRegistration(int order, CommandSetup setup) {
    commandRegistry().push_back({order, std::move(setup)});
  }
};

}  // namespace reachlab::cli
