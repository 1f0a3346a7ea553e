#include "session_frame_source.h"

#include "reachlab/sessions/errors.h"

namespace reachlab::sessions {

SessionFrameSource::SessionFrameSource(const std::string& path)
    : m_reader(std::make_shared<const SessionReader>(path)) {}

SessionFrameSource::SessionFrameSource(std::shared_ptr<const SessionReader> reader)
    : m_reader(std::move(reader)) {
  if (!m_reader) throw std::invalid_argument("SessionFrameSource needs a reader");
}

pipeline::SourceStatus SessionFrameSource::next(pipeline::StereoFrame& frame) {
  const FrameColumns& f = m_reader->frames();
  if (m_next >= f.size()) return {pipeline::SourceState::EndOfStream, "end of session " + m_reader->path()};
  const std::size_t i = m_next++;
  frame.index = f.index[i];
  frame.t_s = f.t_s[i];
  frame.truth = i < f.truth.size() ? f.truth[i] : std::nullopt;
  try {
    // Into the frame's own buffers when nobody else holds them; no images stored: none.
    if (!m_reader->readImages(i, frame.left, frame.right)) {
      frame.left.release();
      frame.right.release();
    }
  } catch (const FormatError& e) {
    return {pipeline::SourceState::Error, e.what()};
  }
  return {};
}

pipeline::SourceStatus SessionFrameSource::restart() {
  m_next = 0;
  return {};
}

std::string SessionFrameSource::describe() const {
  return "session: " + m_reader->path() + " (" + std::to_string(m_reader->frameCount()) + " frames, images " +
         imageStorageName(m_reader->imageStorage()) + ")";
}

std::optional<pipeline::StereoCalibration> SessionFrameSource::calibration() const {
  return m_reader->metadata().calibration;
}

double SessionFrameSource::frameRate() const {
  return m_reader->metadata().frame_rate;
}

}  // namespace reachlab::sessions
