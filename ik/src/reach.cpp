#include "reachlab/ik/reach.h"

#include <algorithm>
#include <cmath>

namespace reachlab::ik {
namespace {

constexpr std::int64_t kIndexOffset = std::int64_t{1} << 20;  // ±2^20 voxels per axis
constexpr std::uint64_t kOccupied = std::uint64_t{1} << 63;

std::uint64_t mix(std::uint64_t x) {  // splitmix64 finaliser: spreads neighbouring voxels
  x ^= x >> 30;
  x *= 0xbf58476d1ce4e5b9ULL;
  x ^= x >> 27;
  x *= 0x94d049bb133111ebULL;
  x ^= x >> 31;
  return x;
}

}  // namespace

ReachSample tagWrist(const Posture& posture, const EffectorGoals& goals, Side hand,
                     const CollisionReport& collision, const ReachSettings& settings,
                     std::int64_t frame) noexcept {
  ReachSample sample;
  sample.hand = hand;
  sample.solver = posture.solver;
  sample.frame = frame;
  const auto& goal = hand == Side::Left ? goals.wrist_left_W : goals.wrist_right_W;
  if (!posture.valid || !goal || !goal->allFinite()) return sample;
  const Eigen::Vector3d& achieved = posture.position(wristOf(hand));
  if (!achieved.allFinite()) return sample;
  sample.valid = true;
  sample.position_W = *goal;
  sample.achieved_W = achieved;
  sample.residual = (achieved - *goal).norm();
  sample.collision_free = collision.evaluated && !collision.colliding();
  if (!collision.evaluated || collision.colliding()) {
    // An unchecked posture is never called reachable.
    sample.tag = collision.colliding() ? ReachTag::Collision : ReachTag::Unreachable;
  } else {
    sample.tag = sample.residual > settings.residual_threshold ? ReachTag::Unreachable : ReachTag::Reachable;
  }
  return sample;
}

VoxelEnvelope::VoxelEnvelope(double voxel_size, std::size_t expected_voxels) : voxel_size_(voxel_size) {
  std::size_t capacity = 16;
  while (capacity < 2 * expected_voxels) capacity *= 2;
  slots_.resize(capacity);
}

std::uint64_t VoxelEnvelope::keyOf(const Eigen::Vector3d& p_W, std::array<std::int32_t, 3>& index) const {
  std::uint64_t key = kOccupied;
  for (int i = 0; i < 3; ++i) {
    const double v = std::floor(p_W[i] / voxel_size_);
    if (!(std::abs(v) < static_cast<double>(kIndexOffset))) return 0;
    index[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(v);
    key |= static_cast<std::uint64_t>(static_cast<std::int64_t>(v) + kIndexOffset) << (21 * (2 - i));
  }
  return key;
}

std::size_t VoxelEnvelope::find(std::uint64_t key) const {
  const std::size_t mask = slots_.size() - 1;
  std::size_t i = mix(key) & mask;
  while (slots_[i].key != 0 && slots_[i].key != key) i = (i + 1) & mask;
  return i;
}

void VoxelEnvelope::grow() {
  std::vector<Slot> old(slots_.size() * 2);
  old.swap(slots_);
  for (const Slot& s : old)
    if (s.key != 0) slots_[find(s.key)] = s;
}

void VoxelEnvelope::add(const Eigen::Vector3d& p_W, ReachTag tag) {
  std::array<std::int32_t, 3> index{};
  const std::uint64_t key = keyOf(p_W, index);
  if (key == 0) return;
  if (2 * (used_ + 1) > slots_.size()) grow();
  Slot& slot = slots_[find(key)];
  if (slot.key == 0) {
    slot.key = key;
    slot.voxel = Voxel{index, {}};
    ++used_;
  }
  ++slot.voxel.counts[tag];
}

void VoxelEnvelope::clear() {
  std::fill(slots_.begin(), slots_.end(), Slot{});
  used_ = 0;
}

std::size_t VoxelEnvelope::voxelCount(ReachTag tag) const {
  std::size_t n = 0;
  for (const Slot& s : slots_)
    if (s.key != 0 && s.voxel.counts[tag] > 0) ++n;
  return n;
}

double VoxelEnvelope::volume(ReachTag tag) const {
  return static_cast<double>(voxelCount(tag)) * voxel_size_ * voxel_size_ * voxel_size_;
}

TagCounts VoxelEnvelope::countsAt(const Eigen::Vector3d& p_W) const {
  std::array<std::int32_t, 3> index{};
  const std::uint64_t key = keyOf(p_W, index);
  if (key == 0) return {};
  const Slot& slot = slots_[find(key)];
  return slot.key == key ? slot.voxel.counts : TagCounts{};
}

Eigen::Vector3d VoxelEnvelope::centre(const Voxel& voxel) const {
  return (Eigen::Vector3d(voxel.index[0], voxel.index[1], voxel.index[2]) + Eigen::Vector3d::Constant(0.5)) *
         voxel_size_;
}

std::vector<VoxelEnvelope::Voxel> VoxelEnvelope::voxels() const {
  std::vector<Voxel> out;
  out.reserve(used_);
  for (const Slot& s : slots_)
    if (s.key != 0) out.push_back(s.voxel);
  std::sort(out.begin(), out.end(), [](const Voxel& x, const Voxel& y) { return x.index < y.index; });
  return out;
}

namespace {
// The envelope's table is written when it is made (its memory resident at once), while the
// samples' reserve is touched only as it fills: a long session's sample capacity need not size
// the table. A session's hands visit a few thousand 2 cm voxels; the table doubles past this.
constexpr std::size_t kExpectedVoxels = std::size_t{1} << 15;
}  // namespace

ReachCloud::ReachCloud(const ReachSettings& settings, std::size_t expected_samples)
    : settings_(settings), envelope_(settings.voxel_size, std::min(expected_samples / 4, kExpectedVoxels)) {
  samples_.reserve(expected_samples);
}

void ReachCloud::add(const ReachSample& sample) {
  if (!sample.valid) return;
  samples_.push_back(sample);
  envelope_.add(sample.position_W, sample.tag);
  ++counts_[sample.tag];
}

void ReachCloud::clear() {
  samples_.clear();
  envelope_.clear();
  counts_ = {};
}

ReachSummary summarizeReach(const ReachCloud& cloud, const std::vector<ProductTarget>& targets) {
  const ReachSettings& settings = cloud.settings();
  ReachSummary summary;
  summary.sample_counts = cloud.sampleCounts();
  const VoxelEnvelope& envelope = cloud.envelope();
  summary.voxel_count = envelope.voxelCount();
  for (std::size_t t = 0; t < kReachTagCount; ++t)
    summary.voxels_with_tag[t] = envelope.voxelCount(static_cast<ReachTag>(t));
  summary.reachable_volume_m3 = envelope.volume(ReachTag::Reachable);
  summary.voxel_size = envelope.voxelSize();
  for (const ProductTarget& target : targets) {
    TargetReach reach;
    reach.name = target.name;
    const double zone = target.radius + settings.target_tolerance;
    const ReachSample* best = nullptr;
    auto better = [](const ReachSample& x, const ReachSample* y) {
      if (!y) return true;
      const bool xr = x.tag == ReachTag::Reachable, yr = y->tag == ReachTag::Reachable;
      if (xr != yr) return xr;
      return x.residual < y->residual;
    };
    for (const ReachSample& s : cloud.samples()) {
      const double distance = (s.position_W - target.position_W).norm();
      reach.closest_distance = std::min(reach.closest_distance, distance);
      if (distance > zone) continue;
      ++reach.samples_in_zone;
      ++reach.zone_counts[s.tag];
      if (s.tag == ReachTag::Reachable) {
        reach.reached = true;
        reach.reached_by[static_cast<std::size_t>(s.hand)] = true;
        if (reach.first_reached_frame < 0 || s.frame < reach.first_reached_frame)
          reach.first_reached_frame = s.frame;
      }
      if (better(s, best)) best = &s;
    }
    if (best) {
      reach.hand = best->hand;
      reach.solver = best->solver;
      reach.best_tag = best->tag;
      reach.best_residual = best->residual;
      reach.collision_free = best->collision_free;
    }
    summary.targets.push_back(reach);
  }
  return summary;
}

}  // namespace reachlab::ik
