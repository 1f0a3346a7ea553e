// The bones the views draw between joint centres, in one list shared by the stereo overlays
// and the 3D view, with the body part each bone belongs to (for collision colouring).
#pragma once

#include <array>
#include <cstddef>
#include <utility>

#include "reachlab/ik/joints.h"

namespace reachlab::widgets {

struct Bone {
  ik::Joint from;
  ik::Joint to;
};

inline constexpr std::size_t kBoneCount = 10;
inline constexpr std::array<Bone, kBoneCount> kBones = {{
    {ik::Joint::Foot, ik::Joint::Back},
    {ik::Joint::Back, ik::Joint::Thorax},
    {ik::Joint::Thorax, ik::Joint::Neck},
    {ik::Joint::Neck, ik::Joint::Head},
    {ik::Joint::Neck, ik::Joint::ShoulderLeft},
    {ik::Joint::Neck, ik::Joint::ShoulderRight},
    {ik::Joint::ShoulderLeft, ik::Joint::ElbowLeft},
    {ik::Joint::ShoulderRight, ik::Joint::ElbowRight},
    {ik::Joint::ElbowLeft, ik::Joint::WristLeft},
    {ik::Joint::ElbowRight, ik::Joint::WristRight},
}};

}  // namespace reachlab::widgets
