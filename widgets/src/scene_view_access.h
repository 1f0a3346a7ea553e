// What the tests inspect in a SceneView (actors, counts, the camera's projection), kept out of
// its public header: SceneView makes this struct a friend. Tests reach it through the widgets'
// private include folder (tests/CMakeLists.txt).
#pragma once

#include <Eigen/Geometry>

#include "reachlab/widgets/scene_view.h"

namespace reachlab::widgets {

struct SceneViewAccess {
  static bool skeletonVisible(const SceneView& view, SkeletonSlot slot);
  static int highlightedBoneCount(const SceneView& view, SkeletonSlot slot);
  static int visibleGoalCount(const SceneView& view);  // head, wrists, CoG
  static int visibleElbowGoalCount(const SceneView& view);
  // Where `p_W` appears in the view: (0, 0) bottom-left, (1, 1) top-right of the viewport.
  static Eigen::Vector2d viewportPosition(const SceneView& view, const Eigen::Vector3d& p_W);
  static double elbowGoalOpacity(const SceneView& view, int side);  // 0 = left, 1 = right
  static int cameraFrustumCount(const SceneView& view);
  static int visibleActorCount(const SceneView& view);
  static int obstacleActorCount(const SceneView& view);
  static int collidingObstacleCount(const SceneView& view);
  static int reachPointCount(const SceneView& view);
  static int envelopeTriangleCount(const SceneView& view);
  static int predictedCubeCount(const SceneView& view);  // voxel style: cubes drawn (0 when hidden)
  static int predictedSurfaceTriangleCount(
      const SceneView& view);  // surface style: triangles drawn (0 when hidden)
  // Applies a transform to the edited obstacle as a drag of the box widget would.
  static void simulateWidgetEdit(SceneView& view, const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& size);
};

}  // namespace reachlab::widgets
