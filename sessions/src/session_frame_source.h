// A recorded session as a FrameSource: replays its stereo pairs (when recorded), times and
// ground truth, so the Runner and FramePipeline can play back or reanalyse a recording.
#pragma once

#include <memory>
#include <string>

#include "reachlab/pipeline/sources/frame_source.h"
#include "reachlab/sessions/session_reader.h"

namespace reachlab::sessions {

class SessionFrameSource final : public pipeline::FrameSource {
 public:
  // Opens and validates `path` (throws as SessionReader does).
  explicit SessionFrameSource(const std::string& path);
  explicit SessionFrameSource(std::shared_ptr<const SessionReader> reader);

  // Frames in recorded order with their recorded index and time; images are empty when the
  // session stored none (or dropped that frame's). A frame whose stored images do not decode
  // ends the stream with state Error naming the frame.
  pipeline::SourceStatus next(pipeline::StereoFrame& frame) override;
  pipeline::SourceStatus restart() override;
  std::string describe() const override;
  std::optional<pipeline::StereoCalibration> calibration() const override;
  double frameRate() const override;

  const SessionReader& reader() const { return *m_reader; }

 private:
  std::shared_ptr<const SessionReader> m_reader;
  std::size_t m_next = 0;
};

}  // namespace reachlab::sessions
