// Stereo frames from two video files recorded by the two cameras, frame k of one paired
// with frame k of the other.
#pragma once

#include <opencv2/videoio.hpp>
#include <string>

#include "reachlab/pipeline/sources/frame_source.h"

namespace reachlab::pipeline {

class VideoPairSource : public FrameSource {
 public:
  // Throws FrameSourceError when a file is missing or cannot be opened as video.
  VideoPairSource(const std::string& left_path, const std::string& right_path);

  // Frame k of both files; t_s = k / frameRate(). EndOfStream when either file ends (the
  // message says which, after how many frames, and the other file's length if it differs).
  // Frames of different sizes in the two files give Error. Decoded into the frame's images,
  // whose buffers are reused unless someone else still holds them.
  SourceStatus next(StereoFrame& frame) override;
  // Reopens both files from their first frame.
  SourceStatus restart() override;
  std::string describe() const override;
  double frameRate() const override { return m_fps; }

  // Frame counts the containers declare (-1 when unknown) and a warning when they differ
  // (empty otherwise); the end-of-stream message repeats it.
  long long leftFrameCount() const { return m_count[0]; }
  long long rightFrameCount() const { return m_count[1]; }
  const std::string& lengthWarning() const { return m_length_warning; }

 private:
  bool open();
  std::string m_path[2];
  cv::VideoCapture m_capture[2];
  long long m_count[2] = {-1, -1};
  double m_fps = 0.0;
  std::string m_length_warning;
  std::int64_t m_index = 0;
};

}  // namespace reachlab::pipeline
