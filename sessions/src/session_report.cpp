#include "reachlab/sessions/session_report.h"
#include "reachlab/pipeline/evaluation/speed_benchmark.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "reachlab/sessions/errors.h"
#include "session_schema.h"

namespace reachlab::sessions {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

ErrorSummary summarize(const ik::ErrorStatistics& s) {
  return {s.count(), s.mean(), s.rmse(), s.stddev(), s.max()};
}

// `goals` are the goals the track was solved for: the recording's, or a vision reanalysis's own.
TrackReport trackReport(const std::string& name, ik::SolverKind solver, int steps,
                        const std::vector<ik::Posture>& postures, const std::vector<ik::EffectorGoals>& goals,
                        const FrameColumns& frames) {
  TrackReport r;
  r.name = name;
  r.solver = solver;
  r.pik_steps = steps;
  std::array<ik::ErrorStatistics, 2> wrist;
  ik::PointErrorStatistics truth;
  bool any_truth = false;
  r.wrist_error_series.resize(postures.size(), {kNaN, kNaN});
  for (std::size_t i = 0; i < postures.size(); ++i) {
    const ik::Posture& p = postures[i];
    if (p.valid) ++r.valid_frames;
    r.status_counts[static_cast<std::size_t>(p.stats.status)]++;
    for (int side = 0; side < 2; ++side) {
      if (const auto e = ik::wristGoalError(p, goals[i], static_cast<ik::Side>(side))) {
        wrist[side].add(*e);
        r.wrist_error_series[i][side] = *e;
      }
    }
    if (i < frames.truth.size() && frames.truth[i] && p.valid) {
      ik::ReferenceJoints ref;
      ref.p_W = frames.truth[i]->p_W;
      ref.com_W = frames.truth[i]->com_W;
      if (const auto errors = ik::pointErrors(p, ref)) {
        truth.add(*errors);
        any_truth = true;
      }
    }
  }
  r.wrist_goal = {summarize(wrist[0]), summarize(wrist[1])};
  if (any_truth) {
    std::array<ErrorSummary, ik::kComparedPointCount> t;
    for (std::size_t k = 0; k < ik::kComparedPointCount; ++k)
      t[k] = summarize(truth.of(static_cast<ik::ComparedPoint>(k)));
    r.truth = t;
  }
  return r;
}

// Goals against the true head and wrists: head, wrist L, wrist R.
std::array<ErrorSummary, 3> visionTruthErrors(const std::vector<ik::EffectorGoals>& goals,
                                              const FrameColumns& f) {
  std::array<ik::ErrorStatistics, 3> vision;
  for (std::size_t i = 0; i < f.size() && i < f.truth.size() && i < goals.size(); ++i) {
    if (!f.truth[i]) continue;
    const auto& p = f.truth[i]->p_W;
    const std::optional<Eigen::Vector3d>* g[3] = {&goals[i].head_W, &goals[i].wrist_left_W,
                                                  &goals[i].wrist_right_W};
    const ik::Joint joints[3] = {ik::Joint::Head, ik::Joint::WristLeft, ik::Joint::WristRight};
    for (int k = 0; k < 3; ++k)
      if (*g[k]) vision[k].add((**g[k] - p[ik::index(joints[k])]).norm());
  }
  return {summarize(vision[0]), summarize(vision[1]), summarize(vision[2])};
}

nlohmann::json summaryJson(const ErrorSummary& s) {
  return {{"count", s.count},
          {"mean_mm", s.mean * 1e3},
          {"rmse_mm", s.rmse * 1e3},
          {"std_mm", s.stddev * 1e3},
          {"max_mm", s.max * 1e3}};
}

}  // namespace

SessionReport buildReport(const SessionReader& reader, const std::optional<std::string>& analysis) {
  SessionReport report;
  const FrameColumns& f = reader.frames();
  report.path = reader.path();
  report.frames = f.size();
  report.duration_s = f.size() > 1 ? f.t_s.back() - f.t_s.front() : 0.0;
  report.recording = reader.recording();
  report.t_s = f.t_s;
  const auto has_valid = [](const std::vector<ik::Posture>& v) {
    return std::any_of(v.begin(), v.end(), [](const ik::Posture& p) { return p.valid; });
  };
  if (has_valid(f.analytic))
    report.tracks.push_back(
        trackReport("recorded_analytic", ik::SolverKind::Analytic, 0, f.analytic, f.goals, f));
  if (has_valid(f.numeric))
    report.tracks.push_back(
        trackReport("recorded_numeric", ik::SolverKind::Numeric, 0, f.numeric, f.goals, f));
  if (analysis) {
    const Analysis a = reader.readAnalysis(*analysis);
    const std::vector<ik::EffectorGoals>& goals = a.frames ? a.frames->goals : f.goals;
    for (const AnalysisTrack& t : a.tracks)
      report.tracks.push_back(
          trackReport(a.name + "/" + t.name, t.solver, t.pik_steps, t.postures, goals, f));
    if (a.frames && !f.truth.empty()) report.analysis_vision_truth = visionTruthErrors(a.frames->goals, f);
  }
  for (std::size_t s = 0; s < detail::kStageNames.size(); ++s) {
    std::vector<double> values;
    for (const pipeline::StageTimings& t : f.timings)
      if (t.*detail::kStageFields[s] > 0) values.push_back(t.*detail::kStageFields[s]);
    // The same median/p95 rule as `reachlab-cli bench`, so the two Table 3s agree.
    const pipeline::TimingSummary summary = pipeline::summarizeTimings(std::move(values));
    report.stages.push_back({detail::kStageNames[s], summary.samples, summary.median, summary.p95});
  }
  if (!f.truth.empty()) report.vision_truth = visionTruthErrors(f.goals, f);
  if (!f.reach.empty()) {
    ik::ReachCloud cloud({}, f.reach.size() * 4);
    for (const ik::FrameReach& r : f.reach)
      for (const auto* samples : {&r.analytic, &r.numeric})
        for (const ik::ReachSample& s : *samples) cloud.add(s);
    if (cloud.sampleCounts().total() > 0) report.reach = ik::summarizeReach(cloud, {});
  }
  return report;
}

std::string reportJson(const SessionReport& r) {
  nlohmann::json j;
  j["session"] = r.path;
  j["frames"] = r.frames;
  j["duration_s"] = r.duration_s;
  j["recording"] = {{"frames_received", r.recording.frames_received},
                    {"frames_dropped", r.recording.frames_dropped},
                    {"images_dropped", r.recording.images_dropped},
                    {"closed_cleanly", r.recording.closed_cleanly}};
  nlohmann::json table2 = nlohmann::json::array(), truth = nlohmann::json::object();
  for (const TrackReport& t : r.tracks) {
    for (int side = 1; side >= 0; --side) {
      table2.push_back({{"track", t.name},
                        {"solver", t.solver == ik::SolverKind::Analytic ? "analytic" : "numeric"},
                        {"pik_steps", t.pik_steps},
                        {"wrist", side == 0 ? "left" : "right"},
                        {"paper_rmse_mm", t.wrist_goal[side].mean * 1e3},
                        {"std_mm", t.wrist_goal[side].stddev * 1e3},
                        {"rmse_mm", t.wrist_goal[side].rmse * 1e3},
                        {"max_mm", t.wrist_goal[side].max * 1e3},
                        {"frames", t.wrist_goal[side].count}});
    }
    if (t.truth) {
      nlohmann::json points;
      for (std::size_t k = 0; k < ik::kComparedPointCount; ++k)
        points[std::string(ik::comparedPointName(static_cast<ik::ComparedPoint>(k)))] =
            summaryJson((*t.truth)[k]);
      truth[t.name] = points;
    }
  }
  j["table2"] = table2;
  j["table2_note"] =
      "paper_rmse_mm is the paper's 'RMSE' column (average error norm); rmse_mm is the root mean square";
  j["truth_errors"] = truth;
  nlohmann::json table3 = nlohmann::json::array();
  for (const StageTiming& s : r.stages)
    table3.push_back(
        {{"stage", s.stage}, {"frames", s.frames}, {"median_us", s.median_us}, {"p95_us", s.p95_us}});
  j["table3"] = table3;
  if (r.vision_truth) {
    j["vision_goal_truth_errors"] = {{"head", summaryJson((*r.vision_truth)[0])},
                                     {"wrist_left", summaryJson((*r.vision_truth)[1])},
                                     {"wrist_right", summaryJson((*r.vision_truth)[2])}};
  }
  if (r.analysis_vision_truth) {
    j["analysis_vision_goal_truth_errors"] = {{"head", summaryJson((*r.analysis_vision_truth)[0])},
                                              {"wrist_left", summaryJson((*r.analysis_vision_truth)[1])},
                                              {"wrist_right", summaryJson((*r.analysis_vision_truth)[2])}};
  }
  if (r.reach) {
    const ik::ReachSummary& s = *r.reach;
    j["reach"] = {{"samples_reachable", s.sample_counts[ik::ReachTag::Reachable]},
                  {"samples_unreachable", s.sample_counts[ik::ReachTag::Unreachable]},
                  {"samples_collision", s.sample_counts[ik::ReachTag::Collision]},
                  {"voxels", s.voxel_count},
                  {"voxel_size_m", s.voxel_size},
                  {"reachable_volume_l", s.reachable_volume_m3 * 1e3}};
  }
  return j.dump(2);
}

std::string reportCsv(const SessionReport& r) {
  std::ostringstream out;
  out << "table,track,solver,pik_steps,item,count,mean_mm,rmse_mm,std_mm,max_mm,median_us,p95_us\n";
  for (const TrackReport& t : r.tracks) {
    const char* solver = t.solver == ik::SolverKind::Analytic ? "analytic" : "numeric";
    for (int side = 1; side >= 0; --side) {
      const ErrorSummary& e = t.wrist_goal[side];
      out << "table2," << t.name << ',' << solver << ',' << t.pik_steps << ','
          << (side ? "right_wrist" : "left_wrist") << ',' << e.count << ',' << e.mean * 1e3 << ','
          << e.rmse * 1e3 << ',' << e.stddev * 1e3 << ',' << e.max * 1e3 << ",,\n";
    }
    if (t.truth)
      for (std::size_t k = 0; k < ik::kComparedPointCount; ++k) {
        const ErrorSummary& e = (*t.truth)[k];
        out << "truth," << t.name << ',' << solver << ',' << t.pik_steps << ','
            << ik::comparedPointName(static_cast<ik::ComparedPoint>(k)) << ',' << e.count << ','
            << e.mean * 1e3 << ',' << e.rmse * 1e3 << ',' << e.stddev * 1e3 << ',' << e.max * 1e3 << ",,\n";
      }
  }
  for (const StageTiming& s : r.stages)
    out << "table3,,,," << s.stage << ',' << s.frames << ",,,,," << s.median_us << ',' << s.p95_us << '\n';
  return out.str();
}

std::vector<std::string> writeErrorPlots(const SessionReport& report, const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) throw IoError("cannot create plot directory " + dir + ": " + ec.message());
  std::vector<std::string> written;
  const int width = 1000, height = 400, left = 70, right = 20, top = 30, bottom = 45;
  for (const TrackReport& t : report.tracks) {
    double max_mm = 1.0;
    for (const auto& e : t.wrist_error_series)
      for (double v : e)
        if (std::isfinite(v)) max_mm = std::max(max_mm, v * 1e3);
    max_mm *= 1.05;
    const double t0 = report.t_s.empty() ? 0.0 : report.t_s.front();
    const double t1 = report.t_s.size() > 1 ? report.t_s.back() : t0 + 1.0;
    cv::Mat img(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
    const auto x_of = [&](double ts) {
      return left + (ts - t0) / std::max(t1 - t0, 1e-9) * (width - left - right);
    };
    const auto y_of = [&](double mm) { return height - bottom - mm / max_mm * (height - top - bottom); };
    cv::rectangle(img, {left, top}, {width - right, height - bottom}, cv::Scalar(0, 0, 0));
    for (int k = 0; k <= 4; ++k) {
      const double mm = max_mm * k / 4;
      const int y = static_cast<int>(y_of(mm));
      cv::line(img, {left, y}, {width - right, y}, cv::Scalar(220, 220, 220));
      char label[32];
      std::snprintf(label, sizeof label, "%.1f", mm);
      cv::putText(img, label, {5, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
    }
    const cv::Scalar colours[2] = {cv::Scalar(200, 80, 0),
                                   cv::Scalar(0, 0, 200)};  // left blue, right red (BGR)
    for (int side = 0; side < 2; ++side) {
      cv::Point previous;
      bool have = false;
      for (std::size_t i = 0; i < t.wrist_error_series.size() && i < report.t_s.size(); ++i) {
        const double v = t.wrist_error_series[i][side];
        if (!std::isfinite(v)) {
          have = false;
          continue;
        }
        const cv::Point p(static_cast<int>(x_of(report.t_s[i])), static_cast<int>(y_of(v * 1e3)));
        if (have) cv::line(img, previous, p, colours[side], 1, cv::LINE_AA);
        previous = p;
        have = true;
      }
    }
    cv::putText(img, "wrist goal error (mm) over time (s): " + t.name + "   blue = left, red = right",
                {left, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
    char range[64];
    std::snprintf(range, sizeof range, "%.2f s", t0);
    cv::putText(img, range, {left, height - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0));
    std::snprintf(range, sizeof range, "%.2f s", t1);
    cv::putText(img, range, {width - right - 60, height - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
    std::string file_name = t.name;
    std::replace(file_name.begin(), file_name.end(), '/', '_');
    const std::string file = (std::filesystem::path(dir) / ("wrist_error_" + file_name + ".png")).string();
    if (!cv::imwrite(file, img)) throw IoError("cannot write plot " + file);
    written.push_back(file);
  }
  return written;
}

}  // namespace reachlab::sessions
