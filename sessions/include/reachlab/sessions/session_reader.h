// Opening a session file with validation: everything a session holds is checked on open
// (type, version, datasets, shapes, values) and loaded, so later access cannot fail halfway.
#pragma once

#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "reachlab/sessions/session_types.h"

namespace reachlab::sessions {

class SessionReader {
 public:
  // Opens and validates `path`, loading metadata and every per-frame column (not images).
  // Throws IoError when the file is missing or unreadable, FormatError when it is not an
  // HDF5 file, not a ReachLab session, of a newer format version, or has a missing,
  // misshapen, truncated or corrupted dataset — the message names the file and dataset.
  // A recording cut short by a crash opens with its flushed frames (see warnings()).
  explicit SessionReader(const std::string& path);
  ~SessionReader();
  SessionReader(SessionReader&&) noexcept;
  SessionReader& operator=(SessionReader&&) noexcept;

  const std::string& path() const;
  int formatVersion() const;
  const SessionMetadata& metadata() const;
  const RecordingStatus& recording() const;
  const FrameColumns& frames() const;
  std::size_t frameCount() const;
  ImageStorage imageStorage() const;
  // Recoverable findings, e.g. a crash-cut tail or uneven dataset lengths (already handled).
  const std::vector<std::string>& warnings() const;

  // Decodes frame `i`'s stereo pair (BGR, 8-bit) into `left` and `right`, reusing their
  // buffers unless someone else still holds them (no image allocation per frame then).
  // Returns false, images untouched, when the session stores no images or that frame's were
  // dropped. Throws std::out_of_range for a bad index and FormatError when the stored bytes
  // do not decode. Thread-safe.
  bool readImages(std::size_t i, cv::Mat& left, cv::Mat& right) const;

  // Names under /analyses (reanalysis results), sorted.
  std::vector<std::string> analysisNames() const;
  // Reads and validates one analysis; FormatError naming the dataset when damaged,
  // std::invalid_argument when no analysis has that name.
  Analysis readAnalysis(const std::string& name) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

// A stored analysis that does not read, and the reader's message why.
struct DamagedAnalysis {
  std::string name;
  std::string message;
};
// Reads every stored analysis (all their data: damage shows only when read, through the
// datasets' checksums) and lists those that fail, in name order. What `info` refuses a file
// for, `report` and `export` warn about, and the session player says on opening. Throws
// FormatError when /analyses itself is damaged.
std::vector<DamagedAnalysis> damagedAnalyses(const SessionReader& reader);

}  // namespace reachlab::sessions
