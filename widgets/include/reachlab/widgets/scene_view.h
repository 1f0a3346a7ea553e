// The 3D view of the workspace: floor, the two cameras as frusta, the skeleton of each
// solver (and the ground truth), the effector goals, obstacles (editable with a box widget)
// and product targets, the reach cloud and its voxel envelope. Two views can share one
// camera, so the side-by-side comparison turns and zooms both at once.
#pragma once

#include <QWidget>
#include <array>
#include <memory>
#include <vector>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/joints.h"
#include "reachlab/ik/reach.h"
#include "reachlab/ik/scene.h"
#include "reachlab/pipeline/stereo_calibration.h"
#include "reachlab/widgets/skeleton_bones.h"

namespace reachlab::widgets {

enum class SkeletonSlot : int { Analytic = 0, Numeric = 1, Truth = 2 };
inline constexpr int kSkeletonSlotCount = 3;

class SceneView : public QWidget {
  Q_OBJECT
 public:
  explicit SceneView(const QString& title, QWidget* parent = nullptr);
  ~SceneView() override;

  void setCalibration(const pipeline::StereoCalibration& calib);  // draws both camera frusta
  // Joint centres in the world frame (metres, ik::Joint order); shows the skeleton.
  void setSkeleton(SkeletonSlot slot, const std::array<Eigen::Vector3d, ik::kJointCount>& p_W);
  void setSkeletonVisible(SkeletonSlot slot, bool visible);
  // Bones flagged true are drawn in the collision colour.
  void setSkeletonHighlight(SkeletonSlot slot, const std::array<bool, kBoneCount>& highlighted);
  void setGoals(const ik::EffectorGoals& goals);  // small spheres at the 3D goals (absent: hidden)
  void setCaption(const QString& text);           // shown after the title, e.g. the frame number
  void setTitle(const QString& title);            // what the view shows (it changes with the layout)

  // Obstacles: boxes and meshes at their poses. Rebuilds the obstacle actors.
  void setObstacles(const std::vector<ik::Obstacle>& obstacles);
  // Per obstacle (index as in setObstacles): drawn in the collision colour when true.
  void setObstaclesColliding(const std::vector<bool>& colliding);
  // The obstacle the box widget edits (-1: none). Edits are reported by obstacleEdited.
  void setEditedObstacle(int index);
  int editedObstacle() const;
  void setTargets(const std::vector<ik::ProductTarget>& targets);
  // Per target: true when reached (green), else amber.
  void setTargetsReached(const std::vector<bool>& reached);
  // Reach cloud: adds points at the samples' wrist goals, coloured by tag.
  void addReachSamples(const std::vector<ik::ReachSample>& samples);
  void clearReachCloud();
  void setReachCloudVisible(bool visible);
  // The surface around the envelope's voxels holding at least one sample of `tag`.
  void setEnvelope(const ik::VoxelEnvelope& envelope, ik::ReachTag tag = ik::ReachTag::Reachable);
  void setEnvelopeVisible(bool visible);

  // This view renders through `other`'s camera; interacting with either re-renders both.
  void shareCameraWith(SceneView& other);
  void resetCamera();  // the default viewpoint: front-left of the subject, looking at the chest
  void render();

  // For tests.
  bool skeletonVisible(SkeletonSlot slot) const;
  int highlightedBoneCount(SkeletonSlot slot) const;
  int visibleGoalCount() const;
  int cameraFrustumCount() const;
  int visibleActorCount() const;
  int obstacleActorCount() const;
  int collidingObstacleCount() const;
  int reachPointCount() const;
  int envelopeTriangleCount() const;
  // Applies a transform to the edited obstacle as a drag of the box widget would (tests).
  void simulateWidgetEdit(const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& size);

 signals:
  // The box widget moved, rotated or resized obstacle `index`; `obstacle` is its new value.
  void obstacleEdited(int index, const reachlab::ik::Obstacle& obstacle);

 private:
  friend struct SceneViewAccess;
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace reachlab::widgets
