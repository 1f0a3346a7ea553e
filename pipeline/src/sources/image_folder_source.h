// Stereo frames from two folders (or two globs) of still images, paired by sorted file name:
// offline tests, recorded sequences exported as images.
#pragma once

#include <string>
#include <vector>

#include "reachlab/pipeline/sources/frame_source.h"

namespace reachlab::pipeline {

class ImageFolderSource : public FrameSource {
 public:
  // `left`/`right`: a directory (every .png .jpg .jpeg .bmp .tif .tiff .ppm .pgm inside, not
  // recursive) or a glob pattern. Files are sorted by name and paired in order. Frame k has
  // t_s = k / frame_rate. Throws FrameSourceError when a side matches no image or the counts
  // differ (naming the first unpaired file). Images are read lazily in next().
  ImageFolderSource(const std::string& left, const std::string& right, double frame_rate = 30.0);

  // Reads the next pair (BGR, 8-bit) into the frame's images, reusing their buffers unless
  // someone else still holds them (no image allocation per frame then). An unreadable image, a left/right
  // size mismatch or a size differing from the first frame returns Error naming the files;
  // that pair is consumed, so the following call tries the next pair. After the last pair:
  // EndOfStream.
  SourceStatus next(StereoFrame& frame) override;
  SourceStatus restart() override;
  std::string describe() const override;
  double frameRate() const override { return m_frame_rate; }

  const std::vector<std::string>& leftFiles() const { return m_left; }
  const std::vector<std::string>& rightFiles() const { return m_right; }

 private:
  std::vector<std::string> m_left, m_right;
  std::string m_left_spec, m_right_spec;
  double m_frame_rate;
  std::size_t m_next = 0;
  cv::Size m_size;             // size of the first frame read since the (re)start
  std::vector<uchar> m_bytes;  // the encoded file being decoded, reused
};

// Image files for one side: a directory's images or a glob's matches, sorted by name.
std::vector<std::string> listImageFiles(const std::string& folder_or_glob);

}  // namespace reachlab::pipeline
