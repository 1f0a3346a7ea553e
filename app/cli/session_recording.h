// Recording a frame source into a session file from the CLI (`synth --out x.h5`, `track`):
// the full FramePipeline (vision, both solvers) on the Runner, every result to a SessionWriter.
#pragma once

#include <memory>
#include <string>

#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/frame_source.h"
#include "reachlab/sessions/session_writer.h"

namespace reachlab::cli {

struct RecordingSummary {
  sessions::SessionWriterStats stats;
  double wall_s = 0;
  std::int64_t frames = 0;
  std::string source;
};

// Runs `source` through a FramePipeline (vision + analytic + PIK 5 steps) as fast as the
// machine allows (or paced to real time) and records it to `path`. Throws InputError when the
// source has no calibration, std::runtime_error when recording fails.
RecordingSummary recordSession(std::unique_ptr<pipeline::FrameSource> source, const ik::Skeleton& skeleton,
                               const std::string& path, const sessions::SessionWriterOptions& options,
                               bool real_time, bool progress);

// Text progress bar on stderr: "\r  label [#####.....]  45 %".
void printProgress(const std::string& label, double fraction);

}  // namespace reachlab::cli
