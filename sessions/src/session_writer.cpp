#include "reachlab/sessions/session_writer.h"

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <mutex>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <thread>

#include "h5_io.h"
#include "hdf5_errors.h"
#include "metadata_io.h"
#include "reachlab/sessions/errors.h"
#include "session_schema.h"

namespace reachlab::sessions {

using detail::Column;
using detail::Element;
using Clock = std::chrono::steady_clock;

namespace {

constexpr hsize_t kByteChunk = 1 << 16;
constexpr std::size_t kStateLength = 256;
// Chunk cache of each dataset while recording (bytes): holds the chunk being appended to.
constexpr std::size_t kChunkCacheBytes = 256 << 10;
// Encoded image bytes buffered before they are written without waiting for the flush.
constexpr std::size_t kByteBatch = 4 << 20;

// The disk has less room than the writer keeps in reserve: recording stops cleanly.
class DiskFull : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Images of one camera in the file.
struct ImageColumns {
  Column raw;                  // Raw: [N,H,W,3]
  Column bytes, offset, size;  // Jpeg/Png: flat bytes + per-frame offset/size
  std::int64_t bytes_total = 0;
};

}  // namespace

struct SessionWriter::Impl {
  std::string path;
  SessionWriterOptions options;

  // ---- queue (shared with the pipeline thread) ----
  struct Entry {
    pipeline::Runner::ResultPtr result;
    bool with_images = false;
  };
  mutable std::mutex mutex;
  std::condition_variable wake;
  std::condition_variable room;  // wait_when_full: the writer took the queued frames
  std::vector<Entry> ring;       // fixed capacity: push never allocates
  std::size_t head = 0, count = 0, image_entries = 0;
  bool closing = false;
  bool stopped = false;  // failed or closed: nothing more is accepted
  SessionWriterStats stats;
  std::thread thread;

  // ---- writer-thread state (only the writer thread touches these after start) ----
  std::unique_ptr<H5::H5File> file;
  H5::DataSet counters, state;
  std::optional<detail::FrameColumnsWriter> frames;
  std::optional<ImageColumns> left, right;
  Column image_present;
  cv::Size image_size;
  bool frames_created = false;
  std::int64_t rows_written = 0;
  std::vector<uchar> encoded;

  void run();
  void createFrameDatasets(const pipeline::FrameResult& first);
  void writeEntry(const Entry& entry);
  void writeImage(ImageColumns& columns, const cv::Mat& image);
  void flush(const std::string& state_text, bool closed);
  void fail(const std::string& message);
  void writeCounters(const std::string& state_text, bool closed);
  void closeQuietly();
  void checkFreeSpace(std::uint64_t pending_bytes);
  std::uint64_t pendingBytes(const std::vector<Entry>& batch) const;
  void stopOnFullDisk(const std::string& message);
};

SessionWriter::SessionWriter(const std::string& path, const SessionMetadata& metadata,
                             SessionWriterOptions options, bool overwrite)
    : m_impl(std::make_unique<Impl>()) {
  detail::silenceHdf5();
  Impl& d = *m_impl;
  d.path = path;
  d.options = options;
  if (d.options.queue_frames < 1) d.options.queue_frames = 1;
  if (d.options.chunk_frames < 1) d.options.chunk_frames = 1;
  d.options.deflate_level = std::clamp(d.options.deflate_level, 0, 9);
  d.ring.resize(d.options.queue_frames);
  const std::string creating = path + kCreatingSuffix;
  std::error_code ec;
  if (!overwrite && std::filesystem::exists(path, ec))
    throw IoError(path + ": file exists (not overwriting)");
  try {
    // Before HDF5 touches the disk: a file it cannot finish is worse than none.
    d.checkFreeSpace(0);
  } catch (const DiskFull& e) {
    throw IoError(std::string(e.what()) + " (nothing was recorded)");
  }
  try {
    // Latest format: checksummed metadata (damage is detected, not crashed on) and the
    // prerequisite of SWMR, whose ordered flushes keep the file readable after a kill.
    H5::FileAccPropList access;
    access.setLibverBounds(H5F_LIBVER_LATEST, H5F_LIBVER_LATEST);
    // A small chunk cache per dataset: rows are only appended (the last, partial chunk is the
    // one re-touched), while HDF5's default of 1 MiB for each of ~100 datasets fills up over a
    // long recording, so the recorder's memory would creep for its first tens of minutes.
    access.setCache(0, 521, kChunkCacheBytes, 1.0);
    // Built under a temporary name and renamed when its metadata is on disk: a recorder killed in
    // between (HDF5 writes the superblock at once, the objects only at the flush) leaves no
    // unreadable file at `path`, only `creating`, which holds no frame.
    d.file = std::make_unique<H5::H5File>(creating, H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, access);
    SessionMetadata meta = metadata;
    if (meta.created_utc.empty()) meta.created_utc = detail::utcNow();
    meta.settings_json["recording"] = nlohmann::json{
        {"images", imageStorageName(d.options.images)},
        {"deflate_level", d.options.deflate_level},
        {"jpeg_quality", d.options.jpeg_quality},
        {"queue_frames", d.options.queue_frames},
        {"queue_image_frames", d.options.queue_image_frames},
        {"flush_interval_s", d.options.flush_interval_s},
        {"chunk_frames",
         d.options.chunk_frames}}.dump();
    detail::writeMetadata(*d.file, meta, d.options.images);
    H5::Group recording = detail::createGroup(*d.file, "recording");
    const hsize_t counter_dims[1] = {6};
    d.counters = recording.createDataSet("counters", H5::PredType::STD_I64LE, H5::DataSpace(1, counter_dims));
    detail::writeStringAttribute(
        d.counters, "columns",
        "frames_received,frames_written,frames_dropped,images_dropped,closed_cleanly,flushes");
    H5::StrType state_type(H5::PredType::C_S1, kStateLength);
    d.state = recording.createDataSet("state", state_type, H5::DataSpace(H5S_SCALAR));
    d.writeCounters("recording", false);
    d.file->flush(H5F_SCOPE_GLOBAL);
    // HDF5 keeps the open descriptor: the rename does not disturb the file it writes.
    std::filesystem::rename(creating, path);
  } catch (const H5::Exception& e) {
    d.closeQuietly();  // a failed close must not be retried by the destructors (or at exit)
    std::error_code removed;
    std::filesystem::remove(creating, removed);  // holds no frame, and HDF5 could not finish it
    throw IoError(path + ": cannot create session file: " + detail::describe(e));
  } catch (const std::filesystem::filesystem_error& e) {
    d.closeQuietly();
    std::error_code removed;
    std::filesystem::remove(creating, removed);
    throw IoError(path + ": cannot create session file: " + e.code().message());
  }
  d.thread = std::thread([&d] { d.run(); });
}

SessionWriter::~SessionWriter() {
  try {
    close();
  } catch (...) {
  }
}

const std::string& SessionWriter::path() const {
  return m_impl->path;
}

bool SessionWriter::push(const pipeline::Runner::ResultPtr& result) {
  Impl& d = *m_impl;
  if (!result) return false;
  std::unique_lock lock(d.mutex);
  ++d.stats.frames_received;
  const bool with_images = d.options.images != ImageStorage::None && !result->left.empty();
  if (d.options.wait_when_full)
    d.room.wait(lock, [&] {
      return d.stopped || d.closing ||
             (d.count < d.ring.size() && (!with_images || d.image_entries < d.options.queue_image_frames));
    });
  if (d.stopped || d.closing || d.count == d.ring.size()) {
    ++d.stats.frames_dropped;
    return false;
  }
  bool images = with_images;
  if (images && d.image_entries >= d.options.queue_image_frames) {
    images = false;  // the disk is behind: keep the numbers, drop the pictures
    ++d.stats.images_dropped;
  }
  Impl::Entry& slot = d.ring[(d.head + d.count) % d.ring.size()];
  slot.result = result;
  slot.with_images = images;
  ++d.count;
  if (images) ++d.image_entries;
  lock.unlock();
  d.wake.notify_one();
  return true;
}

pipeline::Runner::FrameSink SessionWriter::sink() {
  return [this](const pipeline::Runner::ResultPtr& result) { push(result); };
}

SessionWriterStats SessionWriter::stats() const {
  std::lock_guard lock(m_impl->mutex);
  return m_impl->stats;
}

SessionWriterStats SessionWriter::close() {
  Impl& d = *m_impl;
  {
    std::lock_guard lock(d.mutex);
    d.closing = true;
  }
  d.wake.notify_one();
  if (d.thread.joinable()) d.thread.join();
  return stats();
}

void SessionWriter::Impl::run() {
  detail::silenceHdf5();
  std::vector<Entry> batch;
  batch.reserve(ring.size());
  Clock::time_point next_flush = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                    std::chrono::duration<double>(options.flush_interval_s));
  while (true) {
    bool finishing = false;
    {
      std::unique_lock lock(mutex);
      wake.wait_until(lock, next_flush, [this] { return count > 0 || closing; });
      while (count > 0) {
        batch.push_back(std::move(ring[head]));
        ring[head].result.reset();
        head = (head + 1) % ring.size();
        --count;
      }
      image_entries = 0;
      finishing = closing;
    }
    room.notify_all();
    bool ok = true;
    try {
      checkFreeSpace(pendingBytes(batch));
      for (const Entry& entry : batch) writeEntry(entry);
      batch.clear();
      if (finishing || Clock::now() >= next_flush) {
        flush(finishing ? "closed" : "recording", finishing);
        next_flush = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                        std::chrono::duration<double>(options.flush_interval_s));
      }
    } catch (const DiskFull& e) {
      stopOnFullDisk(e.what());
      ok = false;
    } catch (const H5::Exception& e) {
      std::int64_t flushed = 0;
      {
        std::lock_guard lock(mutex);
        flushed = stats.frames_flushed;
      }
      fail(path + ": recording stopped, write failed after " + std::to_string(rows_written) + " frames (" +
           std::to_string(flushed) + " flushed to disk and kept): " + detail::describe(e));
      ok = false;
    } catch (const std::exception& e) {
      fail(path + ": recording stopped after " + std::to_string(rows_written) + " frames: " + e.what());
      ok = false;
    }
    if (!ok) {
      room.notify_all();
      std::lock_guard lock(mutex);
      stats.frames_dropped += static_cast<std::int64_t>(batch.size());
      batch.clear();
      // Whatever is still queued is lost too; the pipeline keeps running, pushes now drop.
      stats.frames_dropped += static_cast<std::int64_t>(count);
      for (std::size_t i = 0; i < count; ++i) ring[(head + i) % ring.size()].result.reset();
      count = 0;
      return;
    }
    if (finishing) {
      try {
        frames.reset();
        left.reset();
        right.reset();
        counters.close();
        state.close();
        file->close();
        file.reset();
      } catch (const H5::Exception& e) {
        fail(path + ": closing the session failed: " + detail::describe(e));
        return;
      }
      std::lock_guard lock(mutex);
      stopped = true;
      return;
    }
  }
}

void SessionWriter::Impl::createFrameDatasets(const pipeline::FrameResult& first) {
  H5::Group frames_group = detail::createGroup(*file, "frames");
  frames.emplace(frames_group, first.truth.has_value(), options.chunk_frames, options.deflate_level);
  if (options.images != ImageStorage::None) {
    H5::Group images = detail::createGroup(frames_group, "images");
    detail::writeStringAttribute(images, "encoding", imageStorageName(options.images));
    image_size = first.left.empty() ? cv::Size(0, 0) : first.left.size();
    if (image_size.area() == 0 && options.images == ImageStorage::Raw) {
      // A raw recording needs a fixed image size: take it from nothing means no images.
      options.images = ImageStorage::None;
      detail::writeStringAttribute(images, "note", "first frame had no images: none recorded");
    }
    detail::writeIntAttribute(images, "width", image_size.width);
    detail::writeIntAttribute(images, "height", image_size.height);
    left.emplace();
    right.emplace();
    if (options.images == ImageStorage::Raw) {
      const std::vector<hsize_t> dims{static_cast<hsize_t>(image_size.height),
                                      static_cast<hsize_t>(image_size.width), 3};
      left->raw = Column(images, "left", Element::U8, dims, 1, options.deflate_level);
      right->raw = Column(images, "right", Element::U8, dims, 1, options.deflate_level);
      image_present = Column(images, "present", Element::U8, {}, options.chunk_frames, options.deflate_level);
      detail::writeStringAttribute(left->raw.dataset(), "channels", "bgr");
      detail::writeStringAttribute(right->raw.dataset(), "channels", "bgr");
    } else if (options.images != ImageStorage::None) {
      for (auto [columns, name] : {std::pair{&*left, "left"}, std::pair{&*right, "right"}}) {
        columns->bytes = Column(images, std::string(name) + "_bytes", Element::U8, {}, kByteChunk, 0);
        columns->offset = Column(images, std::string(name) + "_offset", Element::I64, {},
                                 options.chunk_frames, options.deflate_level);
        columns->size = Column(images, std::string(name) + "_size", Element::I64, {}, options.chunk_frames,
                               options.deflate_level);
      }
    }
  }
  // Every object exists now; from here on the file is only appended to, in SWMR order.
  if (H5Fstart_swmr_write(file->getId()) < 0)
    throw IoError(path + ": cannot start SWMR writing: " + detail::hdf5ErrorStack());
  frames_created = true;
}

void SessionWriter::Impl::writeImage(ImageColumns& columns, const cv::Mat& image) {
  if (options.images == ImageStorage::Raw) {
    columns.raw.append(image.data, 1);
    columns.raw.write();
    return;
  }
  std::int64_t size = 0;
  if (!image.empty()) {
    const std::vector<int> params = options.images == ImageStorage::Jpeg
                                        ? std::vector<int>{cv::IMWRITE_JPEG_QUALITY, options.jpeg_quality}
                                        : std::vector<int>{cv::IMWRITE_PNG_COMPRESSION, 1};
    if (!cv::imencode(options.images == ImageStorage::Jpeg ? ".jpg" : ".png", image, encoded, params))
      throw std::runtime_error("image encoding failed");
    size = static_cast<std::int64_t>(encoded.size());
    columns.bytes.append(encoded.data(), encoded.size());
  }
  columns.offset.append(&columns.bytes_total, 1);
  columns.size.append(&size, 1);
  columns.bytes_total += size;
  {
    std::lock_guard lock(mutex);
    stats.image_bytes += size;
  }
  if (columns.bytes.rowsBuffered() > kByteBatch) columns.bytes.write();
}

void SessionWriter::Impl::writeEntry(const Entry& entry) {
  const pipeline::FrameResult& r = *entry.result;
  if (!frames_created) createFrameDatasets(r);
  frames->append(r);
  if (left) {
    cv::Mat l, rt;
    bool keep = entry.with_images && !r.left.empty() && !r.right.empty();
    if (keep && options.images == ImageStorage::Raw) {
      // Raw storage has one fixed size and layout: anything else is converted or skipped.
      keep = r.left.size() == image_size && r.right.size() == image_size && r.left.depth() == CV_8U &&
             r.right.depth() == CV_8U;
    }
    if (keep) {
      auto bgr = [](const cv::Mat& m) {
        if (m.type() == CV_8UC3) return m.isContinuous() ? m : m.clone();
        cv::Mat out;
        cv::cvtColor(m, out, m.channels() == 1 ? cv::COLOR_GRAY2BGR : cv::COLOR_BGRA2BGR);
        return out;
      };
      l = bgr(r.left);
      rt = bgr(r.right);
    } else if (entry.with_images) {
      std::lock_guard lock(mutex);
      ++stats.images_dropped;
    }
    if (options.images == ImageStorage::Raw) {
      const std::uint8_t present = keep ? 1 : 0;
      if (keep) {
        writeImage(*left, l);
        writeImage(*right, rt);
        std::lock_guard lock(mutex);
        stats.image_bytes += static_cast<std::int64_t>(2 * l.total() * l.elemSize());
      } else {
        // Keep the image rows aligned with the frame rows: an all-zero frame, flagged absent.
        const cv::Mat blank = cv::Mat::zeros(image_size, CV_8UC3);
        writeImage(*left, blank);
        writeImage(*right, blank);
      }
      image_present.append(&present, 1);
    } else {
      writeImage(*left, l);
      writeImage(*right, rt);
    }
  }
  ++rows_written;
  if (frames->rowsBuffered() >= options.chunk_frames) frames->write();
  std::lock_guard lock(mutex);
  stats.frames_written = rows_written;
}

void SessionWriter::Impl::writeCounters(const std::string& state_text, bool closed) {
  std::int64_t values[6];
  {
    std::lock_guard lock(mutex);
    values[0] = stats.frames_received;
    values[1] = rows_written;
    values[2] = stats.frames_dropped;
    values[3] = stats.images_dropped;
    values[4] = closed ? 1 : 0;
    values[5] = stats.flushes + 1;
  }
  counters.write(values, H5::PredType::NATIVE_INT64);
  char text[kStateLength] = {};
  state_text.copy(text, kStateLength - 1);
  state.write(text, H5::StrType(H5::PredType::C_S1, kStateLength));
}

// Refuses to go on when the disk is nearly full: stopping here closes the file cleanly with all
// it holds, whereas HDF5 running out of space mid-write leaves metadata it cannot flush.
void SessionWriter::Impl::checkFreeSpace(std::uint64_t pending_bytes) {
  std::error_code ec;
  const auto folder = std::filesystem::absolute(path, ec).parent_path();
  if (ec) return;
  const auto space = std::filesystem::space(folder, ec);
  if (ec) return;  // unknown: HDF5's own errors still stop the recording
  if (space.available < options.min_free_bytes + pending_bytes)
    throw DiskFull(path + ": the disk is nearly full (" + std::to_string(space.available / 1024) +
                   " KiB free, recording needs " +
                   std::to_string((options.min_free_bytes + pending_bytes) / 1024) +
                   " KiB): recording stopped, " + std::to_string(rows_written) + " frames kept");
}

// Bytes the batch will add to the file, generously: raw images as they are, encoded ones at
// one byte per pixel and camera (JPEG/PNG of camera frames are well below), rows at 8 KiB.
std::uint64_t SessionWriter::Impl::pendingBytes(const std::vector<Entry>& batch) const {
  std::uint64_t bytes = 0;
  for (const Entry& entry : batch) {
    bytes += 8192;
    if (entry.with_images && entry.result) {
      const std::uint64_t pixels = static_cast<std::uint64_t>(entry.result->left.total());
      bytes += 2 * pixels * (options.images == ImageStorage::Raw ? 3 : 1);
    }
  }
  return bytes;
}

// Flushes and closes the file while there is still room, so everything written so far is kept
// and the file opens like a closed recording (state "failed: <why>").
void SessionWriter::Impl::stopOnFullDisk(const std::string& message) {
  {
    std::lock_guard lock(mutex);
    stats.failed = true;
    stats.error = message;
    stopped = true;
  }
  try {
    flush("failed: " + message, false);
    frames.reset();
    left.reset();
    right.reset();
    image_present = Column();
    counters.close();
    state.close();
    file->close();
    file.reset();
  } catch (const H5::Exception& e) {
    fail(message + "; closing the file failed too: " + detail::describe(e));
  }
}

void SessionWriter::Impl::flush(const std::string& state_text, bool closed) {
  // Images before the frame rows that refer to them, counters last: a reader of a killed
  // file finds every frame row's image and never a counter ahead of the data.
  for (auto* columns : {left ? &*left : nullptr, right ? &*right : nullptr}) {
    if (!columns) continue;
    columns->bytes.write();
    columns->offset.write();
    columns->size.write();
  }
  image_present.write();
  if (frames) frames->write();
  writeCounters(state_text, closed);
  file->flush(H5F_SCOPE_GLOBAL);
  std::lock_guard lock(mutex);
  ++stats.flushes;
  stats.frames_flushed = rows_written;
}

void SessionWriter::Impl::fail(const std::string& message) {
  {
    std::lock_guard lock(mutex);
    stats.failed = true;
    stats.error = message;
    stopped = true;
  }
  // Best effort: say why in the file and release it; what was flushed before stays readable.
  try {
    writeCounters("failed: " + message, false);
    file->flush(H5F_SCOPE_GLOBAL);
  } catch (...) {
  }
  closeQuietly();
}

// After a write error closing can fail too (pending metadata cannot be written), and the
// C++ API's destructors would print that to stderr. Close every open object through the C
// API instead: the ids are released even when the close fails, so the C++ objects find
// them invalid and stay silent.
void SessionWriter::Impl::closeQuietly() {
  if (!file) return;
  const hid_t fid = file->getId();
  if (H5Iis_valid(fid) > 0) {
    const unsigned types = H5F_OBJ_DATASET | H5F_OBJ_GROUP | H5F_OBJ_DATATYPE | H5F_OBJ_ATTR | H5F_OBJ_LOCAL;
    const ssize_t n = H5Fget_obj_count(fid, types);
    std::vector<hid_t> ids(n > 0 ? static_cast<std::size_t>(n) : 0);
    if (n > 0) H5Fget_obj_ids(fid, types, ids.size(), ids.data());
    for (hid_t id : ids) {
      switch (H5Iget_type(id)) {
        case H5I_DATASET:
          H5Dclose(id);
          break;
        case H5I_GROUP:
          H5Gclose(id);
          break;
        case H5I_DATATYPE:
          H5Tclose(id);
          break;
        case H5I_ATTR:
          H5Aclose(id);
          break;
        default:
          break;
      }
    }
    // A failed close leaves the id half-released; closing it again (the C++ destructor)
    // crashes inside HDF5 1.10, so the wrapper is let go without a second close.
    if (H5Fclose(fid) < 0) {
      (void)file.release();
    }
  }
  file.reset();
  frames.reset();
  left.reset();
  right.reset();
  image_present = Column();
}

}  // namespace reachlab::sessions
