// Opening a session for a CLI command: invalid files become InputError (exit status 3).
#pragma once

#include <memory>
#include <string>

#include "cli/command.h"
#include "reachlab/sessions/errors.h"
#include "reachlab/sessions/session_reader.h"

namespace reachlab::cli {

inline std::unique_ptr<sessions::SessionReader> openSession(const std::string& path) {
  try {
    return std::make_unique<sessions::SessionReader>(path);
  } catch (const sessions::FormatError& e) {
    throw InputError(e.what());
  } catch (const sessions::IoError& e) {
    throw InputError(e.what());
  }
}

}  // namespace reachlab::cli
