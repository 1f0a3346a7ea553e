// Reach tagging of wrist samples (reachable / unreachable / collision), the reach cloud and
// its voxel envelope accumulated over a session, and the summary against product targets.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "reachlab/ik/collision.h"
#include "reachlab/ik/goals.h"
#include "reachlab/ik/posture.h"
#include "reachlab/ik/scene.h"

namespace reachlab::ik {

enum class ReachTag : int { Reachable = 0, Unreachable = 1, Collision = 2 };
inline constexpr std::size_t kReachTagCount = 3;

constexpr std::string_view reachTagName(ReachTag tag) {
  constexpr std::array<std::string_view, kReachTagCount> names = {"reachable", "unreachable", "collision"};
  return names[static_cast<std::size_t>(tag)];
}

struct ReachSettings {
  double residual_threshold = 0.01;  // wrist IK residual above this: unreachable (ALGORITHMS §5)
  double voxel_size = 0.02;          // envelope voxel edge
  double target_tolerance = 0.03;    // a wrist within target radius + this reaches the target
};

// One wrist of one solver on one frame. position_W is the wrist goal (the observed hand);
// achieved_W is where the solver's posture put the wrist.
struct ReachSample {
  bool valid = false;  // false when this wrist had no goal or the solver no posture this frame
  Side hand = Side::Left;
  SolverKind solver = SolverKind::Analytic;
  ReachTag tag = ReachTag::Unreachable;
  std::int64_t frame = 0;
  Eigen::Vector3d position_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d achieved_W = Eigen::Vector3d::Zero();
  double residual = 0.0;        // ‖achieved_W − position_W‖, metres
  bool collision_free = false;  // no body part touched an obstacle in this posture
};

// Both wrists of both solvers for one frame (indexed by Side).
struct FrameReach {
  std::array<ReachSample, 2> analytic{};
  std::array<ReachSample, 2> numeric{};
};

// Tags one wrist: collision if any body part touches an obstacle, else unreachable if the
// residual exceeds the threshold, else reachable. Never throws, never allocates.
ReachSample tagWrist(const Posture& posture, const EffectorGoals& goals, Side hand,
                     const CollisionReport& collision, const ReachSettings& settings,
                     std::int64_t frame) noexcept;

struct TagCounts {
  std::array<std::uint32_t, kReachTagCount> count{};
  std::uint32_t& operator[](ReachTag tag) { return count[static_cast<std::size_t>(tag)]; }
  std::uint32_t operator[](ReachTag tag) const { return count[static_cast<std::size_t>(tag)]; }
  std::uint64_t total() const { return std::uint64_t{count[0]} + count[1] + count[2]; }
};

// Sparse voxel grid (open addressing on the integer voxel index) with per-tag counts. Adding a
// sample is O(1) and allocates only when the table doubles.
class VoxelEnvelope {
 public:
  explicit VoxelEnvelope(double voxel_size = 0.02, std::size_t expected_voxels = 1 << 14);

  struct Voxel {
    std::array<std::int32_t, 3> index{};  // floor(p / voxel_size) per axis
    TagCounts counts;
  };

  void add(const Eigen::Vector3d& p_W, ReachTag tag);  // non-finite points are ignored
  void clear();
  double voxelSize() const { return voxel_size_; }
  std::size_t voxelCount() const { return used_; }
  std::size_t voxelCount(ReachTag tag) const;  // voxels holding at least one sample of the tag
  double volume(ReachTag tag) const;           // voxelCount(tag) × voxel_size³, m³
  TagCounts countsAt(const Eigen::Vector3d& p_W) const;
  Eigen::Vector3d centre(const Voxel& voxel) const;
  std::vector<Voxel> voxels() const;  // occupied voxels, sorted by index (for export and display)

 private:
  struct Slot {
    std::uint64_t key = 0;  // 0 = empty
    Voxel voxel;
  };
  std::uint64_t keyOf(const Eigen::Vector3d& p_W, std::array<std::int32_t, 3>& index) const;
  std::size_t find(std::uint64_t key) const;
  void grow();

  double voxel_size_;
  std::vector<Slot> slots_;
  std::size_t used_ = 0;
};

// Every valid sample of one session (one solver, or both — the caller chooses), plus its
// envelope. Capacity is reserved up front; add() allocates only past it.
class ReachCloud {
 public:
  explicit ReachCloud(const ReachSettings& settings = {}, std::size_t expected_samples = 1 << 16);
  void add(const ReachSample& sample);  // invalid samples are ignored
  void clear();
  const std::vector<ReachSample>& samples() const { return samples_; }
  const VoxelEnvelope& envelope() const { return envelope_; }
  const ReachSettings& settings() const { return settings_; }
  TagCounts sampleCounts() const { return counts_; }

 private:
  ReachSettings settings_;
  std::vector<ReachSample> samples_;
  VoxelEnvelope envelope_;
  TagCounts counts_;
};

struct TargetReach {
  std::string name;
  bool reached = false;  // a reachable (residual below threshold, collision-free) sample in the zone
  // The best sample in the zone (reachable with the smallest residual; else the one with the
  // smallest residual of any tag). Meaningful when samples_in_zone > 0.
  Side hand = Side::Left;
  SolverKind solver = SolverKind::Analytic;
  ReachTag best_tag = ReachTag::Unreachable;
  double best_residual = 0.0;
  bool collision_free = false;
  std::int64_t first_reached_frame = -1;
  std::uint32_t samples_in_zone = 0;
  TagCounts zone_counts;                                              // per tag, samples in the zone
  std::array<bool, 2> reached_by{};                                   // per Side
  double closest_distance = std::numeric_limits<double>::infinity();  // any sample to the target centre
};

struct ReachSummary {
  TagCounts sample_counts;
  std::size_t voxel_count = 0;
  std::array<std::size_t, kReachTagCount> voxels_with_tag{};
  double reachable_volume_m3 = 0.0;
  double voxel_size = 0.0;
  std::vector<TargetReach> targets;
};

ReachSummary summarizeReach(const ReachCloud& cloud, const std::vector<ProductTarget>& targets);

}  // namespace reachlab::ik
