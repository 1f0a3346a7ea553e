// `collide`'s scoring: synthetic-performer clips played against a scene, each solver's collision
// flag scored frame by frame against the performer's true body, the onset of the first contact,
// the depth, and the reach clouds the stage accumulated over all clips.
#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/ik/reach.h"
#include "reachlab/ik/scene.h"
#include "reachlab/pipeline/evaluation/evaluation.h"
#include "reachlab/pipeline/frame/frame_result.h"
#include "reachlab/pipeline/performer/simulated_operator.h"

namespace reachlab::pipeline {

struct CollisionEvaluationOptions {
  std::vector<std::string> motions = {"forward-reach"};
  double fps = 30.0;
  double seconds = 0.0;  // 0: the whole motion
  cv::Size image_size{640, 480};
  std::uint64_t seed = 1;       // rendering noise and calibration clicks
  OperatorOptions calibration;  // clicked on a frame of each clip (its seed is `seed`)
  bool vision_goals = true;     // false: the true head, wrists and CoM (vision bypassed)
  ik::AnalyticSettings analytic;
  ik::PikSettings numeric;
};

struct CollisionSolverScore {
  CollisionConfusion frames;     // the solver's collision flag against the truth's, frame by frame
  std::vector<int> onset_error;  // frames from the true to the detected first contact, per clip
  double depth_sum = 0.0;        // penetration depth summed over the frames both collide
  int depth_frames = 0;
  std::optional<double> meanDepth() const;
};

struct CollisionClip {
  std::string motion;
  int frames = 0;
  int first_true_collision = -1;  // frame of the true body's first contact, -1 none
  double truth_min_distance = 0.0;
  std::array<int, 2> first_detected{-1, -1};  // per solver (analytic, numeric)
};

struct CollisionEvaluation {
  std::vector<CollisionClip> clips;
  std::array<CollisionSolverScore, 2> score;  // analytic, numeric
  std::vector<double> stage_us;               // collision + reach per frame
  int frames = 0, true_collision_frames = 0;
  std::array<ik::ReachSummary, 2> reach;  // over every clip, per solver
};

// Over a run's frames (`track --scene`): the frames in which each body collided with the scene
// (the solvers' postures and, on synthetic sources, the true body) and the wrists' reach tags.
struct CollisionTally {
  std::int64_t frames = 0, analytic = 0, numeric = 0, truth = 0;
  std::array<std::array<std::int64_t, ik::kReachTagCount>, 2> tags{};  // [analytic, numeric][tag]
  void add(const FrameResult& r);
};

// Throws std::invalid_argument for a motion or calibration frame that does not exist, and
// std::runtime_error when a source fails mid-clip.
CollisionEvaluation evaluateCollisions(const ik::Scene& scene, const CollisionEvaluationOptions& options);

}  // namespace reachlab::pipeline
