// Stereo frames from two folders or globs of images, paired by sorted name.
#include "sources/image_folder_source.h"

#include <fcntl.h>
#include <glob.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <filesystem>

#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/sources/frame_source_spec.h"
#include "reachlab/pipeline/sources/image_decode.h"

namespace reachlab::pipeline {
namespace {

bool isImageName(const std::filesystem::path& p) {
  std::string ext = p.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  for (const char* known : {".png", ".jpg", ".jpeg", ".bmp", ".tif", ".tiff", ".ppm", ".pgm"})
    if (ext == known) return true;
  return false;
}

std::string sizeText(cv::Size s) {
  return std::to_string(s.width) + "x" + std::to_string(s.height);
}

// The whole file into `bytes` (capacity kept between calls: no allocation once the largest
// file was read). POSIX calls, not a stream, which would allocate its buffer on every open.
bool readFile(const std::string& path, std::vector<uchar>& bytes) {
  // Non-blocking open and a regular-file check: a FIFO named like an image must not block.
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NONBLOCK);
  if (fd < 0) return false;
  struct stat st {};
  bool ok = ::fstat(fd, &st) == 0 && S_ISREG(st.st_mode) && st.st_size > 0;
  if (ok) {
    bytes.resize(static_cast<std::size_t>(st.st_size));
    std::size_t done = 0;
    while (ok && done < bytes.size()) {
      const ssize_t n = ::read(fd, bytes.data() + done, bytes.size() - done);
      ok = n > 0;
      if (ok) done += static_cast<std::size_t>(n);
    }
  }
  ::close(fd);
  return ok;
}

// Decodes `path` into `image`, reusing its buffer unless someone else holds it.
// A PNG/JPEG header declaring more than kMaxImageSide a side is refused before decoding: OpenCV
// would allocate the whole image first (a 20000x20000 frame is 1.2 GB).
bool decodeInto(const std::string& path, std::vector<uchar>& bytes, cv::Mat& image) {
  if (!readFile(path, bytes)) return false;
  if (const auto size = encodedImageSize(bytes);
      size && (size->width > kMaxImageSide || size->height > kMaxImageSide))
    return false;
  return decodeImageInto(bytes, image);
}

}  // namespace

std::vector<std::string> listImageFiles(const std::string& folder_or_glob) {
  std::vector<std::string> files;
  std::error_code ec;
  if (std::filesystem::is_directory(folder_or_glob, ec)) {
    for (const auto& entry : std::filesystem::directory_iterator(folder_or_glob, ec))
      if (entry.is_regular_file(ec) && isImageName(entry.path())) files.push_back(entry.path().string());
  } else {
    glob_t result{};
    if (::glob(folder_or_glob.c_str(), 0, nullptr, &result) == 0)
      for (std::size_t i = 0; i < result.gl_pathc; ++i) files.emplace_back(result.gl_pathv[i]);
    globfree(&result);
  }
  std::sort(files.begin(), files.end());
  return files;
}

ImageFolderSource::ImageFolderSource(const std::string& left, const std::string& right, double frame_rate)
    : m_left(listImageFiles(left)),
      m_right(listImageFiles(right)),
      m_left_spec(left),
      m_right_spec(right),
      m_frame_rate(frame_rate > 0.0 ? frame_rate : 30.0) {
  for (const auto& [files, spec] : {std::pair{&m_left, &left}, std::pair{&m_right, &right}})
    if (files->empty())
      throw FrameSourceError("images: '" + *spec + "' is not a folder with images and matches no file");
  if (m_left.size() != m_right.size()) {
    const bool left_longer = m_left.size() > m_right.size();
    const std::string& extra = left_longer ? m_left[m_right.size()] : m_right[m_left.size()];
    throw FrameSourceError("images: " + std::to_string(m_left.size()) + " left images ('" + left + "') but " +
                           std::to_string(m_right.size()) + " right images ('" + right +
                           "'); first unpaired: " + extra);
  }
}

SourceStatus ImageFolderSource::next(StereoFrame& frame) {
  if (m_next >= m_left.size())
    return {SourceState::EndOfStream, "images: end after " + std::to_string(m_left.size()) + " pairs"};
  const std::size_t k = m_next++;
  // Decoded into the frame's own buffers unless someone still holds them.
  cv::Mat& left = frame.left;
  cv::Mat& right = frame.right;
  if (!decodeInto(m_left[k], m_bytes, left))
    return {SourceState::Error, m_left[k] + ": unreadable or not an image"};
  if (!decodeInto(m_right[k], m_bytes, right))
    return {SourceState::Error, m_right[k] + ": unreadable or not an image"};
  if (left.size() != right.size())
    return {SourceState::Error, m_left[k] + " is " + sizeText(left.size()) + " but " + m_right[k] + " is " +
                                    sizeText(right.size())};
  if (m_size.empty()) m_size = left.size();
  if (left.size() != m_size)
    return {SourceState::Error, m_left[k] + " and " + m_right[k] + " are " + sizeText(left.size()) +
                                    " but the first pair was " + sizeText(m_size)};
  frame.index = static_cast<std::int64_t>(k);
  frame.t_s = static_cast<double>(k) / m_frame_rate;
  frame.truth.reset();
  return {};
}

SourceStatus ImageFolderSource::restart() {
  m_next = 0;
  m_size = {};
  return {};
}

std::string ImageFolderSource::describe() const {
  return "images: " + m_left_spec + " + " + m_right_spec + " (" + std::to_string(m_left.size()) + " pairs)";
}

}  // namespace reachlab::pipeline
