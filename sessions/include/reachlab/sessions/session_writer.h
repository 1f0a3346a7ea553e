// Crash-safe recording of every FrameResult into an HDF5 session file, on its own thread
// behind a bounded queue, so the pipeline worker never waits on the disk.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "reachlab/pipeline/frame/runner.h"
#include "reachlab/sessions/session_types.h"

namespace reachlab::sessions {

struct SessionWriterOptions {
  ImageStorage images = ImageStorage::None;
  int deflate_level = 1;                // Raw images and per-frame columns (0: none, 1..9)
  int jpeg_quality = 90;                // Jpeg only
  std::size_t queue_frames = 128;       // frames waiting for the disk before whole frames drop
  std::size_t queue_image_frames = 16;  // of those, frames that keep their images (images drop first)
  double flush_interval_s = 0.5;        // durable at least this often: a crash loses ≤ this + queue
  std::size_t chunk_frames = 64;        // rows per chunk of the per-frame columns
  // Offline recording (a source not paced to real time): push() waits for room instead of
  // dropping, so every frame and image is kept. Live sources leave it off: the pipeline must
  // never wait on the disk.
  bool wait_when_full = false;
  // Recording stops (cleanly, state "failed: ...", everything so far kept) when the disk has
  // less free space than this, before HDF5 would run into a full disk mid-write.
  std::uint64_t min_free_bytes = std::uint64_t{8} << 20;
};

// Counters, safe to read from any thread.
struct SessionWriterStats {
  std::int64_t frames_received = 0;  // push() calls
  std::int64_t frames_written = 0;   // rows handed to HDF5
  std::int64_t frames_flushed = 0;   // rows durable on disk (as of the last flush)
  std::int64_t frames_dropped = 0;   // whole frames not recorded (queue full, after failure)
  std::int64_t images_dropped = 0;   // frames recorded without their images
  std::int64_t flushes = 0;
  std::int64_t image_bytes = 0;  // encoded/raw image bytes written
  bool failed = false;           // a write error stopped the recording
  std::string error;             // what failed, naming the file, when failed
};

// The name a session has while its metadata is written (path + this): renamed to `path` once that
// is on disk, so a recorder killed as it starts leaves no unreadable session, only this file
// (no frame in it; the next recording to `path` overwrites it).
inline constexpr const char* kCreatingSuffix = ".creating";

class SessionWriter {
 public:
  // Creates `path` (overwrites when `overwrite`, else throws IoError if it exists), writes the
  // metadata and starts the writer thread. Throws IoError when the file cannot be created.
  // `path` appears only with its metadata on disk (see kCreatingSuffix).
  SessionWriter(const std::string& path, const SessionMetadata& metadata, SessionWriterOptions options = {},
                bool overwrite = true);
  ~SessionWriter();  // close(), swallowing errors (they stay in stats())
  SessionWriter(const SessionWriter&) = delete;
  SessionWriter& operator=(const SessionWriter&) = delete;

  // Queues one frame. Never throws; never blocks on the disk unless wait_when_full. Returns
  // false when the frame was dropped (queue full, writer failed or closed); the drop is counted.
  bool push(const pipeline::Runner::ResultPtr& result);
  // A Runner frame sink that pushes every result.
  pipeline::Runner::FrameSink sink();

  // Drains the queue, writes, flushes and closes the file; marks it closed cleanly. Returns
  // the final counters (failed/error set when a write error stopped the recording). Safe to
  // call twice.
  SessionWriterStats close();
  SessionWriterStats stats() const;
  const std::string& path() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace reachlab::sessions
