// `reachlab-cli info <session>`: what a session holds and whether it is valid.
#include <nlohmann/json.hpp>

#include <array>
#include <cstdio>
#include <iostream>

#include "cli/command.h"
#include "cli/session_cli.h"

namespace reachlab::cli {
namespace {

// Per effector (head, left hand, right hand): the share of the frames vision ran on in which it
// was measured (tracked, or occluded inside another blob) and lost, from /frames/vision.
struct TrackShares {
  std::size_t frames = 0;  // with vision run
  std::array<double, 3> measured{}, lost{};
};

TrackShares trackShares(const std::vector<sessions::FrameVision>& vision) {
  TrackShares t;
  std::array<std::size_t, 3> measured{}, lost{};
  for (const sessions::FrameVision& v : vision) {
    if (!v.valid) continue;
    ++t.frames;
    for (std::size_t e = 0; e < 3; ++e) {
      measured[e] +=
          v.state[e] == pipeline::TrackState::Tracked || v.state[e] == pipeline::TrackState::Occluded;
      lost[e] += v.state[e] == pipeline::TrackState::Lost;
    }
  }
  for (std::size_t e = 0; e < 3 && t.frames > 0; ++e) {
    t.measured[e] = static_cast<double>(measured[e]) / static_cast<double>(t.frames);
    t.lost[e] = static_cast<double>(lost[e]) / static_cast<double>(t.frames);
  }
  return t;
}

void runInfo(const std::string& path, bool json) {
  const auto reader = openSession(path, false);
  checkAnalyses(*reader, false);  // "valid" covers the analyses too
  const auto& m = reader->metadata();
  const auto& f = reader->frames();
  const auto& rec = reader->recording();
  const double duration = f.size() > 1 ? f.t_s.back() - f.t_s.front() : 0.0;
  const bool truth = !f.truth.empty();
  if (json) {
    nlohmann::json out;
    out["session"] = path;
    out["valid"] = true;
    out["format_version"] = reader->formatVersion();
    out["source"] = m.source;
    out["created_utc"] = m.created_utc;
    out["frames"] = f.size();
    out["duration_s"] = duration;
    out["frame_rate"] = m.frame_rate;
    out["images"] = sessions::imageStorageName(reader->imageStorage());
    out["ground_truth"] = truth;
    out["calibration"] = m.calibration.has_value();
    out["skeleton"] = m.skeleton.has_value();
    out["settings"] = nlohmann::json::array();
    for (const auto& [stage, text] : m.settings_json) out["settings"].push_back(stage);
    out["recording"] = {{"frames_received", rec.frames_received}, {"frames_written", rec.frames_written},
                        {"frames_dropped", rec.frames_dropped},   {"images_dropped", rec.images_dropped},
                        {"closed_cleanly", rec.closed_cleanly},   {"state", rec.state}};
    if (!f.vision.empty()) {
      const TrackShares t = trackShares(f.vision);
      out["vision"] = {{"frames", t.frames}, {"measured", t.measured}, {"lost", t.lost}};
    }
    out["analyses"] = reader->analysisNames();
    out["warnings"] = reader->warnings();
    std::cout << out.dump() << '\n';
    return;
  }
  std::cout << path << ": valid ReachLab session, format version " << reader->formatVersion() << "\n"
            << "  source       " << m.source << "\n"
            << "  created      " << m.created_utc << "\n"
            << "  frames       " << f.size() << " (" << duration << " s at " << m.frame_rate << " fps)\n"
            << "  images       " << sessions::imageStorageName(reader->imageStorage()) << "\n"
            << "  ground truth " << (truth ? "yes" : "no") << ", calibration "
            << (m.calibration ? "yes" : "no") << ", skeleton " << (m.skeleton ? "yes" : "no") << "\n"
            << "  recording    " << rec.state << ": " << rec.frames_received << " received, "
            << rec.frames_dropped << " frames dropped, " << rec.images_dropped << " images dropped\n";
  if (!f.vision.empty()) {
    const TrackShares t = trackShares(f.vision);
    char line[200];
    std::snprintf(
        line, sizeof line,
        "  vision       ran on %zu frames; measured head %.1f %%, left hand %.1f %%, right hand %.1f %%; "
        "lost %.1f / %.1f / %.1f %%\n",
        t.frames, 100 * t.measured[0], 100 * t.measured[1], 100 * t.measured[2], 100 * t.lost[0],
        100 * t.lost[1], 100 * t.lost[2]);
    std::cout << line;
  }
  std::cout << "  analyses    ";
  for (const auto& name : reader->analysisNames()) std::cout << ' ' << name;
  std::cout << (reader->analysisNames().empty() ? " none\n" : "\n");
  for (const auto& w : reader->warnings()) std::cout << "  warning: " << w << "\n";
}

const CommandRegistration registration(60, [](CLI::App& root, const GlobalOptions& options) {
  auto* cmd = root.add_subcommand("info", "Summarise and validate a session file");
  auto path = std::make_shared<std::string>();
  cmd->add_option("session", *path, "Session file (.h5)")->required();
  cmd->callback([path, &options] { runInfo(*path, options.json); });
});

}  // namespace
}  // namespace reachlab::cli
