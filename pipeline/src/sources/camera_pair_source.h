// Stereo frames from two live capture devices (cv::VideoCapture), each pair made of the two
// frames with the nearest capture timestamps.
#pragma once

#include <chrono>
#include <opencv2/videoio.hpp>
#include <string>

#include "reachlab/pipeline/sources/frame_source.h"

namespace reachlab::pipeline {

// Which device to grab again so the pair's timestamps are nearest: the one whose frame is
// older by more than half a frame period (`tolerance_s`), or neither. Grabbing the lagging
// camera once more brings its next frame closer to the other's.
enum class PairingStep { Pair, GrabLeftAgain, GrabRightAgain };
PairingStep nearestTimestampStep(double t_left_s, double t_right_s, double tolerance_s);

struct CameraPairOptions {
  int api = cv::CAP_V4L2;    // capture backend; V4L2 fails fast on a missing device
  double frame_rate = 30.0;  // requested, and the pairing tolerance is half its period
  cv::Size size{640, 480};   // requested capture size (0x0: the device's default)
  int max_extra_grabs = 2;   // per camera and pair, while re-pairing
};

class CameraPairSource : public FrameSource {
 public:
  // Opens both devices. Never throws for a missing or busy device: next() then reports
  // Disconnected naming it; restart() tries to open again.
  CameraPairSource(int left_index, int right_index, CameraPairOptions options = {});

  // Grabs both, re-grabs the lagging one while the timestamps differ by more than half a
  // period, retrieves both into the frame's images (their buffers reused unless someone else
  // still holds them). t_s is the mean of the two capture times,
  // seconds since the source (re)started. A device that stops delivering frames: Disconnected.
  SourceStatus next(StereoFrame& frame) override;
  // Releases and reopens both devices.
  SourceStatus restart() override;
  std::string describe() const override;
  double frameRate() const override { return m_options.frame_rate; }

  // |t_left - t_right| of the last pair, seconds.
  double lastPairSkew() const { return m_last_skew_s; }

 private:
  SourceStatus open();
  bool grab(int side, double& t_s);
  int m_index[2];
  CameraPairOptions m_options;
  cv::VideoCapture m_capture[2];
  SourceStatus m_open_status;
  std::chrono::steady_clock::time_point m_start;
  std::int64_t m_frame_index = 0;
  double m_last_skew_s = 0.0;
};

}  // namespace reachlab::pipeline
