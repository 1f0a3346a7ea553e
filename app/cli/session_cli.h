// Opening a session for a CLI command: invalid files become InputError (exit status 3).
#pragma once

#include <iostream>
#include <memory>
#include <string>

#include "cli/command.h"
#include "reachlab/sessions/errors.h"
#include "reachlab/sessions/session_reader.h"

namespace reachlab::cli {

// The reader's findings (a crash-cut tail, a recovered truncation) go to stderr, so no command
// works on a damaged file in silence; `info` lists them itself (print_warnings false).
inline std::unique_ptr<sessions::SessionReader> openSession(const std::string& path,
                                                            bool print_warnings = true) {
  try {
    auto reader = std::make_unique<sessions::SessionReader>(path);
    if (print_warnings)
      for (const auto& w : reader->warnings())
        std::cerr << "reachlab-cli: warning: " << path << ": " << w << '\n';
    return reader;
  } catch (const sessions::FormatError& e) {
    throw InputError(e.what());
  } catch (const sessions::IoError& e) {
    throw InputError(e.what());
  }
}

// Reads every analysis of the session: `info` validates the whole file (InputError, exit 3,
// naming the damaged analysis); `report` and `export` warn on stderr about an analysis they do
// not use instead of passing over the damage in silence.
inline void checkAnalyses(const sessions::SessionReader& reader, bool warn_only) {
  try {
    for (const auto& d : sessions::damagedAnalyses(reader)) {
      if (!warn_only) throw InputError(d.message);
      std::cerr << "reachlab-cli: warning: " << d.message << " (analysis '" << d.name << "' skipped)\n";
    }
  } catch (const sessions::FormatError& e) {
    throw InputError(e.what());
  }
}

}  // namespace reachlab::cli
