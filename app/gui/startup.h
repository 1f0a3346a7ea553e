// `reachlab`'s command line and what it does at start: which source and scene to open, what
// to show, and the one-shot runs (a screenshot, the headless rate, the rate report).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "reachlab/ik/scene.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/widgets/control_panel.h"

namespace reachlab::app {

class MainWindow;

struct StartupOptions {
  std::string demo = "imaginary-box";
  std::string bvh;
  int room = -1;  // the synthetic performer in a textured room of this style (-1: the green studio)
  std::string skeleton_map;               // with --bvh: the joint mapping (empty: beside the file, or CMU)
  pipeline::OperatorOptions calibration;  // synthetic sources: the skeleton clicked on a frame of the clip
  std::int64_t frames = 0;
  std::string screenshot;
  int quit_after_ms = 0;
  bool no_realtime = false;
  bool headless = false;
  bool side_by_side = false;
  bool truth = false;
  std::string pik_body;  // the numeric IK's body (virtual_foot, pelvis); empty: as remembered
  bool no_settings = false;
  double max_display_fps = 30.0;
  std::string open_session;  // with --screenshot: grab the session window instead
  int seek = 0;
  bool calibrate = false;    // with --screenshot: grab the calibration window instead
  bool report_rate = false;  // headless vs GUI rate, alternately, then quit
  int rounds = 3;
  std::string scene;                         // built-in scene name or scene file
  std::vector<std::vector<double>> boxes;    // x y z sx sy sz
  std::vector<std::vector<double>> targets;  // x y z
  // Ergonomics (gui/ergonomics_startup.h), run before the screenshot.
  std::vector<std::string> ergonomics;  // with --open-session: evaluate the session for these bodies
  std::string predict;                  // live: predict the targets and the envelope of this body
  int envelope = -1;                    // the envelope's points per axis (-1: the panel's default)
  std::string envelope_style = "surface";
  std::string session_tab;  // with --open-session: playback, reanalysis or ergonomics
  // Set by parsing: the command line named a source (--demo, --bvh) or a scene (--scene, --box,
  // --target). Without, an interactive run reopens the ones remembered from the last run.
  bool source_given = false;
  bool scene_given = false;
};

// Parses the command line into `options`. Returns -1 to go on, else the exit status (0 after
// --help or --version, 2 for bad usage, with the message printed).
int parseStartupOptions(int argc, char** argv, StartupOptions& options);

// The source the options ask for (a BVH file or a built-in motion, looping).
widgets::SourceRequest sourceRequestOf(const StartupOptions& options);
// --scene, then every --box and --target added to it. Throws pipeline::SceneError.
ik::Scene sceneOf(const StartupOptions& options);

// --headless: the same pipeline as the window's, with no window at all (the rate baseline).
int runHeadlessStartup(const StartupOptions& options);

// --open-session and --calibrate in an interactive run: the session window with the file (at
// --seek), the calibration window at its skeleton step once the first frame is on screen.
void openRequestedWindows(MainWindow& window, const StartupOptions& options, bool source_opened);

// Builds, shows and runs the window as the options say until the application quits; returns
// the exit status.
int runWindowStartup(const StartupOptions& options);

}  // namespace reachlab::app
