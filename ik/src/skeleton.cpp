#include "reachlab/ik/skeleton.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <sstream>
#include <string>
#include <utility>

#include "reachlab/ik/legs.h"

namespace reachlab::ik {
namespace {

bool isFinite(const Eigen::Vector3d& v) {
  return v.allFinite();
}

std::string describeLength(const char* what, double length) {
  std::ostringstream out;
  out << what << " of " << std::round(length * 1000.0) / 10.0 << " cm";
  return out.str();
}

// Empty when the left and right `what`s are alike within `max_ratio`; otherwise the message
// naming both lengths (arms and legs are checked alike).
std::string leftRightMismatch(const char* what, const std::array<double, 2>& lengths, double max_ratio) {
  const double ratio = std::max(lengths[0], lengths[1]) / std::min(lengths[0], lengths[1]);
  if (ratio <= max_ratio) return {};
  std::ostringstream out;
  out << "the left and right " << what << "s differ too much (" << describeLength("left", lengths[0]) << ", "
      << describeLength("right", lengths[1]) << "; allowed ratio " << max_ratio << ")";
  return out.str();
}

// The legs of a skeleton whose trunk and arms are built (rest back, shoulders, height): hips hung
// from the back joint, thighs and shanks from clicked knees/ankles or the height, the rest knee
// by two-bone geometry (toward the clicked knee, or forward). Returns an error message naming
// the leg segment, or empty.
std::string buildLegs(const CalibrationJoints& joints, const SkeletonOptions& options, Skeleton& skeleton) {
  const double height = skeleton.subject_height;
  auto& rest = skeleton.rest_W;
  const Eigen::Vector3d& back = rest[index(Joint::Back)];
  // The hips lie across the calibration lateral direction (the shoulder line, horizontal).
  Eigen::Vector3d left = rest[index(Joint::ShoulderLeft)] - rest[index(Joint::ShoulderRight)];
  left.z() = 0.0;
  left.normalize();
  const Eigen::Vector3d forward = left.cross(Eigen::Vector3d::UnitZ());
  const std::array<const char*, 2> side_name = {"left", "right"};
  std::array<Eigen::Vector3d, 2> knee_hint;
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const Eigen::Vector3d hip = restHipCentre(back, left, height, side, options);
    const std::optional<Eigen::Vector3d>& knee = joints.knee_W[s];
    const Eigen::Vector3d below = knee ? *knee : hip;
    const Eigen::Vector3d ankle =
        joints.ankle_W[s] ? *joints.ankle_W[s]
                          : Eigen::Vector3d(below.x(), below.y(), options.ankle_height_ratio * height);
    double thigh = (options.hip_height_ratio - options.knee_height_ratio) * height;
    double shank = (options.knee_height_ratio - options.ankle_height_ratio) * height;
    const double reach = (ankle - hip).norm() / 0.9995;  // what solveLeg reaches without pulling in
    if (knee) {
      thigh = joints.thigh_length[s] ? *joints.thigh_length[s] : (*knee - hip).norm();
      shank = joints.shank_length[s] ? *joints.shank_length[s] : (ankle - *knee).norm();
    } else if (reach > thigh + shank) {
      // Longer legs than the proportions say: both segments lengthened until the leg is straight.
      const double scale = reach / (thigh + shank);
      thigh *= scale;
      shank *= scale;
    }
    for (const auto& [what, length] : {std::pair{"thigh", thigh}, std::pair{"shank", shank}}) {
      if (!(length >= options.min_leg_segment_length && length <= options.max_leg_segment_length)) {
        std::ostringstream out;
        out << "a " << side_name[s] << " " << describeLength(what, length) << " is implausible (expected "
            << options.min_leg_segment_length * 100 << " to " << options.max_leg_segment_length * 100
            << " cm): check the clicks on that leg";
        return out.str();
      }
    }
    skeleton.thigh_length[s] = thigh;
    skeleton.shank_length[s] = shank;
    rest[index(hipOf(side))] = hip;
    rest[index(ankleOf(side))] = ankle;
    knee_hint[s] = knee ? Eigen::Vector3d(*knee - hip) : forward;
  }
  for (const auto& [what, lengths] :
       {std::pair{"thigh", skeleton.thigh_length}, std::pair{"shank", skeleton.shank_length}}) {
    if (std::string error = leftRightMismatch(what, lengths, options.max_left_right_ratio); !error.empty())
      return error;
  }
  if (options.average_left_right) {
    const double thigh = 0.5 * (skeleton.thigh_length[0] + skeleton.thigh_length[1]);
    const double shank = 0.5 * (skeleton.shank_length[0] + skeleton.shank_length[1]);
    skeleton.thigh_length = {thigh, thigh};
    skeleton.shank_length = {shank, shank};
  }
  // The rest knee from the (possibly averaged) lengths, so the rest legs agree with them; an
  // ankle the averaged leg cannot reach comes up along hip → ankle.
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    const LegChain leg = solveLeg(rest[index(hipOf(side))], rest[index(ankleOf(side))],
                                  skeleton.thigh_length[s], skeleton.shank_length[s], knee_hint[s]);
    rest[index(kneeOf(side))] = leg.knee;
    rest[index(ankleOf(side))] = leg.ankle;
  }
  skeleton.hip_width = (rest[index(Joint::HipLeft)] - rest[index(Joint::HipRight)]).norm();
  return {};
}

}  // namespace

Eigen::Vector3d restHipCentre(const Eigen::Vector3d& back, const Eigen::Vector3d& left, double height,
                              Side side, const SkeletonOptions& options) {
  const double sign = side == Side::Left ? 1.0 : -1.0;
  return back + sign * options.hip_half_width_ratio * height * left -
         std::max(0.03, options.back_height_ratio - options.hip_height_ratio) * height *
             Eigen::Vector3d::UnitZ();
}

namespace {

// A click that is not a finite position, or a typed height out of range: what is wrong, or "".
std::string clickedJointsProblem(const CalibrationJoints& joints) {
  const std::array<std::pair<const char*, const Eigen::Vector3d*>, 6> clicked = {{
      {"left shoulder", &joints.shoulder_left_W},
      {"right shoulder", &joints.shoulder_right_W},
      {"left elbow", &joints.elbow_left_W},
      {"right elbow", &joints.elbow_right_W},
      {"left wrist", &joints.wrist_left_W},
      {"right wrist", &joints.wrist_right_W},
  }};
  for (const auto& [name, position] : clicked) {
    if (!isFinite(*position)) {
      return std::string("the ") + name + " position is not a finite number";
    }
  }
  if ((joints.back_W && !isFinite(*joints.back_W)) || (joints.head_W && !isFinite(*joints.head_W))) {
    return "the back or head position is not a finite number";
  }
  for (int s = 0; s < 2; ++s) {
    const char* side = s == 0 ? "left" : "right";
    for (const auto& [what, click] :
         {std::pair{"knee", &joints.knee_W[s]}, std::pair{"ankle", &joints.ankle_W[s]}})
      if (*click && !isFinite(**click)) {
        return std::string("the ") + side + " " + what + " position is not a finite number";
      }
  }
  if (joints.subject_height && !(std::isfinite(*joints.subject_height) && *joints.subject_height > 1.0 &&
                                 *joints.subject_height < 2.5)) {
    return "the subject height must be between 1.0 m and 2.5 m";
  }

  return {};
}

// Shoulder width and arm segment lengths from the clicks, checked and (optionally) averaged
// left/right: what is wrong, or "".
std::string armLengths(const CalibrationJoints& joints, const SkeletonOptions& options, Skeleton& skeleton) {
  const Eigen::Vector3d& sl = joints.shoulder_left_W;
  const Eigen::Vector3d& sr = joints.shoulder_right_W;
  skeleton.shoulder_width = (sl - sr).norm();
  if (skeleton.shoulder_width < 0.15 || skeleton.shoulder_width > 0.70) {
    return describeLength("a shoulder width", skeleton.shoulder_width) +
           " is implausible (expected 15 to 70 cm)";
  }
  if (sl.y() <= sr.y()) {
    return "the left shoulder is not on the subject's left (+y) of the right one: were left and right "
           "swapped?";
  }

  const std::array<const Eigen::Vector3d*, 2> shoulder = {&sl, &sr};
  const std::array<const Eigen::Vector3d*, 2> elbow = {&joints.elbow_left_W, &joints.elbow_right_W};
  const std::array<const Eigen::Vector3d*, 2> wrist = {&joints.wrist_left_W, &joints.wrist_right_W};
  const std::array<const char*, 2> side_name = {"left", "right"};
  for (int s = 0; s < 2; ++s) {
    skeleton.upper_arm_length[s] = (*elbow[s] - *shoulder[s]).norm();
    skeleton.forearm_length[s] = (*wrist[s] - *elbow[s]).norm();
    for (const auto& [what, length] : {std::pair{"upper arm", skeleton.upper_arm_length[s]},
                                       std::pair{"forearm", skeleton.forearm_length[s]}}) {
      if (length < options.min_segment_length || length > options.max_segment_length) {
        std::ostringstream out;
        out << "a " << side_name[s] << " " << describeLength(what, length) << " is implausible (expected "
            << options.min_segment_length * 100 << " to " << options.max_segment_length * 100
            << " cm): check the clicks on that arm";
        return out.str();
      }
    }
  }
  for (const auto& [what, lengths] :
       {std::pair{"upper arm", skeleton.upper_arm_length}, std::pair{"forearm", skeleton.forearm_length}}) {
    if (std::string error = leftRightMismatch(what, lengths, options.max_left_right_ratio); !error.empty()) {
      return error;
    }
  }
  if (options.average_left_right) {
    const double upper = 0.5 * (skeleton.upper_arm_length[0] + skeleton.upper_arm_length[1]);
    const double fore = 0.5 * (skeleton.forearm_length[0] + skeleton.forearm_length[1]);
    skeleton.upper_arm_length = {upper, upper};
    skeleton.forearm_length = {fore, fore};
  }

  return {};
}

// The height and the rest posture of the trunk and arms (the clicked directions at the skeleton's
// lengths): what is wrong, or "".
std::string placeRest(const CalibrationJoints& joints, const SkeletonOptions& options, Skeleton& skeleton) {
  const Eigen::Vector3d& sl = joints.shoulder_left_W;
  const Eigen::Vector3d& sr = joints.shoulder_right_W;
  const std::array<const Eigen::Vector3d*, 2> shoulder = {&sl, &sr};
  const std::array<const Eigen::Vector3d*, 2> elbow = {&joints.elbow_left_W, &joints.elbow_right_W};
  const std::array<const Eigen::Vector3d*, 2> wrist = {&joints.wrist_left_W, &joints.wrist_right_W};
  const Eigen::Vector3d mid = 0.5 * (sl + sr);
  if (joints.subject_height) {
    skeleton.subject_height = *joints.subject_height;
  } else if (joints.head_W) {
    skeleton.subject_height = joints.head_W->z() / options.head_centre_height_ratio;
  } else {
    skeleton.subject_height = mid.z() / options.mid_shoulder_height_ratio;
  }
  if (!(skeleton.subject_height > 1.0 && skeleton.subject_height < 2.5)) {
    std::ostringstream out;
    out << "the estimated subject height of " << skeleton.subject_height
        << " m is implausible: is the floor at z = 0 in the rig transform? Enter the height instead";
    return out.str();
  }
  const double height = skeleton.subject_height;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d back =
      joints.back_W ? *joints.back_W
                    : Eigen::Vector3d(mid - (options.mid_shoulder_height_ratio - options.back_height_ratio) *
                                                height * up);
  if (back.z() >= mid.z() - 0.1) {
    return "the back joint must lie at least 10 cm below the mid-shoulder point";
  }
  const Eigen::Vector3d foot(back.x(), back.y(), 0.0);
  const Eigen::Vector3d thorax = back + options.thorax_fraction * (mid - back);
  const Eigen::Vector3d head =
      joints.head_W
          ? *joints.head_W
          : Eigen::Vector3d(mid + (options.head_centre_height_ratio - options.mid_shoulder_height_ratio) *
                                      height * up);

  auto& rest = skeleton.rest_W;
  rest[index(Joint::Foot)] = foot;
  rest[index(Joint::Back)] = back;
  rest[index(Joint::Thorax)] = thorax;
  rest[index(Joint::Neck)] = mid;
  rest[index(Joint::Head)] = head;
  for (int s = 0; s < 2; ++s) {
    const Side side = static_cast<Side>(s);
    // Keep the clicked directions but the (possibly averaged) lengths, so that the rest
    // posture agrees with the segment lengths the solvers use.
    const Eigen::Vector3d upper_dir = (*elbow[s] - *shoulder[s]).normalized();
    const Eigen::Vector3d fore_dir = (*wrist[s] - *elbow[s]).normalized();
    rest[index(shoulderOf(side))] = *shoulder[s];
    rest[index(elbowOf(side))] = *shoulder[s] + skeleton.upper_arm_length[s] * upper_dir;
    rest[index(wristOf(side))] = rest[index(elbowOf(side))] + skeleton.forearm_length[s] * fore_dir;
  }
  skeleton.foot_to_back = (back - foot).norm();
  skeleton.back_to_thorax = (thorax - back).norm();
  skeleton.thorax_to_neck = (mid - thorax).norm();
  skeleton.neck_to_head = (head - mid).norm();
  return {};
}

}  // namespace

SkeletonResult buildSkeleton(const CalibrationJoints& joints, const SkeletonOptions& options) {
  SkeletonResult result;
  Skeleton skeleton;
  result.error = clickedJointsProblem(joints);
  if (result.error.empty()) result.error = armLengths(joints, options, skeleton);
  if (result.error.empty()) result.error = placeRest(joints, options, skeleton);
  if (result.error.empty()) result.error = buildLegs(joints, options, skeleton);
  if (result.error.empty()) result.skeleton = skeleton;
  return result;
}

std::string addProportionalLegs(Skeleton& skeleton, const SkeletonOptions& options) {
  Skeleton with_legs = skeleton;
  std::string error = buildLegs(CalibrationJoints{}, options, with_legs);
  if (error.empty()) skeleton = with_legs;
  return error;
}

Skeleton defaultSkeleton(double subject_height) {
  const double h = subject_height;
  const SkeletonOptions proportions;
  CalibrationJoints joints;
  const double shoulder_z = proportions.mid_shoulder_height_ratio * h;
  const double half_width = 0.259 * h / 2.0 - 0.03;  // biacromial breadth minus joint inset
  const double upper = 0.186 * h;
  const double fore = 0.146 * h;
  // Arms hang along the body, slightly abducted so the hands clear the thighs.
  const double abduction = 0.08;
  for (int s = 0; s < 2; ++s) {
    const double sign = s == 0 ? 1.0 : -1.0;
    const Eigen::Vector3d shoulder(0.0, sign * half_width, shoulder_z);
    const Eigen::Vector3d dir(0.0, sign * std::sin(abduction), -std::cos(abduction));
    const Eigen::Vector3d elbow = shoulder + upper * dir;
    const Eigen::Vector3d wrist = elbow + fore * dir;
    (s == 0 ? joints.shoulder_left_W : joints.shoulder_right_W) = shoulder;
    (s == 0 ? joints.elbow_left_W : joints.elbow_right_W) = elbow;
    (s == 0 ? joints.wrist_left_W : joints.wrist_right_W) = wrist;
  }
  joints.subject_height = h;
  SkeletonResult result = buildSkeleton(joints, proportions);
  return *result.skeleton;
}

CalibrationJoints calibrationJointsOf(const Skeleton& skeleton) {
  CalibrationJoints joints;
  joints.shoulder_left_W = skeleton.rest(Joint::ShoulderLeft);
  joints.shoulder_right_W = skeleton.rest(Joint::ShoulderRight);
  joints.elbow_left_W = skeleton.rest(Joint::ElbowLeft);
  joints.elbow_right_W = skeleton.rest(Joint::ElbowRight);
  joints.wrist_left_W = skeleton.rest(Joint::WristLeft);
  joints.wrist_right_W = skeleton.rest(Joint::WristRight);
  joints.back_W = skeleton.rest(Joint::Back);
  joints.head_W = skeleton.rest(Joint::Head);
  joints.subject_height = skeleton.subject_height;
  for (int s = 0; s < 2; ++s) {
    joints.knee_W[s] = skeleton.rest(kneeOf(static_cast<Side>(s)));
    joints.ankle_W[s] = skeleton.rest(ankleOf(static_cast<Side>(s)));
  }
  return joints;
}

}  // namespace reachlab::ik
