// Seeded synthetic FrameResults and metadata for the session tests: every field filled with
// values that differ per frame, so a write→read round trip can be checked bit for bit.
#pragma once

#include <cmath>
#include <filesystem>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <random>
#include <string>

#include <unistd.h>

#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/frame/frame_result.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/sessions/session_types.h"
#include "support/test_paths.h"

namespace reachlab::sessions::testing {

// One folder per test process: two checkouts' test runs on one machine (or a rerun beside a
// run) wrote the same files and failed each other's tests (Reanalysis.BadOptionsAreNamed).
inline std::string tempPath(const std::string& name) {
  return (test::processTempDir("sessions_tests") / name).string();
}

// What a recorder stores about a synthetic source: description, rate, rig and true skeleton.
inline SessionMetadata syntheticMetadata(const pipeline::SyntheticSource& source) {
  SessionMetadata meta;
  meta.source = source.describe();
  meta.frame_rate = source.frameRate();
  meta.calibration = source.rig();
  meta.skeleton = source.trueSkeleton();
  return meta;
}

inline ik::Posture randomPosture(std::mt19937& rng, ik::SolverKind kind) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ik::Posture p;
  p.solver = kind;
  p.valid = true;
  for (std::size_t j = 0; j < ik::kJointCount; ++j) {
    p.p_W[j] = Eigen::Vector3d(u(rng), u(rng), 1.0 + u(rng));
    p.R_W[j] = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized());
  }
  p.com_W = Eigen::Vector3d(u(rng), u(rng), u(rng));
  p.stats.status = static_cast<ik::SolveStatus>(rng() % 6);
  p.stats.iterations = static_cast<int>(rng() % 20);
  p.stats.level_count = 3;
  for (int l = 0; l < 3; ++l) p.stats.level_residual[l] = std::abs(u(rng)) * 0.01;
  p.stats.clamped_joints = static_cast<int>(rng() % 4);
  p.stats.observer_fired = {rng() % 2 == 0, rng() % 2 == 0};
  p.stats.swivel_angle = {u(rng), u(rng)};
  p.stats.solve_time_us = 10.0 + std::abs(u(rng)) * 50.0;
  return p;
}

// A frame with goals (some absent), both postures, truth and optionally a textured stereo pair.
inline std::shared_ptr<pipeline::FrameResult> syntheticResult(std::int64_t index, std::uint32_t seed,
                                                              cv::Size image_size = {0, 0}) {
  std::mt19937 rng(seed * 7919u + static_cast<std::uint32_t>(index));
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto r = std::make_shared<pipeline::FrameResult>();
  r->index = index;
  r->t_s = static_cast<double>(index) / 30.0;
  r->goals.head_W = Eigen::Vector3d(u(rng), u(rng), 1.6);
  if (index % 5 != 3) r->goals.wrist_left_W = Eigen::Vector3d(u(rng), u(rng), 1.0);
  r->goals.wrist_right_W = Eigen::Vector3d(u(rng), u(rng), 1.0);
  if (index % 2 == 0) r->goals.cog_W = Eigen::Vector3d(u(rng), u(rng), 1.0);
  r->analytic = randomPosture(rng, ik::SolverKind::Analytic);
  r->numeric = randomPosture(rng, ik::SolverKind::Numeric);
  pipeline::GroundTruth truth;
  for (std::size_t j = 0; j < ik::kJointCount; ++j) {
    truth.p_W[j] = Eigen::Vector3d(u(rng), u(rng), u(rng));
    truth.left_px[j] = {320 + 100 * u(rng), 240 + 100 * u(rng)};
    truth.right_px[j] = {320 + 100 * u(rng), 240 + 100 * u(rng)};
  }
  truth.com_W = Eigen::Vector3d(u(rng), u(rng), 1.0);
  truth.effector_visible = {{{true, false}, {true, true}, {false, true}}};
  r->truth = truth;
  r->timings = {1.0 + index, 2.0, 3.0, 4.0 + u(rng), 5.0, 6.0, 21.0 + index};
  // Vision's tracks and detections and the collision checks, from the index alone (no draw: the
  // images below keep their values).
  r->vision.valid = index % 7 != 0;
  for (std::size_t e = 0; e < 3; ++e) {
    r->vision.effectors[e].state =
        static_cast<pipeline::TrackState>((index + static_cast<std::int64_t>(e)) % 4);
    r->vision.effectors[e].confidence =
        0.25 * static_cast<double>((index + static_cast<std::int64_t>(e)) % 5);
    r->vision.effectors[e].p_W = Eigen::Vector3d(0.01 * index, 0.1 * e, 1.0 + 0.001 * index);
  }
  r->vision.views[0].wrist_found = {index % 2 == 0, true};
  r->vision.views[1].wrist_found = {false, index % 3 == 0};
  r->vision.views[1].cog_found = index % 3 != 0;
  for (ik::CollisionReport* c : {&r->collision_analytic, &r->collision_numeric, &r->collision_truth}) {
    const auto k = static_cast<std::int64_t>(c - &r->collision_analytic);
    c->evaluated = (index + k) % 4 != 0;
    c->contact_count = static_cast<std::int32_t>((index + k) % 3);
    c->min_distance = 0.01 * static_cast<double>((index + k) % 10) - 0.02;
    c->nearest_obstacle = static_cast<std::int32_t>((index + k) % 4) - 1;
  }
  if (image_size.area() > 0) {
    for (cv::Mat* m : {&r->left, &r->right}) {
      *m = cv::Mat(image_size, CV_8UC3, cv::Scalar(40, 120, 40));
      cv::circle(*m, {static_cast<int>(image_size.width / 2 + 60 * u(rng)), image_size.height / 3}, 20,
                 cv::Scalar(150, 170, 220), cv::FILLED);
      cv::putText(*m, std::to_string(index), {10, 30}, cv::FONT_HERSHEY_SIMPLEX, 1.0,
                  cv::Scalar(255, 255, 255));
    }
  }
  return r;
}

// `image_size`: the rig's, which the recorded frames must have (the reader checks them).
inline SessionMetadata syntheticMetadata(cv::Size image_size = {640, 480}) {
  SessionMetadata m;
  m.source = "test: synthetic results";
  m.frame_rate = 30.0;
  pipeline::StereoCalibration c;
  c.image_size = image_size;
  c.M1 = cv::Matx33d(500, 0, 320, 0, 500, 240, 0, 0, 1);
  c.M2 = c.M1;
  c.T = cv::Vec3d(-0.2, 0, 0);
  c.updateEssentialAndFundamental();
  c.X_WCl.translation() = Eigen::Vector3d(2.5, 0.1, 1.4);
  c.rms_px = 0.25;
  m.calibration = c;
  m.skeleton = ik::defaultSkeleton(1.8);
  m.settings_json["pik"] = R"({"steps":5,"damping":0.1})";
  m.scene_json = R"({"obstacles":[{"box":[0.5,0.0,0.9]}]})";
  return m;
}

}  // namespace reachlab::sessions::testing
