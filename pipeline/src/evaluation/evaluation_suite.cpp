#include "reachlab/pipeline/evaluation/evaluation_suite.h"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "reachlab/pipeline/performer/bvh.h"
#include "reachlab/pipeline/performer/performer_motion.h"

namespace reachlab::pipeline {

const std::vector<std::string>& tuningMotionNames() {
  // reach-deep-bench joined on 2026-12-25: before it no tuning motion moved the CoM forward, so the
  // subset could not choose how far the solvers trust the CoG's forward measurement
  // (docs/results-history.md).
  static const std::vector<std::string> names = {"imaginary-box", "lateral-reach",
                                                 "forward-reach", "weight-shift-knee-bend",
                                                 "squat-pick",    "reach-deep-bench"};
  return names;
}

bool isTuningMotion(const std::string& motion) {
  const auto& names = tuningMotionNames();
  return std::find(names.begin(), names.end(), motion) != names.end();
}

std::vector<SuiteEntry> suiteEntries(const std::string& bvh_dir) {
  std::vector<SuiteEntry> entries;
  for (const auto* names : {&builtinMotionNames(), &pendingMotionNames()})
    for (const std::string& name : *names) entries.push_back({name, "", isTuningMotion(name)});
  if (bvh_dir.empty()) return entries;
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_directory(bvh_dir, ec)) throw std::invalid_argument("--bvh-dir " + bvh_dir + ": not a folder");
  std::vector<std::string> files;
  for (const fs::directory_entry& e : fs::directory_iterator(bvh_dir, ec)) {
    std::string ext = e.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (e.is_regular_file() && ext == ".bvh") files.push_back(e.path().string());
  }
  if (files.empty()) throw std::invalid_argument("--bvh-dir " + bvh_dir + ": no .bvh file in the folder");
  std::sort(files.begin(), files.end());
  for (const std::string& f : files) entries.push_back({f, skeletonMapBeside(f), false});  // never tuned on
  return entries;
}

std::vector<SuiteRow> runSuite(const std::vector<SuiteEntry>& entries, const EvaluationOptions& options,
                               const std::function<void(const SuiteProgress&)>& progress,
                               const std::optional<EvaluationOptions>& room) {
  std::vector<SuiteRow> rows;
  for (std::size_t i = 0; i < entries.size(); ++i) {
    SuiteProgress p{i, entries.size(), entries[i].motion, 0, 0};
    const auto run = [&](EvaluationOptions o) {
      o.source.motion = entries[i].motion;
      o.source.skeleton_map = entries[i].skeleton_map;
      return runEvaluation(o, [&](std::int64_t done, std::int64_t total) {
        p.frame = done;
        p.frames = total;
        if (progress) progress(p);
      });
    };
    // Default-constructed, then the entry: GCC 12 with -fsanitize=thread took the aggregate's
    // value-initialised result for "maybe uninitialized" (a false -Werror in the TSan build).
    SuiteRow row;
    row.entry = entries[i];
    try {
      row.result = run(options);
      if (room) {
        p.motion = entries[i].motion + " (room)";
        row.room = run(*room);
      }
    } catch (const std::exception& e) {
      row.error = e.what();
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

SuiteSummary summarise(const std::vector<SuiteRow>& rows, const std::function<bool(const SuiteRow&)>& keep) {
  using P = ik::ComparedPoint;
  SuiteSummary s;
  for (const char* name : {"analytic", "pik5"}) s.solvers.push_back({name});
  for (const SuiteRow& row : rows) {
    if (!row.ran() || !keep(row)) continue;
    const EvaluationResult& r = row.result;
    ++s.clips;
    s.frames += static_cast<std::size_t>(r.frames);
    s.motions.push_back(r.motion);
    s.vision_head = std::max(s.vision_head, r.vision_head.rmse());
    s.vision_wrist = std::max({s.vision_wrist, r.vision_wrist[0].rmse(), r.vision_wrist[1].rmse()});
    if (row.room) {
      const EvaluationResult& m = *row.room;
      ++s.room_clips;
      s.room_head = std::max(s.room_head, m.vision_head.rmse());
      s.room_wrist = std::max({s.room_wrist, m.vision_wrist[0].rmse(), m.vision_wrist[1].rmse()});
      s.room_swap_frames += m.swap_frames;
      s.room_lost_goal_frames += m.frames_with_a_lost_goal;
      if (m.frames > 0)
        s.room_worst_lost_share =
            std::max(s.room_worst_lost_share,
                     static_cast<double>(m.frames_with_a_lost_goal) / static_cast<double>(m.frames));
    }
    for (SuiteSummary::Solver& worst : s.solvers) {
      const SolverEvaluation* e = r.solver(worst.name);
      if (!e) continue;
      const auto rms = [&](P a, P b) { return std::max(e->truth.of(a).rmse(), e->truth.of(b).rmse()); };
      worst.wrist = std::max(worst.wrist, rms(P::WristLeft, P::WristRight));
      worst.elbow = std::max(worst.elbow, rms(P::ElbowLeft, P::ElbowRight));
      worst.shoulder = std::max(worst.shoulder, rms(P::ShoulderLeft, P::ShoulderRight));
      worst.head = std::max(worst.head, e->truth.of(P::Head).rmse());
      worst.com = std::max(worst.com, e->truth.of(P::Com).rmse());
      worst.pelvis = std::max(worst.pelvis, e->truth.of(P::Pelvis).rmse());
      worst.knee = std::max(worst.knee, rms(P::KneeLeft, P::KneeRight));
    }
    s.swap_frames += r.swap_frames;
    s.lost_goal_frames += r.frames_with_a_lost_goal;
    if (r.head_below_shoulders_frames > 0)
      s.head_lost_below_shoulders =
          std::max(s.head_lost_below_shoulders, static_cast<double>(r.head_lost_below_shoulders_frames) /
                                                    static_cast<double>(r.head_below_shoulders_frames));
  }
  return s;
}

}  // namespace reachlab::pipeline
