#include "gui/startup.h"

#include <QVTKOpenGLNativeWidget.h>

#include <CLI/CLI.hpp>
#include <QApplication>
#include <QSurfaceFormat>
#include <QTimer>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "gui/ergonomics_startup.h"
#include "gui/main_window.h"
#include "gui/metatypes.h"
#include "gui/rate_meter.h"
#include "gui/rate_report.h"
#include "gui/session_window.h"
#include "gui/window_settings.h"
#include "reachlab/ik/enum_names.h"
#include "reachlab/pipeline/performer/bvh.h"
#include "reachlab/pipeline/scene/scene_file.h"
#include "reachlab/widgets/calibration_flow.h"
#include "reachlab/widgets/error_banner.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/session_player.h"

namespace reachlab::app {
namespace {

void addOptions(CLI::App& cli, StartupOptions& o) {
  cli.add_option("--demo", o.demo, "Built-in motion of the synthetic performer (default imaginary-box)");
  cli.add_option("--bvh", o.bvh, "Drive the synthetic performer with this BVH file instead");
  cli.add_option(
         "--room", o.room,
         "The synthetic performer in an ordinary room (0 office, 1 workshop, 2 lab) instead of the green "
         "studio: the clip starts with a second of the empty room, captured as the empty scene")
      ->check(CLI::Range(0, 2));
  // Checked by the map reader (exit 3 naming the file: missing, a directory, malformed), as the
  // CLI's, not by CLI11's ExistingFile (exit 105 for a directory).
  cli.add_option("--skeleton-map", o.skeleton_map,
                 "With --bvh: the BVH joint mapping file for non-CMU skeletons (default: NAME.map or "
                 "skeleton.map beside the file, else CMU names)");
  cli.add_option("--calibration-frame", o.calibration.frame,
                 "Synthetic performer: the frame of the clip the skeleton is clicked on")
      ->check(CLI::NonNegativeNumber);
  cli.add_option("--click-noise", o.calibration.click_noise_px,
                 "Synthetic performer: pixel error of each calibration click (0 = exact; default: a careful "
                 "click in the skeleton step, 1.36 px at 640x480)")
      ->check(CLI::Range(0.0, 20.0));
  cli.add_option("--seed", o.calibration.seed, "Synthetic performer: seed of the calibration clicks");
  cli.add_option("--frames", o.frames, "Process this many frames, then stop (0: run until closed)");
  cli.add_option("--screenshot", o.screenshot, "After the frames, write a PNG of the main window and quit");
  cli.add_option("--quit-after-ms", o.quit_after_ms, "Quit after this many milliseconds (0: stay open)");
  cli.add_flag("--no-realtime", o.no_realtime,
               "Process frames as fast as possible instead of at the clip's rate");
  cli.add_flag("--headless", o.headless, "No window: run the pipeline for --frames N and print the rate");
  cli.add_flag("--side-by-side", o.side_by_side, "Start with the two solvers in two synchronised 3D views");
  cli.add_flag("--truth", o.truth, "Show the ground-truth skeleton (synthetic performer)");
  cli.add_option(
         "--pik-body", o.pik_body,
         "Body of the numeric IK (the solver panel's PIK body): pelvis (the default, on legs: knee "
         "bends, weight shifts, steps, bows from the hips) or virtual_foot (the paper's rigid lower body)")
      ->check(
          CLI::IsMember(std::vector<std::string>(ik::kBodyLayoutNames.begin(), ik::kBodyLayoutNames.end())));
  cli.add_flag("--no-settings", o.no_settings, "Neither read nor write remembered window and settings state");
  cli.add_option("--max-display-fps", o.max_display_fps, "Upper bound of the display rate (0: unbounded)");
  cli.add_option(
      "--scene", o.scene,
      "Obstacles and targets: a built-in scene (behind-cube, side-box, workbench) or a scene file");
  cli.add_option("--box", o.boxes, "Add a box obstacle: X,Y,Z,SX,SY,SZ (centre and edge lengths, metres)")
      ->delimiter(',')
      ->expected(6);
  cli.add_option("--target", o.targets, "Add a product target: X,Y,Z (metres)")->delimiter(',')->expected(3);
  cli.add_option("--open-session", o.open_session, "Open this session file in the player (Session menu)");
  cli.add_option("--seek", o.seek, "With --open-session: show this frame of the recording");
  cli.add_flag("--calibrate", o.calibrate, "Open the calibration flow on the current frame (Pipeline menu)");
  cli.add_flag("--report-rate", o.report_rate,
               "Measure the pipeline rate on --frames N of the clip without and with the window, "
               "alternately for --rounds rounds, print both and quit");
  cli.add_option("--rounds", o.rounds, "With --report-rate: headless/GUI pairs to run (default 3)")
      ->check(CLI::PositiveNumber);
  addErgonomicsOptions(cli, o);
}

// Applies --pik-body over what the window remembered, before the source opens with the panel's
// tuning.
void applySolverOptions(MainWindow& window, const StartupOptions& o) {
  if (o.pik_body.empty()) return;
  widgets::SolverTuning tuning = window.controlPanel().tuning();
  // CLI11 has checked the name against the same table.
  tuning.pik_body = ik::enumNamed<ik::BodyLayout>(o.pik_body, ik::kBodyLayoutNames).value_or(tuning.pik_body);
  window.controlPanel().setTuning(tuning);
}

// Applies --side-by-side and --truth over what the window remembered.
void applyViewOptions(MainWindow& window, const StartupOptions& o) {
  if (!o.side_by_side && !o.truth) return;
  widgets::ViewOptions view = window.controlPanel().viewOptions();
  view.side_by_side = view.side_by_side || o.side_by_side;
  view.truth_3d = view.truth_3d || o.truth;
  view.overlay.truth = view.overlay.truth || o.truth;
  window.controlPanel().setViewOptions(view);
  window.setViewOptions(view);
}

// --open-session: the session window with the file, at --seek. False (the reason printed and
// shown in the window) when the file cannot be opened.
bool openSessionAsked(MainWindow& window, const StartupOptions& o) {
  if (!window.openSession(QString::fromStdString(o.open_session))) {
    std::cerr << "reachlab: cannot open the session " << o.open_session << ": "
              << window.sessionWindowPanel().errorText().toStdString() << '\n';
    return false;
  }
  // What the window warns about (a damaged analysis, a recording cut short), the terminal too.
  for (const QString& warning : window.sessionPlayer().warnings())
    std::cerr << "reachlab: warning: " << warning.toStdString() << '\n';
  window.sessionPlayer().seek(o.seek);
  return true;
}

// --calibrate: the calibration window at its skeleton step, on the frame on screen.
void openCalibrationAsked(MainWindow& window) {
  window.showCalibration();
  window.calibrationFlow().showStep(widgets::CalibrationStepId::Skeleton);
}

// --screenshot: waits until the frames are processed (or the source failed), then grabs the
// main window, the session window (--open-session) or the calibration window (--calibrate).
void screenshotWhenDone(MainWindow& window, const StartupOptions& o, bool opened) {
  using Clock = std::chrono::steady_clock;
  const Clock::time_point started = Clock::now();
  auto* poll = new QTimer(&window);
  QObject::connect(poll, &QTimer::timeout, &window, [&window, &o, opened, poll, started] {
    const auto state = window.controller().stats().state;
    const bool done = !opened || state == pipeline::RunnerState::Finished ||
                      state == pipeline::RunnerState::Failed || state == pipeline::RunnerState::Stopped;
    if (!done) return;
    poll->stop();
    window.controller().flush();
    window.drainResults();  // the last reach samples, before the picture
    const PipelineController& c = window.controller();
    const double elapsed_s = std::chrono::duration<double>(Clock::now() - started).count();
    std::printf(
        "with GUI: %lld frames, %.1f frames/s, %lld shown, %lld not shown (display throttled), %.2f s\n",
        static_cast<long long>(c.framesPublished()), c.publishedRate(),
        static_cast<long long>(c.framesShown()), static_cast<long long>(c.framesDropped()), elapsed_s);
    QWidget* target = &window;
    bool steps_ok = true;  // the ergonomics steps asked for (gui/ergonomics_startup.h) succeeded
    if (!o.open_session.empty()) {
      if (!openSessionAsked(window, o)) {
        QApplication::exit(3);  // the file is the problem; its message is printed
        return;
      }
      target = runErgonomicsSteps(window, o, true, steps_ok);
    } else if (!o.predict.empty()) {
      target = runErgonomicsSteps(window, o, false, steps_ok);
    } else if (o.calibrate) {
      openCalibrationAsked(window);
      target = &window.calibrationWindow();
    }
    QTimer::singleShot(300, &window, [&o, target, opened, steps_ok] {
      const bool ok = target->grab().save(QString::fromStdString(o.screenshot));
      if (ok)
        std::cerr << "wrote " << o.screenshot << '\n';
      else
        std::cerr << "reachlab: could not write the screenshot " << o.screenshot << '\n';
      // 3: the source or the scene (a file, a motion name) could not be opened, as --headless
      // and --open-session say; 1: it ran, but the picture or an ergonomics step failed.
      QApplication::exit(!opened ? 3 : ok && steps_ok ? 0 : 1);
    });
  });
  poll->start(50);
}

}  // namespace

int parseStartupOptions(int argc, char** argv, StartupOptions& options) {
  CLI::App cli{"ReachLab workstation"};
  cli.set_version_flag("--version", std::string("reachlab ") + REACHLAB_VERSION);
  addOptions(cli, options);
  try {
    cli.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return cli.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return cli.exit(e);
  } catch (const CLI::ParseError& e) {
    // The message as CLI11 words it, the status as the header and reachlab-cli say: 2 is bad usage
    // (CLI11's own codes, 105 for a value outside its set, meant nothing to a script).
    cli.exit(e);
    return 2;
  }
  options.source_given = cli.count("--demo") > 0 || cli.count("--bvh") > 0;
  options.scene_given = cli.count("--scene") > 0 || cli.count("--box") > 0 || cli.count("--target") > 0;
  if (options.report_rate && options.frames <= 0) {
    std::cerr << "--report-rate needs --frames N (N > 0)\n";
    return 2;
  }
  return -1;
}

widgets::SourceRequest sourceRequestOf(const StartupOptions& o) {
  widgets::SourceRequest request;
  request.kind = o.bvh.empty() ? widgets::SourceKind::Synthetic : widgets::SourceKind::Bvh;
  request.motion = o.demo;
  request.room_style = o.room;
  request.path_a = o.bvh;
  request.skeleton_map = o.skeleton_map;
  request.calibration = o.calibration;
  request.loop = true;
  // A screenshot run and a rate measurement process frames as fast as the pipeline can.
  request.real_time = !(o.no_realtime || !o.screenshot.empty());
  return request;
}

ik::Scene sceneOf(const StartupOptions& o) {
  ik::Scene scene = o.scene.empty() ? ik::Scene{} : pipeline::loadSceneForEditing(o.scene);
  for (const auto& b : o.boxes) {
    ik::Obstacle box;
    box.name = pipeline::uniqueObstacleName(scene, "box " + std::to_string(scene.obstacles.size() + 1));
    box.position_W = Eigen::Vector3d(b[0], b[1], b[2]);
    box.size = Eigen::Vector3d(b[3], b[4], b[5]);
    scene.obstacles.push_back(box);
  }
  for (const auto& t : o.targets)
    scene.targets.push_back(
        {pipeline::uniqueTargetName(scene, "target " + std::to_string(scene.targets.size() + 1)),
         Eigen::Vector3d(t[0], t[1], t[2]), 0.03});
  return scene;
}

int runHeadlessStartup(const StartupOptions& o) {
  if (o.frames <= 0) {
    std::cerr << "--headless needs --frames N (N > 0)\n";
    return 2;
  }
  ik::Scene scene;
  try {
    scene = sceneOf(o);
  } catch (const std::exception& e) {
    std::cerr << e.what() << '\n';
    return 3;
  }
  HeadlessRun run;
  try {
    run = runHeadless(sourceRequestOf(o), scene, o.frames);
  } catch (const std::invalid_argument& e) {  // an unknown motion
    std::cerr << "reachlab: cannot open the source: " << e.what() << '\n';
    return 3;
  } catch (const pipeline::BvhError& e) {
    std::cerr << "reachlab: cannot open the source: " << e.what() << '\n';
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "reachlab: cannot open the source: " << e.what() << '\n';
    return 1;
  }
  std::printf("headless: %lld frames, %.1f frames/s, worker %.2f ms CPU/frame (%s)\n",
              static_cast<long long>(run.frames), run.fps, run.cpu_ms_per_frame, run.message.c_str());
  return run.frames == o.frames ? 0 : 1;
}

void openRequestedWindows(MainWindow& window, const StartupOptions& o, bool source_opened) {
  if (!o.open_session.empty() && openSessionAsked(window, o)) startSessionErgonomics(window, o);
  if (!o.calibrate) return;
  if (!source_opened) {
    openCalibrationAsked(window);  // it says there is no frame yet
    return;
  }
  // On the first frame shown, so the skeleton step has a frame to click on.
  auto once = std::make_shared<QMetaObject::Connection>();
  *once = QObject::connect(&window, &MainWindow::frameShown, &window, [&window, once] {
    QObject::disconnect(*once);
    openCalibrationAsked(window);
  });
}

int runWindowStartup(const StartupOptions& options) {
  StartupOptions o = options;
  if (!o.screenshot.empty() && o.frames <= 0) o.frames = 60;  // a screenshot run always ends
  MainWindowOptions window_options;
  window_options.use_settings = !o.no_settings && o.screenshot.empty() && !o.report_rate;
  window_options.max_display_fps = o.max_display_fps;
  MainWindow window(window_options);
  applyViewOptions(window, o);
  applySolverOptions(window, o);
  // A bad --scene is shown in the window (and on stderr); the demo runs without obstacles.
  const RememberedState& last = window.remembered();
  QString scene_error;
  if (!o.scene_given && !last.scene.isEmpty()) {
    if (!window.loadScene(last.scene))
      scene_error = "the last scene " + last.scene + " cannot be loaded again";
  } else {
    try {
      window.setScene(sceneOf(o));
      if (!o.scene.empty()) window.rememberScene(QString::fromStdString(o.scene));
    } catch (const std::exception& e) {
      scene_error = QString::fromStdString(e.what());
      std::cerr << e.what() << '\n';
    }
  }
  const bool scene_ok = scene_error.isEmpty() || !o.scene_given;
  window.show();
  if (o.report_rate) {
    if (!scene_ok) return 3;
    int status = 0;
    QTimer::singleShot(0, &window, [&] {
      status = reportRate(window, {sourceRequestOf(o), o.demo, o.frames, o.rounds});
      QApplication::exit(status);
    });
    QApplication::exec();
    return status;
  }
  const widgets::SourceRequest request =
      !o.source_given && last.source && o.screenshot.empty() ? *last.source : sourceRequestOf(o);
  const bool source_ok = window.openSource(request, o.frames);
  // The window says why; so does the terminal it was started from.
  if (!source_ok) std::cerr << "reachlab: " << window.errorBanner().text().toStdString() << '\n';
  if (!scene_error.isEmpty()) window.showError("Cannot load the scene:", scene_error);
  const bool opened = source_ok && scene_ok;
  if (!o.screenshot.empty()) {
    screenshotWhenDone(window, o, opened);
    return QApplication::exec();
  }
  openRequestedWindows(window, o, source_ok);
  if (o.quit_after_ms > 0) QTimer::singleShot(o.quit_after_ms, &window, &QWidget::close);
  return QApplication::exec();
}

}  // namespace reachlab::app
