// The goals the live pipeline measures, taken from the ground truth (evaluate --truth-goals and
// the solver tests' harness): separates the solvers' error from vision's.
#pragma once

#include <array>

#include "reachlab/ik/comparison_metrics.h"
#include "reachlab/ik/goals.h"

namespace reachlab::pipeline {

// The true head and wrist centres, the true CoM as the silhouette CoG, and the true ankles as
// foot goals, planted while within a centimetre of their height in the clip's first frame (as
// the foot cue's planted test does on the toe). No elbow goals and no heel lift: the foot cue
// and the elbow cue are vision's, and what a solver does without them is part of what this
// separates. The virtual-foot and paper bodies ignore the CoG and the feet.
ik::EffectorGoals goalsFromTruth(const ik::ReferenceJoints& truth,
                                 const std::array<double, 2>& first_ankle_z);

// The ankles' heights in a frame (the first frame's are goalsFromTruth's planted reference).
std::array<double, 2> ankleHeights(const ik::ReferenceJoints& truth);

}  // namespace reachlab::pipeline
