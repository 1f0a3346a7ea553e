// Where stereo frames come from: live cameras, video files, image folders, the synthetic
// performer or a recorded session. A source that ends or disconnects reports it as a state.
#pragma once

#include <optional>
#include <string>

#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/sources/stereo_frame.h"

namespace reachlab::pipeline {

enum class SourceState { Ok, EndOfStream, Disconnected, Error };

struct SourceStatus {
  SourceState state = SourceState::Ok;
  std::string message;  // set when state != Ok: what happened, naming the device or file
};

// Prepares `image` to be decoded into again: keeps its buffer when this Mat is the only one
// holding it (the decoder then writes in place, no allocation once the size is known), lets go
// of it when someone else still holds it (a frame handed on is never written again).
inline void detachIfShared(cv::Mat& image) {
  if (image.u && image.u->refcount > 1) image.release();
}

class FrameSource {
 public:
  virtual ~FrameSource() = default;
  // Fills `frame` with the next stereo pair. Never throws for expected conditions (end of
  // file, camera unplugged); returns the state instead.
  virtual SourceStatus next(StereoFrame& frame) = 0;
  // Starts again from the beginning (files, synthetic) or reopens the devices (cameras).
  virtual SourceStatus restart() = 0;
  // Human-readable description for the UI and logs, e.g. "synthetic: imaginary-box".
  virtual std::string describe() const = 0;
  // The calibration the source knows (synthetic rig, recorded session), if any.
  virtual std::optional<StereoCalibration> calibration() const { return std::nullopt; }
  // Nominal frame rate, frames per second (0 when unknown).
  virtual double frameRate() const { return 0.0; }
  // The skeleton of the body whose true joints the frames carry (StereoFrame::truth), when the
  // source knows it: the synthetic performer's own segment sizes, not the clicked ones.
  virtual std::optional<ik::Skeleton> truthSkeleton() const { return std::nullopt; }
};

}  // namespace reachlab::pipeline
