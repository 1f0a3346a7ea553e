// Two live cameras paired by nearest capture timestamp.
#include "sources/camera_pair_source.h"

namespace reachlab::pipeline {
namespace {
const char* kSide[2] = {"left", "right"};
}

PairingStep nearestTimestampStep(double t_left_s, double t_right_s, double tolerance_s) {
  if (t_left_s < t_right_s - tolerance_s) return PairingStep::GrabLeftAgain;
  if (t_right_s < t_left_s - tolerance_s) return PairingStep::GrabRightAgain;
  return PairingStep::Pair;
}

CameraPairSource::CameraPairSource(int left_index, int right_index, CameraPairOptions options)
    : m_index{left_index, right_index}, m_options(options) {
  m_open_status = open();
}

SourceStatus CameraPairSource::open() {
  m_start = std::chrono::steady_clock::now();
  m_frame_index = 0;
  for (int s = 0; s < 2; ++s) {
    m_capture[s].release();
    bool opened = false;
    try {
      opened = m_index[s] >= 0 && m_capture[s].open(m_index[s], m_options.api);
    } catch (const cv::Exception&) {
      opened = false;
    }
    if (!opened) {
      m_capture[s].release();
      return {SourceState::Disconnected, std::string("camera ") + std::to_string(m_index[s]) + " (" +
                                             kSide[s] +
                                             ") cannot be opened: no such device, busy, or unplugged"};
    }
    if (m_options.size.area() > 0) {
      m_capture[s].set(cv::CAP_PROP_FRAME_WIDTH, m_options.size.width);
      m_capture[s].set(cv::CAP_PROP_FRAME_HEIGHT, m_options.size.height);
    }
    if (m_options.frame_rate > 0.0) m_capture[s].set(cv::CAP_PROP_FPS, m_options.frame_rate);
  }
  return {};
}

// Capture time is taken when grab() returns, on the steady clock shared by both cameras.
bool CameraPairSource::grab(int side, double& t_s) {
  bool ok = false;
  try {
    ok = m_capture[side].grab();
  } catch (const cv::Exception&) {
    ok = false;
  }
  t_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - m_start).count();
  return ok;
}

SourceStatus CameraPairSource::next(StereoFrame& frame) {
  if (m_open_status.state != SourceState::Ok) return m_open_status;
  auto lost = [this](int s) {
    m_capture[s].release();
    m_open_status = {SourceState::Disconnected, std::string("camera ") + std::to_string(m_index[s]) + " (" +
                                                    kSide[s] + ") stopped delivering frames (disconnected?)"};
    return m_open_status;
  };
  double t[2];
  for (int s = 0; s < 2; ++s)
    if (!grab(s, t[s])) return lost(s);
  const double tolerance = m_options.frame_rate > 0.0 ? 0.5 / m_options.frame_rate : 1.0 / 60.0;
  int extra[2] = {0, 0};
  for (;;) {
    const PairingStep step = nearestTimestampStep(t[0], t[1], tolerance);
    const int s = step == PairingStep::GrabLeftAgain ? 0 : step == PairingStep::GrabRightAgain ? 1 : -1;
    if (s < 0 || extra[s] >= m_options.max_extra_grabs) break;
    ++extra[s];
    if (!grab(s, t[s])) return lost(s);
  }
  // Retrieved into the frame's own buffers unless someone still holds them (as the video pair).
  cv::Mat* image[2] = {&frame.left, &frame.right};
  for (int s = 0; s < 2; ++s) {
    detachIfShared(*image[s]);
    bool ok = false;
    try {
      ok = m_capture[s].retrieve(*image[s]) && !image[s]->empty();
    } catch (const cv::Exception&) {
      ok = false;
    }
    if (!ok) return lost(s);
  }
  m_last_skew_s = std::abs(t[0] - t[1]);
  frame.index = m_frame_index++;
  frame.t_s = 0.5 * (t[0] + t[1]);
  frame.truth.reset();
  return {};
}

SourceStatus CameraPairSource::restart() {
  m_open_status = open();
  return m_open_status;
}

std::string CameraPairSource::describe() const {
  return "camera: " + std::to_string(m_index[0]) + " + " + std::to_string(m_index[1]);
}

}  // namespace reachlab::pipeline
