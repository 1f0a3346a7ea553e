// A recorded session replayed as a frame source decodes every frame into the frame's own
// image buffers (ARCHITECTURE.md: per-frame code does not allocate after warm-up), and never
// into images a consumer still holds.
#include <gtest/gtest.h>

#include "reachlab/sessions/session_writer.h"
#include "session_fixtures.h"
#include "session_frame_source.h"
#include "support/mat_allocation_counter.h"

namespace reachlab::sessions {
namespace {

using testing::tempPath;

std::string recordedSession(ImageStorage storage, int frames, cv::Size size) {
  const std::string path = tempPath("replay_reuse_" + imageStorageName(storage) + ".h5");
  SessionWriterOptions options;
  options.images = storage;
  SessionWriter writer(path, testing::syntheticMetadata(size), options);
  for (int i = 0; i < frames; ++i) writer.push(testing::syntheticResult(i, 5, size));
  const SessionWriterStats stats = writer.close();
  EXPECT_EQ(stats.images_dropped, 0);
  return path;
}

TEST(SessionFrameSource, DecodesIntoTheFramesBuffersWithoutAllocatingImages) {
  constexpr int kFrames = 12, kWarmUp = 2;
  const cv::Size size(160, 120);
  for (ImageStorage storage : {ImageStorage::Raw, ImageStorage::Png, ImageStorage::Jpeg}) {
    const std::string path = recordedSession(storage, kFrames, size);
    SessionFrameSource source(path);
    const SessionReader& reader = source.reader();
    test::ScopedMatAllocationCounter mats;
    pipeline::StereoFrame frame;
    long before = 0;
    for (int k = 0; k < kFrames; ++k) {
      if (k == kWarmUp) before = mats.count();
      ASSERT_EQ(source.next(frame).state, pipeline::SourceState::Ok) << imageStorageName(storage);
      // The same pixels as a decode into fresh images.
      cv::Mat left, right;
      const long fresh_before = mats.count();
      ASSERT_TRUE(reader.readImages(static_cast<std::size_t>(k), left, right));
      before += mats.count() - fresh_before;  // those two are the check's, not the source's
      ASSERT_EQ(frame.left.size(), size);
      EXPECT_EQ(cv::norm(frame.left, left, cv::NORM_INF), 0.0) << imageStorageName(storage) << " frame " << k;
      EXPECT_EQ(cv::norm(frame.right, right, cv::NORM_INF), 0.0)
          << imageStorageName(storage) << " frame " << k;
    }
    EXPECT_EQ(mats.count() - before, 0) << imageStorageName(storage) << ": image buffers allocated per frame";

    // A consumer holding the last images: the next frame goes elsewhere, the held ones stay.
    ASSERT_EQ(source.restart().state, pipeline::SourceState::Ok);
    ASSERT_EQ(source.next(frame).state, pipeline::SourceState::Ok);
    const cv::Mat held = frame.left, copy = frame.left.clone();
    ASSERT_EQ(source.next(frame).state, pipeline::SourceState::Ok);
    EXPECT_NE(frame.left.data, held.data);
    EXPECT_EQ(cv::norm(held, copy, cv::NORM_INF), 0.0) << imageStorageName(storage);
  }
}

}  // namespace
}  // namespace reachlab::sessions
