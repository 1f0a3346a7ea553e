// reachlab: the workstation. Plain `reachlab` starts the synthetic performer's
// imaginary-box demo; `--demo M --frames N --screenshot out.png` runs N frames, writes a PNG
// of the main window and quits; `--headless` runs the same pipeline without any window and
// prints its rate (the baseline the GUI's rate is compared with).
#include <QVTKOpenGLNativeWidget.h>

#include <CLI/CLI.hpp>
#include <QApplication>
#include <QSurfaceFormat>
#include <QTimer>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "gui/main_window.h"
#include "gui/metatypes.h"
#include "gui/pipeline_factory.h"
#include "reachlab/pipeline/scene_file.h"
#include "reachlab/widgets/calibration_flow.h"
#include "reachlab/widgets/obstacle_panel.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/session_player.h"

namespace {

using namespace reachlab;

struct Arguments {
  std::string demo = "imaginary-box";
  std::string bvh;
  std::int64_t frames = 0;
  std::string screenshot;
  int quit_after_ms = 0;
  bool no_realtime = false;
  bool headless = false;
  bool side_by_side = false;
  bool truth = false;
  bool no_settings = false;
  double max_display_fps = 30.0;
  std::string open_session;  // with --screenshot: grab the session window instead
  int seek = 0;
  bool calibrate = false;                    // with --screenshot: grab the calibration window instead
  std::string scene;                         // built-in scene name or scene file
  std::vector<std::vector<double>> boxes;    // x y z sx sy sz
  std::vector<std::vector<double>> targets;  // x y z
};

widgets::SourceRequest requestOf(const Arguments& args) {
  widgets::SourceRequest request;
  request.kind = args.bvh.empty() ? widgets::SourceKind::Synthetic : widgets::SourceKind::Bvh;
  request.motion = args.demo;
  request.path_a = args.bvh;
  request.loop = true;
  // A screenshot run and a rate measurement process frames as fast as the pipeline can.
  request.real_time = !(args.no_realtime || !args.screenshot.empty());
  return request;
}

// --scene, then every --box and --target added to it. Throws pipeline::SceneError.
ik::Scene sceneOf(const Arguments& args) {
  ik::Scene scene = args.scene.empty() ? ik::Scene{} : pipeline::loadScene(args.scene);
  for (const auto& b : args.boxes) {
    ik::Obstacle o;
    o.name = widgets::ObstaclePanel::uniqueObstacleName(scene,
                                                        "box " + std::to_string(scene.obstacles.size() + 1));
    o.position_W = Eigen::Vector3d(b[0], b[1], b[2]);
    o.size = Eigen::Vector3d(b[3], b[4], b[5]);
    scene.obstacles.push_back(o);
  }
  for (const auto& t : args.targets)
    scene.targets.push_back({widgets::ObstaclePanel::uniqueTargetName(
                                 scene, "target " + std::to_string(scene.targets.size() + 1)),
                             Eigen::Vector3d(t[0], t[1], t[2]), 0.03});
  return scene;
}

// The same pipeline as the window's, with no window at all: the headless rate baseline.
int runHeadless(const Arguments& args) {
  if (args.frames <= 0) {
    std::cerr << "--headless needs --frames N (N > 0)\n";
    return 2;
  }
  ik::Scene scene;
  try {
    scene = sceneOf(args);
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 3;
  }
  app::OpenedPipeline opened;
  try {
    opened = app::openPipeline(requestOf(args), std::nullopt, scene);
  } catch (const std::exception& e) {
    std::cerr << "cannot open the source: " << e.what() << '\n';
    return 1;
  }
  pipeline::Runner runner(std::move(opened.source), std::move(opened.processor),
                          app::runnerOptionsFor(requestOf(args), args.frames));
  using Clock = std::chrono::steady_clock;
  std::int64_t published = 0;
  Clock::time_point first, last;
  runner.setFrameSink([&](const pipeline::Runner::ResultPtr&) {
    last = Clock::now();
    if (published++ == 0) first = last;
  });
  runner.start();
  runner.waitUntilNotRunning(3600.0);
  runner.stop();
  const double span_s = std::chrono::duration<double>(last - first).count();
  const double rate = published > 1 && span_s > 0 ? (published - 1) / span_s : 0.0;
  std::printf("headless: %lld frames, %.1f frames/s (%s)\n", static_cast<long long>(published), rate,
              runner.stats().last_message.c_str());
  return published == args.frames ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"ReachLab workstation"};
  Arguments args;
  cli.set_version_flag("--version", std::string("reachlab ") + REACHLAB_VERSION);
  cli.add_option("--demo", args.demo, "Built-in motion of the synthetic performer (default imaginary-box)");
  cli.add_option("--bvh", args.bvh, "Drive the synthetic performer with this BVH file instead");
  cli.add_option("--frames", args.frames, "Process this many frames, then stop (0: run until closed)");
  cli.add_option("--screenshot", args.screenshot,
                 "After the frames, write a PNG of the main window and quit");
  cli.add_option("--quit-after-ms", args.quit_after_ms, "Quit after this many milliseconds (0: stay open)");
  cli.add_flag("--no-realtime", args.no_realtime,
               "Process frames as fast as possible instead of at the clip's rate");
  cli.add_flag("--headless", args.headless, "No window: run the pipeline for --frames N and print the rate");
  cli.add_flag("--side-by-side", args.side_by_side,
               "Start with the two solvers in two synchronised 3D views");
  cli.add_flag("--truth", args.truth, "Show the ground-truth skeleton (synthetic performer)");
  cli.add_flag("--no-settings", args.no_settings,
               "Neither read nor write remembered window and settings state");
  cli.add_option("--max-display-fps", args.max_display_fps, "Upper bound of the display rate (0: unbounded)");
  cli.add_option(
      "--scene", args.scene,
      "Obstacles and targets: a built-in scene (behind-cube, side-box, workbench) or a scene file");
  cli.add_option("--box", args.boxes, "Add a box obstacle: X,Y,Z,SX,SY,SZ (centre and edge lengths, metres)")
      ->delimiter(',')
      ->expected(6);
  cli.add_option("--target", args.targets, "Add a product target: X,Y,Z (metres)")
      ->delimiter(',')
      ->expected(3);
  cli.add_option("--open-session", args.open_session, "Open this session file in the player (Session menu)");
  cli.add_option("--seek", args.seek, "With --open-session: show this frame of the recording");
  cli.add_flag("--calibrate", args.calibrate,
               "Open the calibration flow on the current frame (Pipeline menu)");
  CLI11_PARSE(cli, argc, argv);

  if (args.headless) return runHeadless(args);
  if (!args.screenshot.empty() && args.frames <= 0) args.frames = 60;  // a screenshot run always ends

  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication application(argc, argv);
  QApplication::setOrganizationName("ReachLab");
  QApplication::setApplicationName("workstation");
  widgets::applyDarkTheme(application);
  app::registerMetatypes();

  app::MainWindowOptions options;
  options.use_settings = !args.no_settings && args.screenshot.empty();
  options.max_display_fps = args.max_display_fps;
  app::MainWindow window(options);
  if (args.side_by_side || args.truth) {
    widgets::ViewOptions view = window.controlPanel().viewOptions();
    view.side_by_side = view.side_by_side || args.side_by_side;
    view.truth_3d = view.truth_3d || args.truth;
    view.overlay.truth = view.overlay.truth || args.truth;
    window.controlPanel().setViewOptions(view);
    window.setViewOptions(view);
  }
  // A bad --scene is shown in the window (and on stderr); the demo runs without obstacles.
  bool scene_ok = true;
  QString scene_error;
  try {
    window.setScene(sceneOf(args));
  } catch (const std::exception& e) {
    scene_ok = false;
    scene_error = QString::fromStdString(e.what());
    std::cerr << e.what() << '\n';
  }
  window.show();
  const bool opened = window.openSource(requestOf(args), args.frames) && scene_ok;
  if (!scene_ok) window.showError("Cannot load the scene:", scene_error);
  using Clock = std::chrono::steady_clock;
  const Clock::time_point started = Clock::now();

  if (!args.screenshot.empty()) {
    // Wait until the frames are processed (or the source failed), then grab the window.
    auto* poll = new QTimer(&window);
    QObject::connect(poll, &QTimer::timeout, &window, [&, poll] {
      const auto state = window.controller().stats().state;
      const bool done = !opened || state == pipeline::RunnerState::Finished ||
                        state == pipeline::RunnerState::Failed || state == pipeline::RunnerState::Stopped;
      if (!done) return;
      poll->stop();
      window.controller().flush();
      window.pullReachCloud();  // the last reach samples, before the picture
      const double elapsed_s = std::chrono::duration<double>(Clock::now() - started).count();
      std::printf("with GUI: %lld frames, %.1f frames/s, %lld shown, %lld dropped, %.2f s\n",
                  static_cast<long long>(window.controller().framesPublished()),
                  window.controller().publishedRate(),
                  static_cast<long long>(window.controller().framesShown()),
                  static_cast<long long>(window.controller().framesDropped()), elapsed_s);
      // The session or calibration window instead of the main one, when asked for.
      QWidget* target = &window;
      bool shown = true;
      if (!args.open_session.empty()) {
        shown = window.openSession(QString::fromStdString(args.open_session));
        window.sessionPlayer().seek(args.seek);
        target = &window.sessionWindow();
      } else if (args.calibrate) {
        window.showCalibration();
        window.calibrationFlow().showStep(widgets::CalibrationStepId::Skeleton);
        target = &window.calibrationWindow();
      }
      QTimer::singleShot(300, &window, [&, target, shown] {
        const bool ok = shown && target->grab().save(QString::fromStdString(args.screenshot));
        std::cerr << (ok ? "wrote " : "could not write ") << args.screenshot << '\n';
        application.exit(ok && opened ? 0 : 1);
      });
    });
    poll->start(50);
  } else if (args.quit_after_ms > 0) {
    QTimer::singleShot(args.quit_after_ms, &window, &QWidget::close);
  }
  return application.exec();
}
