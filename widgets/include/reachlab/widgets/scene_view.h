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
#include "reachlab/ik/reach_prediction.h"
#include "reachlab/ik/scene.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/widgets/skeleton_bones.h"

namespace reachlab::widgets {

enum class SkeletonSlot : int { Analytic = 0, Numeric = 1, Truth = 2 };
// How the predicted reach envelope is drawn: a surface around its reachable grid points, or a
// cube per point coloured by the RULA action level of the posture that reaches it.
enum class EnvelopeStyle : int { Surface = 0, Voxels = 1 };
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
  // Small spheres at the 3D goals (absent: hidden); the elbow goals (silhouette cue) as opaque
  // as they are confident, with the confidence beside them.
  void setGoals(const ik::EffectorGoals& goals);
  void setElbowCueVisible(bool visible);  // the elbow goals' layer (shown by default)
  void setCaption(const QString& text);   // shown after the title, e.g. the frame number
  void setTitle(const QString& title);    // what the view shows (it changes with the layout)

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

  // The predicted reach envelope (ik::ReachPredictor::predictGrid) beside the measured cloud;
  // an empty grid hides it. Shown by default once set.
  void setPredictedEnvelope(const ik::ReachGridResult& grid);
  void clearPredictedEnvelope();
  void setPredictedEnvelopeStyle(EnvelopeStyle style);
  void setPredictedEnvelopeVisible(bool visible);
  EnvelopeStyle predictedEnvelopeStyle() const;

  // This view renders through `other`'s camera; interacting with either re-renders both.
  void shareCameraWith(SceneView& other);
  // The default viewpoint: front-left of the subject, aimed at the body (the skeleton shown,
  // else a standing subject at the origin) and backed off so the body and its reach fit this
  // view's shape. Until the user turns or zooms, a resized view (side by side) is framed again.
  void resetCamera();
  void render();

 signals:
  // The box widget moved, rotated or resized obstacle `index`; `obstacle` is its new value.
  void obstacleEdited(int index, const reachlab::ik::Obstacle& obstacle);

 protected:
  void resizeEvent(QResizeEvent* event) override;

 private:
  void setGoalsElbows(const ik::EffectorGoals& goals);
  friend struct SceneViewAccess;  // what the tests inspect (widgets/src/scene_view_access.h)
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace reachlab::widgets
