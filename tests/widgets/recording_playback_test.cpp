// Record → stop → open: the real pipeline (synthetic performer, both solvers) runs on the
// Runner with the recording panel's sink; the player then shows, frame by frame, the postures
// that were computed live, with the stored images, and seeks, steps and plays.
#include <gtest/gtest.h>

#include <QApplication>
#include <QDir>
#include <QFileInfo>
#include <QTest>
#include <algorithm>
#include <mutex>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/runner.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/recording_panel.h"
#include "reachlab/widgets/session_player.h"
#include "support/qt_wait.h"

namespace reachlab::widgets {
namespace {

void saveScreenshot(QWidget& widget, const char* name) {
  const QByteArray dir = qgetenv("REACHLAB_SCREENSHOT_DIR");
  if (dir.isEmpty()) return;
  QDir().mkpath(QString::fromUtf8(dir));
  widget.grab().save(QDir(QString::fromUtf8(dir)).filePath(name));
}

// A Runner over the synthetic performer with the real FramePipeline and both solvers.
std::unique_ptr<pipeline::Runner> syntheticRunner(int frames, pipeline::StereoCalibration& rig,
                                                  ik::Skeleton& skeleton, bool loop = false) {
  pipeline::SyntheticSourceOptions options;
  options.motion = "imaginary-box";
  auto source = std::make_unique<pipeline::SyntheticSource>(options);
  rig = source->rig();
  skeleton = source->trueSkeleton();
  auto processor = std::make_unique<pipeline::FramePipeline>(rig, skeleton, pipeline::PipelineSettings{},
                                                             std::make_unique<ik::AnalyticSolver>(skeleton),
                                                             std::make_unique<ik::PikSolver>(skeleton));
  pipeline::RunnerOptions run;
  run.real_time = false;
  run.max_frames = frames;
  run.loop = loop;
  return std::make_unique<pipeline::Runner>(std::move(source), std::move(processor), run);
}

TEST(RecordingPanel, ABadPathIsReportedAndNothingRecords) {
  RecordingPanel panel;
  panel.setPath("/nonexistent-dir/reachlab/session.h5");
  EXPECT_FALSE(panel.start());
  EXPECT_FALSE(panel.recording());
  EXPECT_TRUE(panel.statusText().contains("Recording not started")) << panel.statusText().toStdString();
  EXPECT_TRUE(panel.statusText().contains("/nonexistent-dir/reachlab/session.h5"))
      << panel.statusText().toStdString();
  // The sink is inert while not recording.
  auto result = std::make_shared<pipeline::FrameResult>();
  panel.sink()(result);
  EXPECT_EQ(panel.status().frames_received, 0);
}

TEST(RecordingPlayback, RecordStopOpenPlaysBackTheSamePostures) {
  applyDarkTheme(*qApp);
  const QString path = QDir::temp().filePath("reachlab_record_playback_test.h5");
  QFile::remove(path);
  constexpr int kFrames = 40;
  pipeline::StereoCalibration rig;
  ik::Skeleton skeleton;
  auto runner = syntheticRunner(kFrames, rig, skeleton);

  RecordingPanel panel;
  panel.setPath(path);
  panel.setImageStorage(sessions::ImageStorage::Jpeg);
  panel.setMetadataProvider([&] {
    sessions::SessionMetadata m;
    m.source = "synthetic: imaginary-box";
    m.frame_rate = 30.0;
    m.calibration = rig;
    m.skeleton = skeleton;
    return m;
  });
  std::mutex mutex;
  std::vector<pipeline::Runner::ResultPtr> live;  // what the pipeline computed, in order
  auto record = panel.sink();
  runner->setFrameSink([&](const pipeline::Runner::ResultPtr& r) {
    record(r);
    std::lock_guard<std::mutex> lock(mutex);
    live.push_back(r);
  });
  ASSERT_TRUE(panel.start()) << panel.statusText().toStdString();
  EXPECT_TRUE(panel.recording());
  runner->start();
  runner->waitUntilNotRunning(120.0);
  runner->stop();
  const sessions::SessionWriterStats stats = panel.stop();
  EXPECT_FALSE(panel.recording());
  ASSERT_FALSE(stats.failed) << stats.error;
  ASSERT_EQ(live.size(), static_cast<std::size_t>(kFrames));
  EXPECT_EQ(stats.frames_received, kFrames);
  EXPECT_EQ(stats.frames_written + stats.frames_dropped, kFrames);
  const RecordingStatusView v = panel.status();
  EXPECT_GT(v.size_bytes, 0);
  EXPECT_EQ(v.size_bytes, QFileInfo(path).size());
  EXPECT_NEAR(v.duration_s, live.back()->t_s - live.front()->t_s, 1e-9);
  EXPECT_TRUE(panel.statusText().contains("reachlab_record_playback_test.h5"))
      << panel.statusText().toStdString();
  EXPECT_TRUE(panel.statusText().contains("dropped: ")) << panel.statusText().toStdString();

  SessionPlayer player;
  player.resize(1500, 600);
  player.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&player));
  ASSERT_TRUE(player.open(path)) << player.statusText().toStdString();
  ASSERT_EQ(player.frameCount(), static_cast<int>(stats.frames_written));
  EXPECT_EQ(player.analyses().front(), "recorded");
  // Every written frame shows the postures computed live for it.
  int compared = 0;
  for (int i = 0; i < player.frameCount(); ++i) {
    player.seek(i);
    ASSERT_EQ(player.currentFrame(), i);
    const auto& f = player.reader()->frames();
    const auto it =
        std::find_if(live.begin(), live.end(), [&](const auto& r) { return r->index == f.index[i]; });
    ASSERT_NE(it, live.end());
    EXPECT_DOUBLE_EQ(player.shownTime(), (*it)->t_s);
    for (ik::SolverKind kind : {ik::SolverKind::Analytic, ik::SolverKind::Numeric}) {
      const ik::Posture& shown = player.shownPosture(kind);
      const ik::Posture& recorded = kind == ik::SolverKind::Analytic ? (*it)->analytic : (*it)->numeric;
      ASSERT_EQ(shown.valid, recorded.valid) << "frame " << i;
      for (std::size_t j = 0; j < ik::kJointCount && shown.valid; ++j)
        EXPECT_LT((shown.p_W[j] - recorded.p_W[j]).norm(), 1e-9) << "frame " << i << " joint " << j;
      compared += shown.valid ? 1 : 0;
    }
  }
  EXPECT_GT(compared, kFrames) << "both solvers produced postures on most frames";
  // Seek, step, play.
  player.seek(25);
  EXPECT_TRUE(player.shownImages()) << "JPEG frames were stored";
  EXPECT_TRUE(player.statusText().contains("frame 26 / ")) << player.statusText().toStdString();
  saveScreenshot(player, "playback_seeked.png");
  player.step(1);
  EXPECT_EQ(player.currentFrame(), 26);
  player.step(-2);
  EXPECT_EQ(player.currentFrame(), 24);
  player.seek(10'000);
  EXPECT_EQ(player.currentFrame(), player.frameCount() - 1);
  player.seek(player.frameCount() - 4);
  player.play();
  EXPECT_TRUE(player.playing());
  RL_WAIT_FOR(!player.playing(), 3000);
  EXPECT_EQ(player.currentFrame(), player.frameCount() - 1) << "played to the end and stopped";
  EXPECT_FALSE(player.showAnalysis("no-such-analysis"));
  EXPECT_TRUE(player.statusText().contains("no-such-analysis")) << player.statusText().toStdString();

  // A file that is not a session is refused with the reader's message.
  SessionPlayer other;
  const QString junk = QDir::temp().filePath("reachlab_not_a_session.h5");
  {
    QFile f(junk);
    ASSERT_TRUE(f.open(QIODevice::WriteOnly));
    f.write("not hdf5");
  }
  EXPECT_FALSE(other.open(junk));
  EXPECT_TRUE(other.statusText().contains("reachlab_not_a_session.h5")) << other.statusText().toStdString();
}

// The GUI's default "Loop": a recording over two passes of the clip reopens and plays (it was
// refused: "/frames/index is not increasing at row 33 (180 then 0)"), its index and time going on
// across the seam, and the panel never shows a negative duration.
TEST(RecordingPlayback, ARecordingOfTwoLoopsReopensAndPlays) {
  const QString path = QDir::temp().filePath("reachlab_record_two_loops_test.h5");
  QFile::remove(path);
  pipeline::StereoCalibration rig;
  ik::Skeleton skeleton;
  const int clip_frames =
      static_cast<int>(pipeline::SyntheticSource(pipeline::SyntheticSourceOptions{}).frameCount());
  const int frames = 2 * clip_frames + 10;  // two passes and the start of a third
  auto runner = syntheticRunner(frames, rig, skeleton, true);
  RecordingPanel panel;
  panel.setPath(path);
  panel.setImageStorage(sessions::ImageStorage::None);
  panel.setMetadataProvider([&] {
    sessions::SessionMetadata m;
    m.source = "synthetic: imaginary-box (looping)";
    m.frame_rate = 30.0;
    m.calibration = rig;
    m.skeleton = skeleton;
    return m;
  });
  auto record = panel.sink();
  double min_duration = 0.0;
  runner->setFrameSink([&](const pipeline::Runner::ResultPtr& r) { record(r); });
  ASSERT_TRUE(panel.start()) << panel.statusText().toStdString();
  runner->start();
  while (runner->stats().state == pipeline::RunnerState::Running) {
    QTest::qWait(20);
    min_duration = std::min(min_duration, panel.status().duration_s);
  }
  runner->stop();
  const sessions::SessionWriterStats stats = panel.stop();
  ASSERT_FALSE(stats.failed) << stats.error;
  EXPECT_GE(min_duration, 0.0) << "the panel showed a negative duration";
  EXPECT_EQ(stats.frames_written + stats.frames_dropped, frames);

  SessionPlayer player;
  ASSERT_TRUE(player.open(path)) << player.statusText().toStdString();
  ASSERT_EQ(player.frameCount(), static_cast<int>(stats.frames_written));
  ASSERT_GT(player.frameCount(), clip_frames + 1) << "the recording holds frames of the second pass";
  const auto& f = player.reader()->frames();
  for (std::size_t i = 1; i < f.index.size(); ++i) {
    ASSERT_GT(f.index[i], f.index[i - 1]) << "row " << i;
    ASSERT_GT(f.t_s[i], f.t_s[i - 1]) << "row " << i;
  }
  player.seek(player.frameCount() - 3);  // in the second pass
  EXPECT_TRUE(player.shownPosture(ik::SolverKind::Analytic).valid);
  player.play();
  RL_WAIT_FOR(!player.playing(), 3000);
  EXPECT_EQ(player.currentFrame(), player.frameCount() - 1);
}

}  // namespace
}  // namespace reachlab::widgets
