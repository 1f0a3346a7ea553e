// Stereo frames from two video files, frame k with frame k.
#include "sources/video_pair_source.h"

#include <cmath>
#include <filesystem>

#include "reachlab/pipeline/sources/frame_source_spec.h"

namespace reachlab::pipeline {
namespace {

const char* kSide[2] = {"left", "right"};

std::string sizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

}  // namespace

VideoPairSource::VideoPairSource(const std::string& left_path, const std::string& right_path)
    : m_path{left_path, right_path} {
  for (int s = 0; s < 2; ++s)
    if (!std::filesystem::is_regular_file(m_path[s]))
      throw FrameSourceError(std::string("video: ") + kSide[s] + " file " + m_path[s] + " does not exist");
  if (!open()) {
    const int bad = m_capture[0].isOpened() ? 1 : 0;
    throw FrameSourceError(std::string("video: cannot open ") + kSide[bad] + " file " + m_path[bad] +
                           " as a video");
  }
  const double fps[2] = {m_capture[0].get(cv::CAP_PROP_FPS), m_capture[1].get(cv::CAP_PROP_FPS)};
  m_fps = std::isfinite(fps[0]) && fps[0] > 0.0 ? fps[0] : 30.0;
  for (int s = 0; s < 2; ++s) {
    const double n = m_capture[s].get(cv::CAP_PROP_FRAME_COUNT);
    m_count[s] = std::isfinite(n) && n > 0.0 ? static_cast<long long>(std::llround(n)) : -1;
  }
  if (m_count[0] >= 0 && m_count[1] >= 0 && m_count[0] != m_count[1])
    m_length_warning = "video lengths differ: " + m_path[0] + " has " + std::to_string(m_count[0]) +
                       " frames, " + m_path[1] + " has " + std::to_string(m_count[1]) + " frames" +
                       "; the pair ends with the shorter one";
  if (std::isfinite(fps[1]) && fps[1] > 0.0 && std::abs(fps[1] - m_fps) > 1e-3) {
    if (!m_length_warning.empty()) m_length_warning += "; ";
    m_length_warning +=
        "frame rates differ: " + std::to_string(m_fps) + " vs " + std::to_string(fps[1]) + " fps";
  }
}

bool VideoPairSource::open() {
  for (int s = 0; s < 2; ++s) {
    m_capture[s].release();
    // FFmpeg reads the usual containers; fall back to whatever backend accepts the file.
    if (!m_capture[s].open(m_path[s], cv::CAP_FFMPEG) && !m_capture[s].open(m_path[s], cv::CAP_ANY))
      return false;
  }
  m_index = 0;
  return true;
}

SourceStatus VideoPairSource::next(StereoFrame& frame) {
  // Decoded into the frame's own buffers unless someone still holds them (no allocation per
  // frame once the size is known; a published frame is never overwritten).
  cv::Mat* image[2] = {&frame.left, &frame.right};
  for (int s = 0; s < 2; ++s) {
    detachIfShared(*image[s]);
    if (!m_capture[s].isOpened() || !m_capture[s].read(*image[s]) || image[s]->empty()) {
      std::string message = std::string("video: ") + kSide[s] + " file " + m_path[s] + " ended after " +
                            std::to_string(m_index) + " frames";
      if (!m_length_warning.empty()) message += " (" + m_length_warning + ")";
      return {SourceState::EndOfStream, message};
    }
  }
  if (image[0]->size() != image[1]->size())
    return {SourceState::Error, "video: frame " + std::to_string(m_index) + " is " +
                                    sizeText(image[0]->size()) + " in " + m_path[0] + " but " +
                                    sizeText(image[1]->size()) + " in " + m_path[1]};
  frame.index = m_index;
  frame.t_s = static_cast<double>(m_index) / m_fps;
  frame.truth.reset();
  ++m_index;
  return {};
}

SourceStatus VideoPairSource::restart() {
  if (!open()) return {SourceState::Error, "video: cannot reopen " + m_path[0] + " / " + m_path[1]};
  return {};
}

std::string VideoPairSource::describe() const {
  return "video: " + m_path[0] + " + " + m_path[1];
}

}  // namespace reachlab::pipeline
