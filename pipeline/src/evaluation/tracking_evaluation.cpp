#include "reachlab/pipeline/evaluation/tracking_evaluation.h"

#include <algorithm>
#include <cmath>

#include "reachlab/pipeline/evaluation/statistics.h"

namespace reachlab::pipeline {

ErrorSummary summarise(std::vector<double> e) {
  ErrorSummary s;
  s.count = static_cast<int>(e.size());
  if (e.empty()) return s;
  std::sort(e.begin(), e.end());
  double sum = 0.0, sum2 = 0.0;
  for (double x : e) {
    sum += x;
    sum2 += x * x;
  }
  s.mean = sum / e.size();
  s.rmse = std::sqrt(sum2 / e.size());
  s.median = medianOfSorted(e);
  s.p95 = p95OfSorted(e);
  s.max = e.back();
  return s;
}

bool isCloseFrame(const GroundTruth& t, double close_distance_m) {
  const Eigen::Vector3d& head = t.p_W[ik::index(ik::Joint::Head)];
  const Eigen::Vector3d& wl = t.p_W[ik::index(ik::Joint::WristLeft)];
  const Eigen::Vector3d& wr = t.p_W[ik::index(ik::Joint::WristRight)];
  bool close = (wl - wr).norm() < close_distance_m || (wl - head).norm() < close_distance_m ||
               (wr - head).norm() < close_distance_m;
  for (const auto& e : t.effector_visible)
    if (!e[0] || !e[1]) close = true;
  return close;
}

void TrackingEvaluation::add(const FrameResult& r) {
  ++m_counts.frames;
  for (std::size_t e = 0; e < kEffectorCount; ++e)
    ++m_counts.state_frames[e][static_cast<std::size_t>(r.vision.effectors[e].state)];
  m_vision_us.push_back(r.timings.vision_us);
  if (!r.truth) return;
  const GroundTruth& t = *r.truth;
  ++m_counts.frames_with_truth;
  const Eigen::Vector3d& head = t.p_W[ik::index(ik::Joint::Head)];
  const Eigen::Vector3d& wl = t.p_W[ik::index(ik::Joint::WristLeft)];
  const Eigen::Vector3d& wr = t.p_W[ik::index(ik::Joint::WristRight)];
  const bool close = isCloseFrame(t, kCloseDistance);
  if (close) ++m_counts.close_frames;
  auto record = [&](std::size_t k, const std::optional<Eigen::Vector3d>& goal, const Eigen::Vector3d& truth) {
    if (!goal) {
      ++m_counts.missing_goal[k];
      return;
    }
    const double err = (*goal - truth).norm();
    m_errors[k].all.push_back(err);
    (close ? m_errors[k].close : m_errors[k].clear).push_back(err);
  };
  record(0, r.goals.head_W, head);
  record(1, r.goals.wrist_left_W, wl);
  record(2, r.goals.wrist_right_W, wr);
  // A swap: the goal sits nearer the other side's true wrist than its own.
  if (r.goals.wrist_left_W && (*r.goals.wrist_left_W - wr).norm() < (*r.goals.wrist_left_W - wl).norm() &&
      (wl - wr).norm() > kCloseDistance)
    ++m_counts.swap_frames[0];
  if (r.goals.wrist_right_W && (*r.goals.wrist_right_W - wl).norm() < (*r.goals.wrist_right_W - wr).norm() &&
      (wl - wr).norm() > kCloseDistance)
    ++m_counts.swap_frames[1];
  if (r.goals.cog_W) m_cog.push_back((*r.goals.cog_W - t.com_W).norm());
}

TrackingEvaluation::Report TrackingEvaluation::report() const {
  Report out = m_counts;
  for (std::size_t k = 0; k < 3; ++k) {
    out.all[k] = summarise(m_errors[k].all);
    out.clear[k] = summarise(m_errors[k].clear);
    out.close[k] = summarise(m_errors[k].close);
  }
  out.cog_to_com = summarise(m_cog);
  out.vision_us_median = summarise(m_vision_us).median;
  return out;
}

}  // namespace reachlab::pipeline
