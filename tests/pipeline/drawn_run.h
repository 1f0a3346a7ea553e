// A Vision run on drawn stereo scenes (drawn_scene.h): the vision_drawn and room_drawn tests'
// fixture. `room` (optional) is the empty room the body is drawn before instead of the green.
#pragma once

#include <array>
#include <cstdint>
#include <random>

#include "drawn_scene.h"
#include "reachlab/pipeline/vision/vision.h"

namespace reachlab::pipeline::test {

struct DrawnRun {
  StereoCalibration calib = drawnRig();
  Vision vision;
  VisionResult out;
  ik::EffectorGoals goals;
  std::mt19937 rng{5};
  std::int64_t next = 0;
  const std::array<cv::Mat, 2>* room = nullptr;

  explicit DrawnRun(const PipelineSettings& settings = {}) : vision(calib, drawnSkeleton(), settings) {}
  void step(const DrawnBody& body, double brightness = 1.0) {
    StereoFrame f = drawFrame(calib, body, next++, brightness, rng, room);
    vision.process(f, out, goals);
  }
  double error(Effector e, const Eigen::Vector3d& truth) const {
    return (out.effectors[pipeline::index(e)].p_W - truth).norm();
  }
};

}  // namespace reachlab::pipeline::test
