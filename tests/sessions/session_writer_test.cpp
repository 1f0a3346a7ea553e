#include "reachlab/sessions/session_writer.h"

#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <thread>

#include "reachlab/sessions/errors.h"
#include "reachlab/sessions/session_reader.h"
#include "session_fixtures.h"

namespace reachlab::sessions {
namespace {

using testing::syntheticMetadata;
using testing::syntheticResult;
using testing::tempPath;

void expectSamePosture(const ik::Posture& a, const ik::Posture& b) {
  EXPECT_EQ(a.valid, b.valid);
  for (std::size_t j = 0; j < ik::kJointCount; ++j) {
    EXPECT_EQ(a.p_W[j], b.p_W[j]);
    EXPECT_EQ(a.R_W[j].coeffs(), b.R_W[j].coeffs());
  }
  EXPECT_EQ(a.com_W, b.com_W);
  EXPECT_EQ(a.stats.status, b.stats.status);
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  EXPECT_EQ(a.stats.level_residual, b.stats.level_residual);
  EXPECT_EQ(a.stats.level_count, b.stats.level_count);
  EXPECT_EQ(a.stats.clamped_joints, b.stats.clamped_joints);
  EXPECT_EQ(a.stats.observer_fired, b.stats.observer_fired);
  EXPECT_EQ(a.stats.swivel_angle, b.stats.swivel_angle);
  EXPECT_EQ(a.stats.solve_time_us, b.stats.solve_time_us);
}

void expectSameGoal(const std::optional<Eigen::Vector3d>& a, const std::optional<Eigen::Vector3d>& b) {
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_EQ(*a, *b);
  }
}

// Writes `count` frames (seed-dependent values) and returns the writer's final stats.
SessionWriterStats record(const std::string& path, int count, std::uint32_t seed,
                          SessionWriterOptions options, cv::Size image_size = {0, 0}) {
  SessionWriter writer(path, syntheticMetadata(image_size.area() > 0 ? image_size : cv::Size(640, 480)),
                       options);
  for (int i = 0; i < count; ++i) {
    auto r = syntheticResult(i, seed, image_size);
    while (!writer.push(r)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  return writer.close();
}

TEST(SessionWriter, RoundTripIsBitEqualOverSeeds) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    const std::string path = tempPath("roundtrip.h5");
    SessionWriterOptions options;
    options.chunk_frames = 16;  // several batches and a partial last one
    const int count = 50 + static_cast<int>(seed) * 7;
    const SessionWriterStats stats = record(path, count, seed, options);
    EXPECT_FALSE(stats.failed) << stats.error;
    EXPECT_EQ(stats.frames_flushed, count);
    const SessionReader reader(path);
    ASSERT_EQ(reader.frameCount(), static_cast<std::size_t>(count));
    EXPECT_TRUE(reader.recording().closed_cleanly);
    EXPECT_EQ(reader.recording().state, "closed");
    EXPECT_TRUE(reader.warnings().empty());
    const FrameColumns& f = reader.frames();
    ASSERT_EQ(f.truth.size(), static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) {
      const auto expected = syntheticResult(i, seed);
      EXPECT_EQ(f.index[i], expected->index);
      EXPECT_EQ(f.t_s[i], expected->t_s);
      expectSameGoal(f.goals[i].head_W, expected->goals.head_W);
      expectSameGoal(f.goals[i].wrist_left_W, expected->goals.wrist_left_W);
      expectSameGoal(f.goals[i].wrist_right_W, expected->goals.wrist_right_W);
      expectSameGoal(f.goals[i].cog_W, expected->goals.cog_W);
      expectSamePosture(f.analytic[i], expected->analytic);
      expectSamePosture(f.numeric[i], expected->numeric);
      ASSERT_TRUE(f.truth[i].has_value());
      EXPECT_EQ(f.truth[i]->p_W, expected->truth->p_W);
      EXPECT_EQ(f.truth[i]->com_W, expected->truth->com_W);
      EXPECT_EQ(f.truth[i]->left_px, expected->truth->left_px);
      EXPECT_EQ(f.truth[i]->effector_visible, expected->truth->effector_visible);
      EXPECT_EQ(f.timings[i].total_us, expected->timings.total_us);
      EXPECT_EQ(f.timings[i].numeric_us, expected->timings.numeric_us);
      // /frames/vision and /frames/collision read back (they were written, never read).
      ASSERT_EQ(f.vision.size(), static_cast<std::size_t>(count));
      const pipeline::VisionResult& v = expected->vision;
      EXPECT_EQ(f.vision[i].valid, v.valid);
      for (std::size_t e = 0; e < 3; ++e) {
        EXPECT_EQ(f.vision[i].state[e], v.effectors[e].state);
        EXPECT_EQ(f.vision[i].confidence[e], v.effectors[e].confidence);
        EXPECT_EQ(f.vision[i].p_W[e], v.effectors[e].p_W);
      }
      for (std::size_t view = 0; view < 2; ++view) {
        EXPECT_EQ(f.vision[i].wrist_found[view], v.views[view].wrist_found);
        EXPECT_EQ(f.vision[i].cog_found[view], v.views[view].cog_found);
      }
      ASSERT_EQ(f.collision.size(), static_cast<std::size_t>(count));
      const ik::CollisionReport* reports[3] = {&expected->collision_analytic, &expected->collision_numeric,
                                               &expected->collision_truth};
      for (std::size_t k = 0; k < 3; ++k) {
        EXPECT_EQ(f.collision[i][k].evaluated, reports[k]->evaluated);
        EXPECT_EQ(f.collision[i][k].contact_count, reports[k]->contact_count + reports[k]->contacts_dropped);
        EXPECT_EQ(f.collision[i][k].min_distance, reports[k]->min_distance);
        EXPECT_EQ(f.collision[i][k].nearest_obstacle, reports[k]->nearest_obstacle);
      }
    }
  }
}

TEST(SessionWriter, MetadataRoundTrip) {
  const std::string path = tempPath("metadata.h5");
  record(path, 3, 9, {});
  const SessionReader reader(path);
  const SessionMetadata expected = syntheticMetadata();
  const SessionMetadata& m = reader.metadata();
  EXPECT_EQ(reader.formatVersion(), kSessionFormatVersion);
  EXPECT_EQ(m.source, expected.source);
  EXPECT_EQ(m.frame_rate, 30.0);
  EXPECT_FALSE(m.created_utc.empty());
  ASSERT_TRUE(m.calibration && m.skeleton);
  EXPECT_EQ(m.calibration->M1, expected.calibration->M1);
  EXPECT_EQ(m.calibration->F, expected.calibration->F);
  EXPECT_EQ(m.calibration->T, expected.calibration->T);
  EXPECT_EQ(m.calibration->image_size, expected.calibration->image_size);
  EXPECT_TRUE(m.calibration->X_WCl.isApprox(expected.calibration->X_WCl, 0.0));
  EXPECT_EQ(m.skeleton->rest_W, expected.skeleton->rest_W);
  EXPECT_EQ(m.skeleton->forearm_length, expected.skeleton->forearm_length);
  EXPECT_EQ(m.settings_json.at("pik"), expected.settings_json.at("pik"));
  EXPECT_NE(m.settings_json.at("recording").find("\"images\":\"none\""), std::string::npos);
  EXPECT_EQ(m.scene_json, expected.scene_json);
}

// A synthetic source's own skeleton (the truth body's sizes) is stored beside the clicked one in
// /truth_skeleton, read back as written, and absent when the source had none.
TEST(SessionWriter, TheTruthSkeletonRoundTripsAndIsAbsentWithoutOne) {
  const std::string path = tempPath("truth_skeleton.h5");
  SessionMetadata meta = syntheticMetadata();
  meta.truth_skeleton = ik::defaultSkeleton(1.93);
  {
    SessionWriter writer(path, meta, {});
    auto r = syntheticResult(0, 4, {0, 0});
    while (!writer.push(r)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
    writer.close();
  }
  const SessionReader reader(path);
  const SessionMetadata& m = reader.metadata();
  ASSERT_TRUE(m.truth_skeleton && m.skeleton);
  EXPECT_EQ(m.truth_skeleton->subject_height, 1.93);
  EXPECT_EQ(m.truth_skeleton->rest_W, meta.truth_skeleton->rest_W);
  EXPECT_EQ(m.truth_skeleton->thigh_length, meta.truth_skeleton->thigh_length);
  EXPECT_NE(m.truth_skeleton->subject_height, m.skeleton->subject_height);
  const std::string without = tempPath("no_truth_skeleton.h5");
  record(without, 1, 4, {});
  EXPECT_FALSE(SessionReader(without).metadata().truth_skeleton);
}

TEST(SessionWriter, StoresImagesRawPngAndJpeg) {
  const cv::Size size(160, 120);
  for (ImageStorage storage : {ImageStorage::Raw, ImageStorage::Png, ImageStorage::Jpeg}) {
    const std::string path = tempPath("images_" + imageStorageName(storage) + ".h5");
    SessionWriterOptions options;
    options.images = storage;
    const auto stats = record(path, 12, 3, options, size);
    EXPECT_EQ(stats.images_dropped, 0);
    EXPECT_GT(stats.image_bytes, 0);
    const SessionReader reader(path);
    EXPECT_EQ(reader.imageStorage(), storage);
    for (std::size_t i = 0; i < reader.frameCount(); ++i) {
      cv::Mat left, right;
      ASSERT_TRUE(reader.readImages(i, left, right));
      const auto expected = syntheticResult(static_cast<std::int64_t>(i), 3, size);
      ASSERT_EQ(left.size(), size);
      const double diff = cv::norm(left, expected->left, cv::NORM_INF);
      if (storage == ImageStorage::Jpeg) {
        EXPECT_LT(cv::norm(left, expected->left, cv::NORM_L1) / left.total() / 3, 3.0) << "mean abs error";
      } else {
        EXPECT_EQ(diff, 0.0) << imageStorageName(storage) << " frame " << i;
      }
      EXPECT_EQ(cv::norm(right, expected->right, storage == ImageStorage::Jpeg ? cv::NORM_L1 : cv::NORM_INF) /
                        (storage == ImageStorage::Jpeg ? right.total() * 3 : 1) <
                    3.0,
                true);
    }
  }
}

// Files we write must be readable by any HDF5 client: h5py reads shapes, values, attributes.
TEST(SessionWriter, H5pyReadsARecordedFile) {
  const std::string path = tempPath("h5py.h5");
  SessionWriterOptions options;
  options.images = ImageStorage::Png;
  record(path, 20, 5, options, {64, 48});
  const auto expected = syntheticResult(7, 5);
  const std::string script = tempPath("read_session.py");
  std::ofstream(script)
      << "import sys, h5py, numpy as np, json, cv2\n"
         "f = h5py.File(sys.argv[1], 'r')\n"
         "assert f.attrs['reachlab_format'].decode() == 'reachlab-session'\n"
         "assert int(f.attrs['format_version']) == 2\n"
         "n = f['frames/t_s'].shape[0]\n"
         "assert n == 20, n\n"
         "p = f['frames/postures/numeric/p_W']\n"
         "assert p.shape == (20, 17, 3), p.shape\n"
         "assert f['frames/postures/analytic/R_W'].attrs['order'].decode() == 'wxyz'\n"
         "print(repr(float(p[7, 9, 0])), repr(float(f['frames/goals/wrist_right_W'][7, 1])))\n"
         "json.loads(f['settings'].attrs['pik'].decode())\n"
         "o, s = f['frames/images/left_offset'][7], f['frames/images/left_size'][7]\n"
         "img = cv2.imdecode(f['frames/images/left_bytes'][o:o+s], cv2.IMREAD_COLOR)\n"
         "assert img.shape == (48, 64, 3), img.shape\n"
         "print(f['recording/counters'][:].tolist())\n";
  const std::string out_file = tempPath("h5py.out");
  const std::string command = "/usr/bin/python3 " + script + " " + path + " > " + out_file + " 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(out_file);
  std::string line1, line2;
  std::getline(in, line1);
  std::getline(in, line2);
  ASSERT_EQ(status, 0) << line1 << "\n" << line2;
  char expected_line[128];
  std::snprintf(expected_line, sizeof expected_line, "%.17g %.17g", expected->numeric.p_W[9].x(),
                expected->goals.wrist_right_W->y());
  double a = 0, b = 0;
  ASSERT_EQ(std::sscanf(line1.c_str(), "%lf %lf", &a, &b), 2) << line1;
  EXPECT_EQ(a, expected->numeric.p_W[9].x());
  EXPECT_EQ(b, expected->goals.wrist_right_W->y());
  EXPECT_EQ(line2.rfind("[20, 20, 0, ", 0), 0u) << "counters: received, written, dropped: " << line2;
}

// A frame source faster than the disk: every frame is either written or counted as dropped.
TEST(SessionWriter, DropsAreCountedNeverSilent) {
  const std::string path = tempPath("drops.h5");
  SessionWriterOptions options;
  options.images = ImageStorage::Png;
  options.queue_frames = 4;
  options.queue_image_frames = 2;
  const cv::Size size(320, 240);
  SessionWriter writer(path, syntheticMetadata(size), options);
  const int count = 300;
  int accepted = 0;
  auto image_frame = syntheticResult(0, 1, size);
  for (int i = 0; i < count; ++i) {
    auto r = std::make_shared<pipeline::FrameResult>(*image_frame);
    r->index = i;
    r->t_s = i / 1000.0;
    accepted += writer.push(r) ? 1 : 0;
  }
  const SessionWriterStats stats = writer.close();
  EXPECT_FALSE(stats.failed) << stats.error;
  EXPECT_EQ(stats.frames_received, count);
  EXPECT_EQ(stats.frames_written, accepted);
  EXPECT_EQ(stats.frames_written + stats.frames_dropped, count);
  EXPECT_GT(stats.images_dropped, 0) << "images go first when the disk is behind";
  const SessionReader reader(path);
  EXPECT_EQ(static_cast<int>(reader.frameCount()), accepted);
  EXPECT_EQ(reader.recording().frames_dropped, stats.frames_dropped);
  EXPECT_EQ(reader.recording().images_dropped, stats.images_dropped);
  int without_images = 0;
  for (std::size_t i = 0; i < reader.frameCount(); ++i) {
    cv::Mat l, r;
    without_images += reader.readImages(i, l, r) ? 0 : 1;
  }
  EXPECT_EQ(without_images, stats.images_dropped);
}

TEST(SessionWriter, PushNeverWaitsOnTheDisk) {
  const std::string path = tempPath("nonblocking.h5");
  SessionWriterOptions options;
  options.images = ImageStorage::Raw;
  options.deflate_level = 9;  // a slow disk, on purpose: seconds for these frames
  SessionWriter writer(path, syntheticMetadata(), options);
  auto frame = syntheticResult(0, 1, {640, 480});
  std::vector<double> push_us;
  for (int i = 0; i < 100; ++i) {
    auto r = std::make_shared<pipeline::FrameResult>(*frame);
    r->index = i;
    const auto t0 = std::chrono::steady_clock::now();
    writer.push(r);
    push_us.push_back(
        std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  const std::int64_t written_when_pushes_done = writer.stats().frames_written;
  const auto stats = writer.close();
  std::sort(push_us.begin(), push_us.end());
  // All pushes returned while the writer was still far behind: they did not wait for it.
  EXPECT_LT(written_when_pushes_done, 50);
  EXPECT_EQ(stats.frames_written + stats.frames_dropped, 100);
  EXPECT_LT(push_us[push_us.size() / 2], 200.0) << "median push, microseconds";
}

// Runs `child` in a forked process (exit code = its return value).
template <typename Fn>
pid_t forkChild(Fn child) {
  std::fflush(nullptr);
  const pid_t pid = fork();
  if (pid == 0) _exit(child());
  return pid;
}

// kill -9 while recording: the file opens afterwards with every frame up to the last flush.
TEST(SessionWriter, SurvivesKillNine) {
  const std::string path = tempPath("killed.h5");
  int fds[2];
  ASSERT_EQ(pipe(fds), 0);
  const pid_t pid = forkChild([&] {
    close(fds[0]);
    SessionWriterOptions options;
    options.flush_interval_s = 0.1;
    options.images = ImageStorage::Jpeg;
    options.chunk_frames = 8;
    SessionWriter writer(path, syntheticMetadata({160, 120}), options);
    std::int64_t reported = 0;
    for (int i = 0;; ++i) {
      writer.push(syntheticResult(i, 11, {160, 120}));
      const std::int64_t flushed = writer.stats().frames_flushed;
      if (flushed != reported) {
        reported = flushed;
        if (write(fds[1], &flushed, sizeof flushed) != sizeof flushed) return 2;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  });
  close(fds[1]);
  std::int64_t flushed = 0, value = 0;
  int reports = 0;
  while (reports < 6 && read(fds[0], &value, sizeof value) == sizeof value) {
    flushed = value;
    ++reports;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(37));  // mid-batch, between flushes
  ASSERT_EQ(kill(pid, SIGKILL), 0);
  int status = 0;
  waitpid(pid, &status, 0);
  close(fds[0]);
  ASSERT_TRUE(WIFSIGNALED(status));
  ASSERT_GT(flushed, 0);

  const SessionReader reader(path);
  EXPECT_FALSE(reader.recording().closed_cleanly);
  EXPECT_FALSE(reader.warnings().empty());
  ASSERT_GE(static_cast<std::int64_t>(reader.frameCount()), flushed);
  // Frames the loaded machine could not queue are counted drops (gaps in index); every row
  // present holds exactly the data of its frame.
  for (std::size_t i = 0; i < reader.frameCount(); ++i) {
    const std::int64_t index = reader.frames().index[i];
    ASSERT_TRUE(i == 0 || index > reader.frames().index[i - 1]);
    const auto expected = syntheticResult(index, 11);
    EXPECT_EQ(reader.frames().numeric[i].p_W, expected->numeric.p_W);
  }
  int with_images = 0;
  for (std::size_t i = 0; i < reader.frameCount(); ++i) {
    cv::Mat l, r;
    with_images += reader.readImages(i, l, r) ? 1 : 0;
  }
  EXPECT_GT(with_images, 0);
  // A third-party client opens it too (as a SWMR reader: the writer never closed it).
  const std::string command =
      "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File('" + path +
      "','r',swmr=True); sys.exit(0 if f['frames/t_s'].shape[0]>=" + std::to_string(flushed) + " else 1)\"";
  EXPECT_EQ(std::system(command.c_str()), 0);
}

// kill -9 at random moments, many of them inside a flush (flushes every 20 ms with raw images
// take a good part of the time): every killed file must open with every frame the writer had
// reported flushed, each row holding its frame's data. REACHLAB_KILL_LOOPS sets the number
// of kills (default 8; the crash-safety numbers in docs/session-format.md come from 200).
TEST(SessionWriter, SurvivesRepeatedKillNineAtRandomTimes) {
  const char* env = std::getenv("REACHLAB_KILL_LOOPS");
  const int loops = env ? std::max(1, std::atoi(env)) : 8;
  std::mt19937 rng(20261217);
  std::uniform_int_distribution<int> delay_us(0, 120000);
  int opened = 0, failed = 0;
  std::int64_t total_rows = 0;
  for (int loop = 0; loop < loops; ++loop) {
    const std::string path = tempPath("killed_loop.h5");
    int fds[2];
    ASSERT_EQ(pipe(fds), 0);
    const pid_t pid = forkChild([&] {
      close(fds[0]);
      SessionWriterOptions options;
      options.flush_interval_s = 0.02;
      options.images = loop % 2 == 0 ? ImageStorage::Raw : ImageStorage::Jpeg;
      options.chunk_frames = 16;
      SessionWriter writer(path, syntheticMetadata({160, 120}), options);
      std::int64_t reported = 0;
      for (int i = 0;; ++i) {
        writer.push(syntheticResult(i, 5, {160, 120}));
        const std::int64_t flushed = writer.stats().frames_flushed;
        if (flushed != reported) {
          reported = flushed;
          if (write(fds[1], &flushed, sizeof flushed) != sizeof flushed) return 2;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      }
    });
    close(fds[1]);
    std::int64_t flushed = 0;
    ASSERT_EQ(read(fds[0], &flushed, sizeof flushed), static_cast<ssize_t>(sizeof flushed));  // first flush
    // Drain the flush reports on a thread while the kill moment approaches.
    std::atomic<std::int64_t> last_flushed{flushed};
    std::thread drain([&] {
      std::int64_t v = 0;
      while (read(fds[0], &v, sizeof v) == sizeof v) last_flushed = v;
    });
    std::this_thread::sleep_for(std::chrono::microseconds(delay_us(rng) + 5000 * (loop % 4)));
    const std::int64_t flushed_before_kill = last_flushed.load();
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    int status = 0;
    waitpid(pid, &status, 0);
    drain.join();
    close(fds[0]);
    ASSERT_TRUE(WIFSIGNALED(status));
    try {
      const SessionReader reader(path);
      ++opened;
      total_rows += static_cast<std::int64_t>(reader.frameCount());
      EXPECT_GE(static_cast<std::int64_t>(reader.frameCount()), flushed_before_kill) << "kill " << loop;
      for (std::size_t i = 0; i < reader.frameCount(); ++i) {
        const std::int64_t index = reader.frames().index[i];
        ASSERT_TRUE(i == 0 || index > reader.frames().index[i - 1]) << "kill " << loop << " row " << i;
        EXPECT_EQ(reader.frames().numeric[i].p_W, syntheticResult(index, 5)->numeric.p_W)
            << "kill " << loop << " row " << i;
      }
      cv::Mat l, r;
      if (reader.frameCount() > 0) {
        EXPECT_NO_THROW(reader.readImages(reader.frameCount() - 1, l, r)) << "kill " << loop;
      }
    } catch (const std::exception& e) {
      ++failed;
      ADD_FAILURE() << "kill " << loop << ": the killed file does not open: " << e.what();
    }
  }
  std::printf("[ kill -9 ] %d kills: %d files opened, %d failed, %lld rows recovered in all\n", loops, opened,
              failed, static_cast<long long>(total_rows));
  RecordProperty("kills", loops);
  RecordProperty("kill_failures", failed);
}

// A write error (here: ENOSPC, the disk filled behind the free-space check's back) stops the
// recording with a clear message; what was flushed before stays readable. Known limit: after
// such a failed close, libhdf5 1.10.8's shutdown closes the file again and crashes in
// H5F__close_cb at exit; the child leaves through _exit, so this test does not cover the exit.
// The usual full disk never gets here: the writer stops cleanly on its free-space check.
TEST(SessionWriter, WriteErrorStopsRecordingAndKeepsData) {
  const std::string path = tempPath("full_disk.h5");
  const std::string message_file = tempPath("full_disk.msg");
  const pid_t pid = forkChild([&] {
    SessionWriterOptions options;
    options.images = ImageStorage::Raw;
    options.deflate_level = 0;
    options.flush_interval_s = 0.05;
    SessionWriter writer(path, syntheticMetadata({320, 240}), options);
    auto frame = syntheticResult(0, 1, {320, 240});
    for (int i = 0; i < 400 && !writer.stats().failed; ++i) {
      if (i == 60) {
        // The disk fills: from now on the file's writes fail with ENOSPC, as on a full disk
        // (its descriptor is pointed at /dev/full; the free-space check cannot see this).
        for (const auto& fd : std::filesystem::directory_iterator("/proc/self/fd")) {
          std::error_code ec;
          if (std::filesystem::read_symlink(fd.path(), ec) != std::filesystem::path(path)) continue;
          const int full = open("/dev/full", O_RDWR);
          dup2(full, std::stoi(fd.path().filename().string()));
          close(full);
        }
      }
      auto r = std::make_shared<pipeline::FrameResult>(*frame);
      r->index = i;
      r->t_s = i / 30.0;
      while (!writer.push(r) && !writer.stats().failed)
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    const SessionWriterStats stats = writer.close();
    std::ofstream(message_file) << stats.failed << "\n"
                                << stats.frames_flushed << "\n"
                                << stats.error << "\n";
    return 0;
  });
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "signal " << WTERMSIG(status);
  ASSERT_EQ(WEXITSTATUS(status), 0);
  std::ifstream in(message_file);
  int failed = 0;
  std::int64_t flushed = 0;
  std::string error;
  in >> failed >> flushed;
  in.ignore();
  std::getline(in, error);
  EXPECT_EQ(failed, 1);
  EXPECT_NE(error.find(path), std::string::npos) << error;
  EXPECT_NE(error.find("write failed"), std::string::npos) << error;
  EXPECT_NE(error.find("No space left on device"), std::string::npos)
      << "the OS cause is in the message: " << error;
  ASSERT_GT(flushed, 0);
  const SessionReader reader(path);
  EXPECT_GE(static_cast<std::int64_t>(reader.frameCount()), flushed);
  EXPECT_FALSE(reader.recording().closed_cleanly);
}

TEST(SessionWriter, CannotCreateFileIsIoError) {
  EXPECT_THROW(SessionWriter("/nonexistent-dir/x.h5", syntheticMetadata()), IoError);
}

// kill -9 while the writer builds the file (its metadata not flushed yet; HDF5 wrote the
// superblock at once): before, the session path held a 48-byte file that no reader could open
// ("bad object header version number", 9 kills of 10 right after the file appeared). The
// session now appears under its name only with its metadata on disk.
TEST(SessionWriter, AKillWhileTheFileIsCreatedLeavesNoUnreadableSession) {
  const std::string path = tempPath("killed_at_start.h5");
  const std::string creating = path + kCreatingSuffix;
  int caught = 0;
  for (int trial = 0; trial < 40 && caught < 3; ++trial) {
    std::filesystem::remove(path);
    std::filesystem::remove(creating);
    const pid_t pid = forkChild([&] {
      SessionWriter writer(path, syntheticMetadata({160, 120}));
      for (;;) std::this_thread::sleep_for(std::chrono::milliseconds(10));
      return 0;
    });
    bool seen = false;
    const auto t0 = std::chrono::steady_clock::now();
    while (!std::filesystem::exists(path) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(10))
      if (std::filesystem::exists(creating)) {
        seen = true;
        break;
      }
    ASSERT_EQ(kill(pid, SIGKILL), 0);
    int status = 0;
    waitpid(pid, &status, 0);
    if (!seen) continue;  // the child was faster than the poll: no kill inside the window
    ++caught;
    if (std::filesystem::exists(path)) {  // renamed between the poll and the kill: it is whole
      const SessionReader reader(path);
      EXPECT_EQ(reader.frameCount(), 0u);
    }
  }
  EXPECT_GT(caught, 0) << "no kill landed while the file was being created";
  // What a killed start leaves is overwritten by the next recording to the same path.
  {
    SessionWriter writer(path, syntheticMetadata({160, 120}));
    writer.push(syntheticResult(0, 11));
    writer.close();
  }
  EXPECT_FALSE(std::filesystem::exists(creating));
  EXPECT_EQ(SessionReader(path).frameCount(), 1u);
}

// A file that holds only HDF5's superblock (what an older recorder killed at its start left):
// the reader says nothing was flushed instead of "bad object header version number".
TEST(SessionReaderBadInput, ASuperblockOnlyFileSaysNothingWasFlushed) {
  const std::string path = tempPath("superblock_only.h5");
  std::filesystem::remove(path);
  // h5py creates it and the process ends without closing it (os._exit).
  const std::string command = "/usr/bin/python3 -c \"import h5py, os; f = h5py.File('" + path +
                              "', 'w', libver='latest'); os._exit(0)\"";
  ASSERT_EQ(std::system(command.c_str()), 0);
  ASSERT_LE(std::filesystem::file_size(path), 4096u);
  try {
    SessionReader reader(path);
    FAIL() << "opened a file holding only a superblock";
  } catch (const FormatError& e) {
    EXPECT_NE(std::string(e.what()).find("nothing was flushed, no frame to read"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace reachlab::sessions
