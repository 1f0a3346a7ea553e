#include "reachlab/sessions/session_reader.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <opencv2/imgcodecs.hpp>
#include <stdexcept>

#include "h5_io.h"
#include "h5_structure.h"
#include "hdf5_errors.h"
#include "metadata_io.h"
#include "reachlab/ik/legs.h"
#include "reachlab/pipeline/sources/frame_source.h"
#include "reachlab/pipeline/sources/image_decode.h"
#include "reachlab/sessions/errors.h"
#include "session_recovery.h"
#include "session_schema.h"

namespace reachlab::sessions {

using detail::readDoubles;
using detail::readInts;
using detail::requireCompactLinks;
using detail::rowCount;

namespace {

constexpr std::size_t kJoints = ik::kJointCount;
// A recovered file this small holds only what HDF5 writes when it creates the file.
constexpr std::size_t kNothingFlushedBytes = 4096;

// Per-frame datasets of a group, recursively, with their row counts (images excluded).
void collectRowCounts(const H5::Group& group, const std::string& path,
                      std::vector<std::pair<std::string, std::size_t>>& out) {
  requireCompactLinks(group, path);
  const hsize_t n = group.getNumObjs();
  for (hsize_t i = 0; i < n; ++i) {
    const std::string name = group.getObjnameByIdx(i);
    const std::string full = path + "/" + name;
    const H5O_type_t type = group.childObjType(name);
    if (type == H5O_TYPE_GROUP) {
      if (name == "images") continue;  // flat byte datasets are not per-frame
      collectRowCounts(group.openGroup(name), full, out);
    } else if (type == H5O_TYPE_DATASET) {
      out.emplace_back(full, rowCount(group, name, path));
    }
  }
}

// Format 1 ground truth has no legs: placed under a rigid lower body as its postures' are, and
// left unprojected (pixels NaN: no view draws an inferred joint as if it were seen).
void inferLegs(const ik::Skeleton& skeleton, pipeline::GroundTruth& truth) {
  ik::Posture posture;
  posture.p_W = truth.p_W;
  ik::placeLegsUnderRigidLowerBody(skeleton, Eigen::Matrix3d::Identity(), posture);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t j = ik::kUpperJointCount; j < kJoints; ++j) {
    truth.p_W[j] = posture.p_W[j];
    truth.left_px[j] = truth.right_px[j] = cv::Point2d(nan, nan);
  }
}

}  // namespace

struct SessionReader::Impl {
  std::string path;
  mutable std::mutex mutex;  // HDF5 handles below, for readImages/readAnalysis
  H5::H5File file;
  int version = 0;
  SessionMetadata metadata;
  RecordingStatus recording;
  FrameColumns frames;
  ImageStorage storage = ImageStorage::None;
  std::vector<std::string> warnings;
  // Images
  cv::Size image_size;
  std::vector<std::uint8_t> image_present;                                     // Raw
  std::vector<std::int64_t> left_offset, left_size, right_offset, right_size;  // Jpeg/Png
  H5::DataSet left_ds, right_ds;                                               // raw frames or byte datasets
  mutable std::vector<uchar> encoded;  // one frame's JPEG/PNG bytes, reused (under `mutex`)

  void open();
  // The skeleton that places a format-1 file's legs: its own, else the default adult one.
  ik::Skeleton legSkeleton() const { return metadata.skeleton ? *metadata.skeleton : ik::defaultSkeleton(); }
  void readRecording();
  void readFrames();
  void readImageIndex(const H5::Group& images, std::size_t rows);
  void readTruth(const H5::Group& truth, std::size_t rows, const ik::Skeleton& legs);
};

SessionReader::SessionReader(const std::string& path) : m_impl(std::make_unique<Impl>()) {
  detail::silenceHdf5();
  m_impl->path = path;
  if (!isHdf5File(path))
    throw FormatError(path + " is not an HDF5 file (no HDF5 signature): not a ReachLab session");
  try {
    m_impl->open();
  } catch (const FormatError& e) {
    throw FormatError(path + ": " + e.what());
  } catch (const H5::Exception& e) {
    throw FormatError(path + ": damaged session file: " + detail::describe(e));
  } catch (const std::bad_alloc&) {
    throw FormatError(path + ": damaged session file: a dataset claims an impossible size");
  } catch (const std::length_error&) {
    throw FormatError(path + ": damaged session file: a dataset claims an impossible size");
  }
}

SessionReader::~SessionReader() = default;
SessionReader::SessionReader(SessionReader&&) noexcept = default;
SessionReader& SessionReader::operator=(SessionReader&&) noexcept = default;

void SessionReader::Impl::open() {
  // Strong close: closing the file closes whatever a damaged file left open.
  H5::FileAccPropList strong;
  strong.setFcloseDegree(H5F_CLOSE_STRONG);
  // A SWMR reader retries a failed metadata checksum (default 100 times, sleeping longer each
  // time) in case the writer is mid-flush. Our writer is gone when we read, so a bad checksum
  // is damage: two attempts, not minutes (found by the fuzzer as a "hang").
  H5Pset_metadata_read_attempts(strong.getId(), 2);
  try {
    file = H5::H5File(path, H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT, strong);
  } catch (const H5::Exception& plain) {
    // A recording whose process died is still marked "open for SWMR writing"; a SWMR reader
    // may open it and sees everything up to the last flush.
    const std::string first = detail::describe(plain);
    try {
      file = H5::H5File(path, H5F_ACC_RDONLY | H5F_ACC_SWMR_READ, H5::FileCreatPropList::DEFAULT, strong);
      warnings.push_back(
          "the recording was not closed (process killed or writer failed); reading what was flushed");
    } catch (const H5::Exception&) {
      // A write error (full disk) leaves space allocated past the physical end of the file;
      // a recorder killed before its first frame leaves the file marked open for write. The
      // metadata that was flushed is intact either way: read it from memory (session_recovery.h).
      auto recovery = detail::recoveryImage(path, first);
      if (!recovery) throw FormatError("HDF5 cannot open it (damaged or truncated file?): " + first);
      H5::FileAccPropList access;
      access.setFcloseDegree(H5F_CLOSE_STRONG);
      H5Pset_fapl_core(access.getId(), 1 << 20, 0);
      H5Pset_file_image(access.getId(), recovery->bytes.data(), recovery->bytes.size());
      try {
        // The name only labels the memory image (the core driver would open a real file of that name).
        file =
            H5::H5File(path + ".in-memory-recovery", H5F_ACC_RDONLY, H5::FileCreatPropList::DEFAULT, access);
      } catch (const H5::Exception& recovered) {
        std::error_code size_error;
        if (recovery->bytes.size() <= kNothingFlushedBytes)
          throw FormatError("the recorder stopped before it wrote anything but the file header (" +
                            std::to_string(std::filesystem::file_size(path, size_error)) +
                            " bytes): nothing was flushed, no frame to read");
        throw FormatError("HDF5 cannot open it (damaged or truncated file?): " + first +
                          "; reading the intact part failed too: " + detail::describe(recovered));
      }
      warnings.push_back(recovery->warning);  // HDF5 keeps its own copy of the image
    }
  }
  H5::Group root;
  try {
    root = file.openGroup("/");
  } catch (const H5::Exception& e) {
    // A recorder killed between creating the file and its first flush (before the writer built
    // sessions under a temporary name) left only the superblock.
    std::error_code size_error;
    const auto bytes = std::filesystem::file_size(path, size_error);
    if (!size_error && bytes <= kNothingFlushedBytes)
      throw FormatError("the recorder stopped before it wrote anything but the file header (" +
                        std::to_string(bytes) + " bytes): nothing was flushed, no frame to read");
    throw;
  }
  const auto tag = detail::readStringAttribute(root, "reachlab_format");
  if (!tag || *tag != detail::kFormatTag)
    throw FormatError("an HDF5 file but not a ReachLab session (root attribute reachlab_format is " +
                      (tag ? "'" + *tag + "'" : std::string("missing")) + ", expected '" +
                      detail::kFormatTag + "')");
  detail::checkLinkStructure(file);  // before anything is opened by name
  const auto v = detail::readIntAttribute(root, "format_version");
  if (!v) throw FormatError("missing root attribute format_version");
  if (*v > kSessionFormatVersion)
    throw FormatError("format version " + std::to_string(*v) + " is newer than this build reads (" +
                      std::to_string(kSessionFormatVersion) + "): update ReachLab to open it");
  if (*v < 1) throw FormatError("format_version " + std::to_string(*v) + " is not a valid version");
  version = static_cast<int>(*v);
  metadata = detail::readMetadata(file);
  const std::string storage_name = detail::readStringAttribute(root, "image_storage").value_or("none");
  try {
    storage = parseImageStorage(storage_name);
  } catch (const std::invalid_argument&) {
    throw FormatError("root attribute image_storage is '" + storage_name + "', expected none|raw|jpeg|png");
  }
  readRecording();
  readFrames();
}

void SessionReader::Impl::readRecording() {
  if (!file.nameExists("recording")) throw FormatError("missing group /recording");
  H5::Group g = file.openGroup("recording");
  const auto counters = readInts(g, "counters", "/recording", 6, {});
  recording.frames_received = counters[0];
  recording.frames_written = counters[1];
  recording.frames_dropped = counters[2];
  recording.images_dropped = counters[3];
  recording.closed_cleanly = counters[4] == 1;
  if (!g.nameExists("state") || g.childObjType("state") != H5O_TYPE_DATASET)
    throw FormatError("missing dataset /recording/state");
  H5::DataSet state = g.openDataSet("state");
  if (state.getTypeClass() != H5T_STRING) throw FormatError("/recording/state is not a string");
  H5::StrType type = state.getStrType();
  if (type.isVariableStr() || type.getSize() > 4096 || state.getSpace().getSimpleExtentNpoints() != 1)
    throw FormatError("/recording/state is not a fixed-length string");
  std::string text(type.getSize(), '\0');
  state.read(text.data(), type);
  text.resize(std::min(text.find('\0'), text.size()));
  recording.state = text;
  if (!recording.closed_cleanly && warnings.empty())
    warnings.push_back("the recording was not closed cleanly (state: " + text + ")");
}

void SessionReader::Impl::readFrames() {
  if (!file.nameExists("frames")) return;  // closed before the first frame: an empty session
  if (file.childObjType("frames") != H5O_TYPE_GROUP) throw FormatError("/frames is not a group");
  H5::Group g = file.openGroup("frames");
  std::vector<std::pair<std::string, std::size_t>> counts;
  collectRowCounts(g, "/frames", counts);
  std::size_t rows = rowCount(g, "index", "/frames");
  std::size_t longest = rows;
  for (const auto& [name, n] : counts) {
    rows = std::min(rows, n);
    longest = std::max(longest, n);
  }
  const bool has_images = storage != ImageStorage::None && g.nameExists("images");
  H5::Group images;
  if (has_images) {
    images = g.openGroup("images");
    for (const char* name : {"present", "left_offset", "left_size", "right_offset", "right_size"})
      if (images.nameExists(name)) rows = std::min(rows, rowCount(images, name, "/frames/images"));
    if (storage == ImageStorage::Raw)
      for (const char* name : {"left", "right"})
        rows = std::min(rows, rowCount(images, name, "/frames/images"));
  }
  if (rows != longest)
    warnings.push_back("per-frame datasets end unevenly (" + std::to_string(rows) + " to " +
                       std::to_string(longest) + " rows; the writer stopped mid-batch): using the first " +
                       std::to_string(rows) + " frames");

  const auto index = readInts(g, "index", "/frames", rows, {});
  const auto t = readDoubles(g, "t_s", "/frames", rows, {});
  for (std::size_t i = 0; i < rows; ++i) {
    if (i > 0 && index[i] <= index[i - 1])
      throw FormatError("/frames/index is not increasing at row " + std::to_string(i) + " (" +
                        std::to_string(index[i - 1]) + " then " + std::to_string(index[i]) + ")");
    if (!std::isfinite(t[i]) || (i > 0 && t[i] < t[i - 1]))
      throw FormatError("/frames/t_s is not finite and non-decreasing at row " + std::to_string(i));
  }
  frames.index.assign(index.begin(), index.end());
  frames.t_s = t;

  frames.timings = detail::readTimingColumns(g, rows, "/frames");
  frames.goals = detail::readGoalColumns(g, rows, "/frames");
  if (!g.nameExists("postures")) throw FormatError("missing group /frames/postures");
  H5::Group postures = g.openGroup("postures");
  for (const char* name : {"analytic", "numeric"})
    if (!postures.nameExists(name)) throw FormatError(std::string("missing group /frames/postures/") + name);
  const ik::Skeleton legs = legSkeleton();
  frames.analytic = detail::readPostureColumns(postures.openGroup("analytic"), "/frames/postures/analytic",
                                               rows, ik::SolverKind::Analytic, legs);
  frames.numeric = detail::readPostureColumns(postures.openGroup("numeric"), "/frames/postures/numeric", rows,
                                              ik::SolverKind::Numeric, legs);
  if (version < 2)
    warnings.push_back(
        "format 1 stores no leg joints: the legs of its postures and ground truth are placed "
        "under the rigid lower body of that time (straight under the hips, ankles at the "
        "calibration stance), not measured");
  if (g.nameExists("truth")) readTruth(g.openGroup("truth"), rows, legs);
  frames.reach = detail::readReachColumns(g, rows);
  frames.vision = detail::readVisionColumns(g, rows);
  frames.collision = detail::readCollisionColumns(g, rows);
  for (ik::FrameReach& reach : frames.reach)
    for (auto* samples : {&reach.analytic, &reach.numeric})
      for (ik::ReachSample& sample : *samples) sample.frame = frames.index[&reach - frames.reach.data()];
  if (has_images) readImageIndex(images, rows);
}

// /frames/truth: the performer's true joints per frame (a format-1 file's legs placed under its
// rigid lower body).
void SessionReader::Impl::readTruth(const H5::Group& truth, std::size_t rows, const ik::Skeleton& legs) {
  const auto present = readInts(truth, "present", "/frames/truth", rows, {});
  const std::size_t joints = detail::jointColumns(truth, "p_W", "/frames/truth");
  const auto p = readDoubles(truth, "p_W", "/frames/truth", rows, {joints, 3});
  const auto com = readDoubles(truth, "com_W", "/frames/truth", rows, {3});
  const auto lpx = readDoubles(truth, "left_px", "/frames/truth", rows, {joints, 2});
  const auto rpx = readDoubles(truth, "right_px", "/frames/truth", rows, {joints, 2});
  const auto vis = readInts(truth, "effector_visible", "/frames/truth", rows, {3, 2});
  frames.truth.resize(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    if (!present[i]) continue;
    pipeline::GroundTruth gt;
    for (std::size_t j = 0; j < joints; ++j) {
      gt.p_W[j] = {p[(i * joints + j) * 3], p[(i * joints + j) * 3 + 1], p[(i * joints + j) * 3 + 2]};
      gt.left_px[j] = {lpx[(i * joints + j) * 2], lpx[(i * joints + j) * 2 + 1]};
      gt.right_px[j] = {rpx[(i * joints + j) * 2], rpx[(i * joints + j) * 2 + 1]};
    }
    if (joints < kJoints) inferLegs(legs, gt);
    gt.com_W = {com[3 * i], com[3 * i + 1], com[3 * i + 2]};
    for (int e = 0; e < 3; ++e)
      for (int v = 0; v < 2; ++v) gt.effector_visible[e][v] = vis[i * 6 + e * 2 + v] != 0;
    frames.truth[i] = gt;
  }
}

void SessionReader::Impl::readImageIndex(const H5::Group& images, std::size_t rows) {
  const auto width = detail::readIntAttribute(images, "width").value_or(0);
  const auto height = detail::readIntAttribute(images, "height").value_or(0);
  if (width < 0 || height < 0 || width > pipeline::kMaxImageSide || height > pipeline::kMaxImageSide)
    throw FormatError("/frames/images width/height attributes (" + std::to_string(width) + "x" +
                      std::to_string(height) + ") are not an image size (at most " +
                      std::to_string(pipeline::kMaxImageSide) + " pixels a side)");
  image_size = cv::Size(static_cast<int>(width), static_cast<int>(height));
  const auto& calibration = metadata.calibration;
  if (calibration && image_size.area() > 0 && calibration->image_size.area() > 0 &&
      image_size != calibration->image_size)
    throw FormatError("/frames/images are " + std::to_string(width) + "x" + std::to_string(height) +
                      " but /calibration/image_size is " + std::to_string(calibration->image_size.width) +
                      "x" + std::to_string(calibration->image_size.height) +
                      ": the images do not belong to this rig");
  if (storage == ImageStorage::Raw) {
    const auto present = readInts(images, "present", "/frames/images", rows, {});
    image_present.assign(present.begin(), present.end());
    const std::vector<hsize_t> dims{static_cast<hsize_t>(height), static_cast<hsize_t>(width), 3};
    for (auto [ds, name] : {std::pair{&left_ds, "left"}, std::pair{&right_ds, "right"}}) {
      readInts(images, name, "/frames/images", 0, dims);  // shape check only
      *ds = images.openDataSet(name);
    }
    return;
  }
  left_offset = readInts(images, "left_offset", "/frames/images", rows, {});
  left_size = readInts(images, "left_size", "/frames/images", rows, {});
  right_offset = readInts(images, "right_offset", "/frames/images", rows, {});
  right_size = readInts(images, "right_size", "/frames/images", rows, {});
  for (auto [ds, name, offsets, sizes] : {std::tuple{&left_ds, "left_bytes", &left_offset, &left_size},
                                          std::tuple{&right_ds, "right_bytes", &right_offset, &right_size}}) {
    const std::int64_t total = static_cast<std::int64_t>(rowCount(images, name, "/frames/images"));
    for (std::size_t i = 0; i < rows; ++i) {
      const std::int64_t o = (*offsets)[i], s = (*sizes)[i];
      if (o < 0 || s < 0 || s > total || o > total - s)
        throw FormatError(std::string("/frames/images/") + name + ": frame row " + std::to_string(i) +
                          " points outside the stored bytes (offset " + std::to_string(o) + ", size " +
                          std::to_string(s) + ", " + std::to_string(total) + " bytes stored)");
    }
    *ds = images.openDataSet(name);
  }
}

const std::string& SessionReader::path() const {
  return m_impl->path;
}
int SessionReader::formatVersion() const {
  return m_impl->version;
}
const SessionMetadata& SessionReader::metadata() const {
  return m_impl->metadata;
}
const RecordingStatus& SessionReader::recording() const {
  return m_impl->recording;
}
const FrameColumns& SessionReader::frames() const {
  return m_impl->frames;
}
std::size_t SessionReader::frameCount() const {
  return m_impl->frames.size();
}
ImageStorage SessionReader::imageStorage() const {
  return m_impl->storage;
}
const std::vector<std::string>& SessionReader::warnings() const {
  return m_impl->warnings;
}

bool SessionReader::readImages(std::size_t i, cv::Mat& left, cv::Mat& right) const {
  const Impl& d = *m_impl;
  if (i >= d.frames.size())
    throw std::out_of_range("frame " + std::to_string(i) + " is past the session's end");
  if (d.storage == ImageStorage::None || (d.storage == ImageStorage::Raw && d.image_present.empty()) ||
      (d.storage != ImageStorage::Raw && d.left_offset.empty()))
    return false;
  std::lock_guard lock(d.mutex);
  try {
    if (d.storage == ImageStorage::Raw) {
      if (!d.image_present[i]) return false;
      for (auto [ds, out] : {std::pair{&d.left_ds, &left}, std::pair{&d.right_ds, &right}}) {
        pipeline::detachIfShared(*out);
        out->create(d.image_size, CV_8UC3);  // in place when the caller's buffer fits
        const hsize_t offset[4] = {i, 0, 0, 0};
        const hsize_t count[4] = {1, static_cast<hsize_t>(d.image_size.height),
                                  static_cast<hsize_t>(d.image_size.width), 3};
        H5::DataSpace file_space = ds->getSpace();
        file_space.selectHyperslab(H5S_SELECT_SET, count, offset);
        H5::DataSpace mem_space(4, count);
        ds->read(out->data, H5::PredType::NATIVE_UINT8, mem_space, file_space);
      }
      return true;
    }
    if (d.left_size[i] == 0 || d.right_size[i] == 0) return false;
    for (auto [ds, out, offset, size, name] :
         {std::tuple{&d.left_ds, &left, d.left_offset[i], d.left_size[i], "left"},
          std::tuple{&d.right_ds, &right, d.right_offset[i], d.right_size[i], "right"}}) {
      std::vector<uchar>& bytes = d.encoded;
      bytes.resize(static_cast<std::size_t>(size));
      const hsize_t start[1] = {static_cast<hsize_t>(offset)};
      const hsize_t count[1] = {static_cast<hsize_t>(size)};
      H5::DataSpace file_space = ds->getSpace();
      file_space.selectHyperslab(H5S_SELECT_SET, count, start);
      H5::DataSpace mem_space(1, count);
      ds->read(bytes.data(), H5::PredType::NATIVE_UINT8, mem_space, file_space);
      // The header's size is checked before decoding: a crafted frame could claim any size.
      const auto declared = pipeline::encodedImageSize(bytes);
      if (!declared || (d.image_size.area() > 0 && *declared != d.image_size))
        throw FormatError(d.path + ": /frames/images/" + name + "_bytes of frame row " + std::to_string(i) +
                          (declared ? " declare a " + std::to_string(declared->width) + "x" +
                                          std::to_string(declared->height) + " image, the session's are " +
                                          std::to_string(d.image_size.width) + "x" +
                                          std::to_string(d.image_size.height)
                                    : std::string(" are not a PNG or JPEG image")));
      if (!pipeline::decodeImageInto(bytes, *out))  // in place when the caller's buffer fits
        throw FormatError(d.path + ": /frames/images/" + name + "_bytes of frame row " + std::to_string(i) +
                          " do not decode as " + imageStorageName(d.storage));
    }
    return true;
  } catch (const H5::Exception& e) {
    throw FormatError(d.path + ": reading the images of frame row " + std::to_string(i) +
                      " failed: " + detail::describe(e));
  }
}

std::vector<std::string> SessionReader::analysisNames() const {
  std::lock_guard lock(m_impl->mutex);
  std::vector<std::string> names;
  try {
    if (!m_impl->file.nameExists("analyses")) return names;
    H5::Group g = m_impl->file.openGroup("analyses");
    requireCompactLinks(g, "/analyses");
    for (hsize_t i = 0; i < g.getNumObjs(); ++i) names.push_back(g.getObjnameByIdx(i));
  } catch (const H5::Exception& e) {
    throw FormatError(m_impl->path + ": /analyses is damaged: " + detail::describe(e));
  }
  std::sort(names.begin(), names.end());
  return names;
}

Analysis SessionReader::readAnalysis(const std::string& name) const {
  const auto names = analysisNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string known;
    for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
    throw std::invalid_argument(m_impl->path + " has no analysis named '" + name +
                                "' (has: " + (known.empty() ? "none" : known) + ")");
  }
  std::lock_guard lock(m_impl->mutex);
  const std::string path = "/analyses/" + name;
  try {
    H5::Group g = m_impl->file.openGroup(path);
    requireCompactLinks(g, path);
    Analysis a;
    a.name = name;
    a.created_utc = detail::readStringAttribute(g, "created_utc").value_or("");
    a.settings_json = detail::readStringAttribute(g, "settings_json").value_or("{}");
    const std::size_t rows = m_impl->frames.size();
    for (hsize_t i = 0; i < g.getNumObjs(); ++i) {
      const std::string track_name = g.getObjnameByIdx(i);
      if (g.childObjType(track_name) != H5O_TYPE_GROUP) continue;
      if (track_name == "frames") {  // a vision reanalysis's goals, timings, collision, reach
        const H5::Group f = g.openGroup(track_name);
        const std::string fp = path + "/frames";
        requireCompactLinks(f, fp);
        AnalysisFrames frames;
        frames.goals = detail::readGoalColumns(f, rows, fp);
        frames.timings = detail::readTimingColumns(f, rows, fp);
        frames.reach = detail::readReachColumns(f, rows, fp);
        for (std::size_t r = 0; r < frames.reach.size(); ++r)
          for (auto* samples : {&frames.reach[r].analytic, &frames.reach[r].numeric})
            for (ik::ReachSample& sample : *samples) sample.frame = m_impl->frames.index[r];
        a.frames = std::move(frames);
        continue;
      }
      H5::Group t = g.openGroup(track_name);
      AnalysisTrack track;
      track.name = track_name;
      const std::string solver = detail::readStringAttribute(t, "solver").value_or("");
      if (solver != "analytic" && solver != "numeric")
        throw FormatError(path + "/" + track_name + " attribute solver is '" + solver +
                          "', expected analytic|numeric");
      track.solver = solver == "analytic" ? ik::SolverKind::Analytic : ik::SolverKind::Numeric;
      track.pik_steps = static_cast<int>(detail::readIntAttribute(t, "pik_steps").value_or(0));
      track.postures =
          detail::readPostureColumns(t, path + "/" + track_name, rows, track.solver, m_impl->legSkeleton());
      a.tracks.push_back(std::move(track));
    }
    return a;
  } catch (const FormatError& e) {
    throw FormatError(m_impl->path + ": " + e.what());
  } catch (const H5::Exception& e) {
    throw FormatError(m_impl->path + ": analysis " + name + " is damaged: " + detail::describe(e));
  }
}

std::vector<DamagedAnalysis> damagedAnalyses(const SessionReader& reader) {
  std::vector<DamagedAnalysis> damaged;
  for (const auto& name : reader.analysisNames()) {
    try {
      reader.readAnalysis(name);
    } catch (const FormatError& e) {
      damaged.push_back({name, e.what()});
    }
  }
  return damaged;
}

}  // namespace reachlab::sessions
