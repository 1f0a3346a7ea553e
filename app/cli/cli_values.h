// Parsers of option values several reachlab-cli commands share (image sizes, settings files, the
// simulated operator's calibration clicks), so every command accepts and rejects them alike.
#pragma once

#include <CLI/CLI.hpp>
#include <array>
#include <opencv2/core.hpp>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "cli/command.h"
#include "reachlab/ik/enum_names.h"
#include "reachlab/pipeline/io/input_file.h"
#include "reachlab/pipeline/performer/simulated_operator.h"

namespace reachlab::cli {

// An option's allowed words, from the enum's table of names (ik/enum_names.h).
template <std::size_t N>
CLI::IsMember namesOf(const std::array<const char*, N>& names) {
  return CLI::IsMember(std::vector<std::string>(names.begin(), names.end()));
}
// The value an option checked with namesOf(names) names.
template <typename Enum, std::size_t N>
Enum valueNamed(const std::string& name, const std::array<const char*, N>& names) {
  const std::optional<Enum> value = ik::enumNamed<Enum>(name, names);
  if (!value) throw CLI::ValidationError(name + " is not one of the allowed names");
  return *value;
}

// "WxH" such as 640x480; throws CLI::ValidationError (exit 2) naming `option` otherwise.
inline cv::Size parseResolution(const std::string& text, const std::string& option = "--resolution") {
  int w = 0, h = 0;
  char x = 0;
  std::istringstream in(text);
  if (!(in >> w >> x >> h) || (x != 'x' && x != 'X') || w < 64 || h < 48 || w > 4096 || h > 4096 || !in.eof())
    throw CLI::ValidationError(option, "expected WxH such as 640x480 or 320x240, got '" + text + "'");
  return {w, h};
}

// A light step "SECONDS:GAIN" (e.g. 4:0.7, 30 % darker from 4 s on); throws CLI::ValidationError
// (exit 2) naming `option` otherwise.
struct LightStep {
  double seconds = 0.0;
  double gain = 1.0;
};
inline LightStep parseLightStep(const std::string& text, const std::string& option = "--light-step") {
  LightStep step;
  char colon = 0;
  std::istringstream in(text);
  if (!(in >> step.seconds >> colon >> step.gain) || colon != ':' || !in.eof() || !(step.seconds >= 0.0) ||
      !(step.gain > 0.0 && step.gain <= 4.0))
    throw CLI::ValidationError(option,
                               "expected SECONDS:GAIN such as 4:0.7 (gain in (0, 4]), got '" + text + "'");
  return step;
}

// --calibration-frame and --click-noise of the commands that calibrate on a synthetic clip
// (the seed is the command's --seed).
inline void addCalibrationOptions(CLI::App& cmd, pipeline::OperatorOptions& o) {
  cmd.add_option("--calibration-frame", o.frame,
                 "Frame of the clip the simulated operator clicks the skeleton on (the person's own stance)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd.add_option("--click-noise", o.click_noise_px,
                 "Pixel error (sigma per axis) of each calibration click, 0 = exact clicks; default: what a "
                 "careful click in the GUI's skeleton step gives (1.36 px at 640x480, scaled with the image "
                 "width)")
      ->check(CLI::Range(0.0, 20.0));
  cmd.add_flag("--clicked-lengths", o.clicked_lengths,
               "Diagnosis: the skeleton's segment lengths straight from the clicked points (no click-noise "
               "model, anthropometric prior or left/right pooling)");
  cmd.add_option_function<double>(
         "--typed-height", [&o](double sd_mm) { o.typed_height_sd_m = sd_mm / 1000.0; },
         "The operator types the subject's measured stature into the skeleton step: the performer's true "
         "height with a Gaussian error of this SD, mm (0 = exact; drawn from --seed). Default: none typed, "
         "the height comes from the head click")
      ->check(CLI::Range(0.0, 100.0));
  cmd.add_flag(
      "--calibration-posture", o.on_calibration_posture,
      "Click the skeleton on the performer standing symmetric with straight arms before the clip (the "
      "paper's calibration protocol) instead of on --calibration-frame");
}

// The text of a `--settings` file: a regular file of at most 1 MiB (InputError otherwise, so a
// directory or FIFO is refused instead of read forever).
inline std::string settingsFileText(const std::string& path) {
  try {
    return pipeline::readInputFile(path, std::uint64_t{1} << 20);
  } catch (const std::runtime_error& e) {
    throw InputError(std::string("--settings ") + e.what());
  }
}

}  // namespace reachlab::cli
