// The 3D view of the workspace: floor, the two cameras as frusta, the skeleton of each
// solver (and the ground truth), the effector goals. Two views can share one camera, so the
// side-by-side comparison turns and zooms both at once.
#pragma once

#include <QWidget>
#include <array>
#include <memory>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/joints.h"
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
  void setCaption(const QString& text);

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

 private:
  friend struct SceneViewAccess;
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace reachlab::widgets
