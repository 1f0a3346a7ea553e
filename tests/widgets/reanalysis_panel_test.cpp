// Reanalysis from the window on a recorded synthetic session: a cancelled run leaves the file
// byte-for-byte unchanged and valid; a completed one stores the analysis, the comparison
// report lists its tracks next to the recorded ones, and the player can show it.
#include <gtest/gtest.h>

#include <QApplication>
#include <QCheckBox>
#include <QCryptographicHash>
#include <QDir>
#include <QFile>
#include <QPainter>
#include <QPixmap>
#include <QProgressDialog>
#include <QPushButton>
#include <QTest>
#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/frame/frame_pipeline.h"
#include "reachlab/pipeline/frame/runner.h"
#include "reachlab/pipeline/performer/performer_model.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/sessions/reanalysis.h"
#include "reachlab/sessions/session_writer.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/reanalysis_panel.h"
#include "reachlab/widgets/session_player.h"
#include "session_report_view.h"
#include "support/qt_wait.h"

namespace reachlab::widgets {
namespace {

QByteArray fileHash(const QString& path) {
  QFile f(path);
  if (!f.open(QIODevice::ReadOnly)) return {};
  return QCryptographicHash::hash(f.readAll(), QCryptographicHash::Sha256);
}

// Records `frames` frames of the synthetic performer through the real pipeline (with its
// stereo frames when `images` is not None).
void recordSession(const QString& path, int frames,
                   sessions::ImageStorage images = sessions::ImageStorage::None) {
  pipeline::SyntheticSourceOptions options;
  options.motion = "imaginary-box";
  options.loop = true;
  auto source = std::make_unique<pipeline::SyntheticSource>(options);
  const pipeline::StereoCalibration rig = source->rig();
  const ik::Skeleton skeleton = source->trueSkeleton();
  auto processor = std::make_unique<pipeline::FramePipeline>(rig, skeleton, pipeline::PipelineSettings{},
                                                             std::make_unique<ik::AnalyticSolver>(skeleton),
                                                             std::make_unique<ik::PikSolver>(skeleton));
  pipeline::RunnerOptions run;
  run.real_time = false;
  run.max_frames = frames;
  run.loop = true;
  pipeline::Runner runner(std::move(source), std::move(processor), run);
  sessions::SessionMetadata metadata;
  metadata.source = "synthetic: imaginary-box";
  metadata.frame_rate = 30.0;
  metadata.calibration = rig;
  metadata.skeleton = skeleton;
  sessions::SessionWriterOptions writer_options;
  writer_options.queue_frames = static_cast<std::size_t>(frames) + 16;  // keep every frame
  writer_options.images = images;
  writer_options.queue_image_frames = static_cast<std::size_t>(frames) + 16;
  sessions::SessionWriter writer(path.toStdString(), metadata, writer_options);
  runner.setFrameSink(writer.sink());
  runner.start();
  runner.waitUntilNotRunning(300.0);
  runner.stop();
  const auto stats = writer.close();
  ASSERT_FALSE(stats.failed) << stats.error;
  ASSERT_EQ(stats.frames_written, frames);
}

// A long session of goals only (the performer's true head, wrists and CoM along its motion, no
// images, no vision): cheap to write, and long enough that a reanalysis takes seconds.
void writeGoalsSession(const QString& path, int frames) {
  pipeline::SyntheticSourceOptions options;
  pipeline::SyntheticSource source(options);
  sessions::SessionMetadata metadata;
  metadata.source = "synthetic goals: imaginary-box";
  metadata.frame_rate = 30.0;
  metadata.calibration = source.rig();
  metadata.skeleton = source.trueSkeleton();
  sessions::SessionWriterOptions writer_options;
  writer_options.queue_frames = static_cast<std::size_t>(frames) + 16;
  sessions::SessionWriter writer(path.toStdString(), metadata, writer_options);
  pipeline::PerformerPose pose;
  for (int i = 0; i < frames; ++i) {
    auto r = std::make_shared<pipeline::FrameResult>();
    r->index = i;
    r->t_s = i / 30.0;
    source.motion().evaluate(std::fmod(r->t_s, source.motion().duration()), pose);
    const pipeline::GroundTruth truth = pipeline::groundTruthOf(source.model(), pose, source.rig());
    r->goals.head_W = truth.p_W[ik::index(ik::Joint::Head)];
    r->goals.wrist_left_W = truth.p_W[ik::index(ik::Joint::WristLeft)];
    r->goals.wrist_right_W = truth.p_W[ik::index(ik::Joint::WristRight)];
    r->goals.cog_W = truth.com_W;
    r->truth = truth;
    ASSERT_TRUE(writer.push(r));
  }
  const auto stats = writer.close();
  ASSERT_FALSE(stats.failed) << stats.error;
  ASSERT_EQ(stats.frames_written, frames);
}

// The progress dialog over the panel (the dialog is a window of its own: painted in).
void saveProgressScreenshot(ReanalysisPanel& panel, const char* name) {
  const QByteArray dir = qgetenv("REACHLAB_SCREENSHOT_DIR");
  if (dir.isEmpty()) return;
  QPixmap shot = panel.grab();
  const QPixmap dialog = panel.progressDialog()->grab();
  QPainter painter(&shot);
  painter.drawPixmap((shot.width() - dialog.width()) / 2, (shot.height() - dialog.height()) / 3, dialog);
  painter.setPen(QColor(120, 170, 255));
  painter.drawRect((shot.width() - dialog.width()) / 2 - 1, (shot.height() - dialog.height()) / 3 - 1,
                   dialog.width() + 1, dialog.height() + 1);
  painter.end();
  shot.save(QDir(QString::fromUtf8(dir)).filePath(name));
}

TEST(ReanalysisPanel, ALongRunShowsItsProgressAndCancelsHalfWayWithoutWriting) {
  applyDarkTheme(*qApp);
  const QString path = QDir::temp().filePath("reachlab_reanalysis_long_test.h5");
  QFile::remove(path);
  ASSERT_NO_FATAL_FAILURE(writeGoalsSession(path, 20000));
  const QByteArray before = fileHash(path);
  ReanalysisPanel panel;
  panel.resize(1500, 900);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  ASSERT_TRUE(panel.setSession(path)) << panel.messageText().toStdString();
  EXPECT_FALSE(panel.visionBox()->isEnabled()) << "goals only: no stereo frames to rerun vision on";
  sessions::ReanalysisOptions options;
  options.name = "long_sweep";
  options.analytic = true;
  options.pik_steps = {5, 10, 20, 40};
  panel.setOptions(options);
  ASSERT_TRUE(panel.start());
  RL_WAIT_FOR(panel.progressDialog()->value() >= 250 || !panel.running(), 120000);
  ASSERT_TRUE(panel.running()) << "the run ended before a quarter was reported";
  EXPECT_LT(panel.progressDialog()->value(), 1000);
  EXPECT_TRUE(panel.progressDialog()->isVisible());
  saveProgressScreenshot(panel, "reanalysis_progress.png");
  QTest::mouseClick(panel.progressDialog()->findChild<QPushButton*>(), Qt::LeftButton);
  panel.waitUntilFinished();
  EXPECT_TRUE(panel.messageText().contains("cancelled")) << panel.messageText().toStdString();
  EXPECT_EQ(fileHash(path), before) << "a cancelled reanalysis must not touch the file";
  sessions::SessionReader reader(path.toStdString());
  EXPECT_TRUE(reader.analysisNames().empty());
  EXPECT_EQ(reader.frameCount(), 20000u);
}

TEST(ReanalysisPanel, ACancelledRunLeavesTheFileUnchangedAndACompletedOneIsCompared) {
  applyDarkTheme(*qApp);
  const QString path = QDir::temp().filePath("reachlab_reanalysis_panel_test.h5");
  QFile::remove(path);
  ASSERT_NO_FATAL_FAILURE(recordSession(path, 300));
  const QByteArray before = fileHash(path);
  ASSERT_FALSE(before.isEmpty());

  ReanalysisPanel panel;
  panel.resize(1500, 900);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  EXPECT_FALSE(panel.setSession(path + ".missing"));
  EXPECT_TRUE(panel.messageText().contains(".missing")) << panel.messageText().toStdString();
  ASSERT_TRUE(panel.setSession(path)) << panel.messageText().toStdString();
  EXPECT_TRUE(panel.reportView()->table2Text().contains("recorded_analytic"))
      << panel.reportView()->table2Text().toStdString();

  // A player showing the same session: released for the write, reopened after it.
  SessionPlayer player;
  ASSERT_TRUE(player.open(path));
  player.seek(100);
  QObject::connect(&panel, &ReanalysisPanel::releaseSession, &player, &SessionPlayer::releaseFile);
  QObject::connect(&panel, &ReanalysisPanel::analysisWritten, &player, &SessionPlayer::reloadAnalyses);

  sessions::ReanalysisOptions options;
  options.name = "steps_sweep";
  options.analytic = true;
  options.pik_steps = {1, 5, 10, 20, 30};
  panel.setOptions(options);

  // Cancelled with the dialog's own Cancel button, as the user presses it (this run is short:
  // the cancel may land after the solving, before the write): nothing written, same bytes.
  sessions::ReanalysisOptions heavy = options;
  heavy.analytic = false;
  heavy.pik_steps = {300, 400};
  panel.setOptions(heavy);
  ASSERT_TRUE(panel.start()) << panel.messageText().toStdString();
  EXPECT_TRUE(panel.running());
  EXPECT_FALSE(panel.start()) << "one at a time";
  // Clicked before the event loop runs again: the worker's end cannot be handled first, so the
  // outcome does not depend on how fast this machine solves (the long test cancels mid-run).
  auto* cancel_button = panel.progressDialog()->findChild<QPushButton*>();
  ASSERT_NE(cancel_button, nullptr);
  QTest::mouseClick(cancel_button, Qt::LeftButton);
  panel.waitUntilFinished();
  EXPECT_TRUE(panel.messageText().contains("cancelled")) << panel.messageText().toStdString();
  EXPECT_EQ(fileHash(path), before) << "a cancelled reanalysis must not touch the file";
  {
    sessions::SessionReader reader(path.toStdString());
    EXPECT_TRUE(reader.analysisNames().empty());
    EXPECT_EQ(reader.frameCount(), 300u);
  }
  EXPECT_TRUE(player.isOpen()) << "nothing was written: the player kept the file";

  panel.setOptions(options);
  // Cancel through the dialog's cancel() slot (Escape) works as well.
  ASSERT_TRUE(panel.start());
  panel.progressDialog()->cancel();
  panel.waitUntilFinished();
  EXPECT_TRUE(panel.messageText().contains("cancelled")) << panel.messageText().toStdString();
  EXPECT_EQ(fileHash(path), before);

  // Bad options are named before anything runs.
  options.pik_steps = {5, 0};
  panel.setOptions(options);
  ASSERT_TRUE(panel.start());
  panel.waitUntilFinished();
  EXPECT_TRUE(panel.messageText().contains("failed")) << panel.messageText().toStdString();
  EXPECT_EQ(fileHash(path), before);

  // Completed: stored, compared, playable.
  options.pik_steps = {1, 5, 10, 20, 30};
  panel.setOptions(options);
  ASSERT_TRUE(panel.start());
  panel.waitUntilFinished();
  EXPECT_TRUE(panel.messageText().contains("stored")) << panel.messageText().toStdString();
  EXPECT_NE(fileHash(path), before);
  const QString table = panel.reportView()->table2Text();
  EXPECT_TRUE(table.contains("recorded_numeric")) << table.toStdString();
  EXPECT_TRUE(table.contains("steps_sweep/analytic")) << table.toStdString();
  EXPECT_TRUE(table.contains("steps_sweep/pik_30")) << table.toStdString();
  EXPECT_EQ(panel.reportView()->chartSeriesCount(), 2 * (2 + 6));
  EXPECT_FALSE(panel.reportView()->table3Text().isEmpty());
  const QByteArray dir = qgetenv("REACHLAB_SCREENSHOT_DIR");
  if (!dir.isEmpty()) panel.grab().save(QDir(QString::fromUtf8(dir)).filePath("reanalysis_comparison.png"));
  // Exports.
  const QString csv = QDir::temp().filePath("reachlab_reanalysis_panel_test.csv");
  ASSERT_TRUE(panel.reportView()->exportCsv(csv)) << panel.reportView()->messageText().toStdString();
  QFile csv_file(csv);
  ASSERT_TRUE(csv_file.open(QIODevice::ReadOnly));
  EXPECT_TRUE(csv_file.readAll().contains("steps_sweep/pik_5"));
  EXPECT_FALSE(panel.reportView()->exportJson("/nonexistent-dir/report.json"));
  EXPECT_TRUE(panel.reportView()->messageText().contains("/nonexistent-dir/report.json"));

  // A second run with the same name is refused unless replacing.
  EXPECT_FALSE(panel.start());
  EXPECT_TRUE(panel.messageText().contains("exists already")) << panel.messageText().toStdString();

  // The player reopened the file: it lists the analysis, kept its frame, shows its postures.
  ASSERT_TRUE(player.isOpen());
  EXPECT_EQ(player.currentFrame(), 100);
  EXPECT_TRUE(player.analyses().contains("steps_sweep"));
  ASSERT_TRUE(player.showAnalysis("steps_sweep")) << player.statusText().toStdString();
  player.seek(100);
  const sessions::Analysis stored = player.reader()->readAnalysis("steps_sweep");
  ASSERT_EQ(stored.tracks.front().solver, ik::SolverKind::Analytic);
  const ik::Posture& shown = player.shownPosture(ik::SolverKind::Analytic);
  ASSERT_TRUE(shown.valid);
  EXPECT_LT((shown.p_W[ik::index(ik::Joint::WristLeft)] -
             stored.tracks.front().postures[100].p_W[ik::index(ik::Joint::WristLeft)])
                .norm(),
            1e-12);
  EXPECT_TRUE(player.statusText().contains("steps_sweep")) << player.statusText().toStdString();
}

// Vision reanalysis from the panel (as `reachlab-cli reanalyze S --vision`): the stored stereo
// frames go through vision and the solvers again, with progress, into a new analysis that
// carries the per-frame vision outputs.
TEST(ReanalysisPanel, RerunsVisionOnTheStoredFramesWithProgress) {
  applyDarkTheme(*qApp);
  const QString path = QDir::temp().filePath("reachlab_reanalysis_vision_panel_test.h5");
  QFile::remove(path);
  constexpr int kFrames = 45;
  ASSERT_NO_FATAL_FAILURE(recordSession(path, kFrames, sessions::ImageStorage::Png));
  ReanalysisPanel panel;
  panel.resize(1500, 900);
  panel.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&panel));
  ASSERT_TRUE(panel.setSession(path)) << panel.messageText().toStdString();
  ASSERT_TRUE(panel.visionBox()->isEnabled());
  EXPECT_TRUE(panel.sessionText().contains("0 stored analyses")) << panel.sessionText().toStdString();
  sessions::ReanalysisOptions options = panel.options();
  EXPECT_FALSE(options.vision);
  options.name = "vision_rerun";
  options.analytic = true;
  options.pik_steps = {5, 10};
  options.vision = true;
  panel.setOptions(options);
  EXPECT_TRUE(panel.visionBox()->isChecked());
  ASSERT_TRUE(panel.options().vision);
  ASSERT_TRUE(panel.start()) << panel.messageText().toStdString();
  EXPECT_TRUE(panel.progressDialog()->labelText().contains("vision"))
      << panel.progressDialog()->labelText().toStdString();
  int highest = 0;
  bool shot = false;
  while (panel.running()) {
    highest = std::max(highest, panel.progressDialog()->value());
    if (!shot && highest > 0 && panel.progressDialog()->isVisible()) {
      saveProgressScreenshot(panel, "reanalysis_vision_progress.png");
      shot = true;
    }
    QTest::qWait(10);
  }
  EXPECT_GT(highest, 0) << "progress was reported while vision ran";
  EXPECT_TRUE(panel.messageText().contains("stored")) << panel.messageText().toStdString();
  EXPECT_TRUE(panel.messageText().contains("vision + IK")) << panel.messageText().toStdString();
  EXPECT_TRUE(panel.sessionText().contains("1 stored analyses")) << panel.sessionText().toStdString();
  sessions::SessionReader reader(path.toStdString());
  ASSERT_EQ(reader.analysisNames(), std::vector<std::string>{"vision_rerun"});
  const sessions::Analysis a = reader.readAnalysis("vision_rerun");
  ASSERT_TRUE(a.frames.has_value()) << "a vision reanalysis stores its per-frame vision outputs";
  EXPECT_EQ(a.frames->goals.size(), static_cast<std::size_t>(kFrames));
  ASSERT_EQ(a.tracks.size(), 3u);
  EXPECT_EQ(a.tracks[0].name, "analytic");
  std::size_t with_wrists = 0;
  for (const auto& g : a.frames->goals) with_wrists += g.wrist_left_W && g.wrist_right_W ? 1 : 0;
  EXPECT_GT(with_wrists, static_cast<std::size_t>(kFrames) / 2) << "vision found the hands again";
  const QByteArray dir = qgetenv("REACHLAB_SCREENSHOT_DIR");
  if (!dir.isEmpty()) {
    QTest::qWait(300);  // the rebuilt report's layout and its new chart view settle first
    panel.grab().save(QDir(QString::fromUtf8(dir)).filePath("reanalysis_vision.png"));
  }
}

// A stored analysis that cannot be read is said when the session opens (as `report` warns on
// stderr), not only when it is picked: it opened with no word about it.
TEST(SessionPlayer, SaysOnOpeningWhichStoredAnalysisIsDamaged) {
  const QString path = QDir::temp().filePath("reachlab_damaged_analysis_test.h5");
  QFile::remove(path);
  ASSERT_NO_FATAL_FAILURE(writeGoalsSession(path, 30));
  sessions::ReanalysisOptions options;
  options.name = "swept";
  options.analytic = true;
  options.pik_steps = {5};
  sessions::reanalyze(path.toStdString(), options);
  {
    SessionPlayer intact;
    ASSERT_TRUE(intact.open(path)) << intact.statusText().toStdString();
    EXPECT_FALSE(intact.statusText().contains("is damaged")) << intact.statusText().toStdString();
  }
  const std::string cut =
      "/usr/bin/python3 -c \"import h5py,sys; f=h5py.File(sys.argv[1],'r+'); "
      "del f['analyses/swept/analytic/p_W']; f.close()\" '" +
      path.toStdString() + "'";
  ASSERT_EQ(std::system(cut.c_str()), 0) << cut;
  SessionPlayer player;
  ASSERT_TRUE(player.open(path)) << player.statusText().toStdString();
  EXPECT_TRUE(player.statusText().contains("Analysis 'swept' is damaged"))
      << player.statusText().toStdString();
  EXPECT_TRUE(player.statusText().contains("analytic/p_W")) << player.statusText().toStdString();
  ASSERT_EQ(player.warnings().size(), 1) << player.warnings().join("; ").toStdString();
  EXPECT_TRUE(player.warnings().front().contains("swept")) << player.warnings().front().toStdString();
  EXPECT_FALSE(player.showAnalysis("swept"));
}

}  // namespace
}  // namespace reachlab::widgets
