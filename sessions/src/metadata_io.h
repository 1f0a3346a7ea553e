// Session-wide metadata in the file: root attributes, /calibration (numeric datasets),
// /skeleton (JSON + rest positions), /settings and /scene (JSON string attributes).
#pragma once

#include <H5Cpp.h>

#include "reachlab/sessions/session_types.h"

namespace reachlab::sessions::detail {

void writeMetadata(H5::H5File& file, const SessionMetadata& metadata, ImageStorage images);
// Validates and reads what writeMetadata wrote; FormatError naming the attribute/dataset.
SessionMetadata readMetadata(const H5::H5File& file);

std::string skeletonToJson(const ik::Skeleton& skeleton);

}  // namespace reachlab::sessions::detail
