// PIK task hierarchies on the built-in motions with ground-truth goals (no rendering, no
// vision): what the solver itself makes of perfect head and wrist goals, per motion, against
// the performer's true joints. Separates solver error from vision error (issue 10).
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <map>
#include <string>

#include "pik_truth_run.h"

namespace reachlab {
namespace {

using ik::ComparedPoint;
using testing::MotionErrors;
using testing::printRow;
using testing::rmsMm;
using testing::runMotion;

double worstMm(const MotionErrors& e, ComparedPoint left, ComparedPoint right) {
  return std::max(rmsMm(e, left), rmsMm(e, right));
}

// Both hierarchies on every built-in motion, printed for the report, computed once.
const std::map<std::string, std::array<MotionErrors, 2>>& allRuns() {
  static const auto runs = [] {
    std::map<std::string, std::array<MotionErrors, 2>> r;
    std::printf("truth goals, PIK 5 steps, RMS mm: head wrL wrR elbL elbR shL shR com | goal-wrist\n");
    for (const std::string& motion : pipeline::builtinMotionNames()) {
      for (ik::PikHierarchy h : {ik::PikHierarchy::Paper, ik::PikHierarchy::ReachLab}) {
        ik::PikSettings settings;
        settings.hierarchy = h;
        const MotionErrors e = runMotion(motion, settings);
        printRow(motion, std::string(ik::hierarchyName(h)), e);
        r[motion][static_cast<std::size_t>(h)] = e;
      }
    }
    return r;
  }();
  return runs;
}

const MotionErrors& run(const std::string& motion, ik::PikHierarchy h) {
  return allRuns().at(motion)[static_cast<std::size_t>(h)];
}

// The paper's Table 1 stack must stay what it was (Table 2 reproduction): on the two-handed
// box, shoulders pinned to their calibration spots keep the thorax from twisting with the
// performer, which costs ~10 cm at shoulders and elbows. Measured before the ReachLab hierarchy
// existed (102.3 / 113.2 / 37.6 mm, docs/results-history.md), re-measured on 2026-12-22 when the
// performer's calibration took its soft-kneed stance (1.7 cm lower; the paper's rigid body
// then stands at the right height), the performer's balance kept its CoM where it stands at
// calibration (1.4 cm in front of the ankles, not over them: the true hips 2 cm further
// forward) and the first frame got a cold-start budget: a change here changed the paper
// solver (its body stays rigid: head on the thorax, no clavicle).
TEST(PikHierarchyTruth, PaperHierarchyIsUnchangedOnTheBox) {
  const MotionErrors& e = run("imaginary-box", ik::PikHierarchy::Paper);
  EXPECT_NEAR(rmsMm(e, ComparedPoint::ShoulderLeft), 99.7, 1.0);
  EXPECT_NEAR(rmsMm(e, ComparedPoint::ElbowRight), 111.3, 1.5);
  EXPECT_NEAR(rmsMm(e, ComparedPoint::Head), 34.4, 1.0);
  EXPECT_LT(1e3 * e.wrist_goal.rmse(), 1.0);
}

// ReachLab on the box: the facing task turns the thorax with the hands, so the shoulders
// follow the performer's 40° chest turn (Paper: 102 mm), the head goal holds the lean, and the
// wrists stay on their goals. The elbows (≈ 115 mm either way) swing out to the sides around
// the box while the rest attraction keeps them along the trunk: that swivel needs an elbow
// observation, not a trunk task, and is not asserted here.
TEST(PikHierarchyTruth, ReachLabFollowsTheTwistOfTheBox) {
  const MotionErrors& e = run("imaginary-box", ik::PikHierarchy::ReachLab);
  EXPECT_EQ(e.invalid_postures, 0);
  EXPECT_LT(worstMm(e, ComparedPoint::ShoulderLeft, ComparedPoint::ShoulderRight), 30.0);
  EXPECT_LT(rmsMm(e, ComparedPoint::Head), 25.0);
  EXPECT_LT(1e3 * e.wrist_goal_reachable.rmse(), 1.0);
  EXPECT_GT(e.max_thorax_twist, 0.4);  // the performer turns its chest by up to 40° (0.70 rad)
  EXPECT_LT(run("imaginary-box", ik::PikHierarchy::Paper).max_thorax_twist, 0.1);
}

// The phone call of hands-cross-face puts the right hand on the cheek, 152° of elbow flexion.
// With the elbow stopping at 143° the wrist task bought the rest with a 15° thorax twist and a
// lateral S-curve: shoulders 41.3 / 29.7 mm RMS over the clip, 75 / 56 mm in those frames.
// Issue 10 asks for 30 mm; with the 155° anatomical limit it measured 26.0 / 19.8.
TEST(PikHierarchyTruth, ReachLabTakesTheHandToTheCheekWithTheElbow) {
  const MotionErrors& e = run("hands-cross-face", ik::PikHierarchy::ReachLab);
  EXPECT_LT(worstMm(e, ComparedPoint::ShoulderLeft, ComparedPoint::ShoulderRight), 30.0);
  EXPECT_LT(1e3 * e.wrist_goal_reachable.rmse(), 1.0);
}

// On every motion ReachLab keeps the reachable wrists on their goals (issue 10: ≤ 1 mm), the
// head within a millimetre of the paper's stack or closer, and the shoulders within issue 10's
// 30 mm; no farther than the paper's (+10 mm of slack: far-lateral-reach's right shoulder is
// 26.1 mm on the legged body against the paper's 17.3 and the virtual foot's 18.9, because a
// third of its wrist goals lie beyond the clicked arm and the rest is asked of the shoulder, where
// the virtual foot leant the trunk; its CoM 29.8 -> 5.2 and pelvis 26.5 -> 8.0 mm; 2026-12-24),
// except on hands-cross-face, where the
// performer raises an arm to the face without any shrug (its shoulders stay where the rigid
// thorax has them: paper 0.4 mm) while ReachLab's clavicle rises with the arm as people's do
// (20 mm). Elbows within issue 10's 60 mm where no elbow observation is needed (the box, the
// elbow sweep and the hands crossing at the face move the elbow independently of the hands:
// with true wrist goals and no elbow cue, hands-cross-face measured 88 / 137 mm, the paper's
// stack 90 / 135).
TEST(PikHierarchyTruth, ReachLabIsNoWorseThanThePaperOnAnyMotion) {
  for (const std::string& motion : pipeline::builtinMotionNames()) {
    const MotionErrors& paper = run(motion, ik::PikHierarchy::Paper);
    const MotionErrors& ours = run(motion, ik::PikHierarchy::ReachLab);
    EXPECT_EQ(ours.invalid_postures, 0) << motion;
    EXPECT_LT(1e3 * ours.wrist_goal_reachable.rmse(), 1.0) << motion;
    EXPECT_LT(rmsMm(ours, ComparedPoint::Head), rmsMm(paper, ComparedPoint::Head) + 1.0) << motion;
    EXPECT_LT(rmsMm(ours, ComparedPoint::Head), 25.0) << motion;
    const double shoulders = worstMm(ours, ComparedPoint::ShoulderLeft, ComparedPoint::ShoulderRight);
    EXPECT_LT(shoulders, 30.0) << motion;
    if (motion != "hands-cross-face") {
      EXPECT_LT(shoulders, worstMm(paper, ComparedPoint::ShoulderLeft, ComparedPoint::ShoulderRight) + 10.0)
          << motion;
    }
    if (motion != "imaginary-box" && motion != "elbow-sweep" && motion != "hands-cross-face") {
      EXPECT_LT(worstMm(ours, ComparedPoint::ElbowLeft, ComparedPoint::ElbowRight), 60.0) << motion;
    }
  }
}

}  // namespace
}  // namespace reachlab
