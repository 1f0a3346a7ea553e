// Where the stereo pair's silhouette centroid lies for a body posture, against where its mass is.
// Vision's CoG is the two silhouettes' centroids triangulated: it weighs the body by its image
// area, not its mass. An arm raised sideways is thin and light but large in the image, so the
// centroid moves 2-4 cm further toward it than the CoM does. Drawing the model's own silhouette
// in both views and triangulating its centroid the same way gives that bias for the posture;
// the pipeline takes it off the measured CoG before the solvers balance on it. Along the line of
// sight the pair measures the centroid's depth from the two silhouettes' disparity, and a body
// that bends toward the cameras moves it far ahead of the mass: the thighs of a squat, the
// trunk of a bow (squat-pick and bend-low-shelf: 21-23 cm at the bottom, the CoM over the feet).
// The whole drawn body's depth bias takes that off too.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "reachlab/ik/body_geometry.h"
#include "reachlab/ik/body_mass.h"
#include "reachlab/ik/posture.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"

namespace reachlab::pipeline {

// Which parts of the bias centroidBias draws.
enum class CentroidBiasParts {
  // Across the line of sight, the arms' share alone (their image area against their mass).
  ArmsAcrossSight,
  // That, and along the line of sight the whole silhouette's centroid depth against the CoM's.
  ArmsAcrossAndBodyDepth,
};

class SilhouetteCentroidModel {
 public:
  // Draws at 1/`downscale` of the calibration's image size (4: 160x120 for 640x480). Allocates
  // its masks here, never in centroidBias. Throws std::invalid_argument for a downscale outside
  // [1, 16]. A calibration without an image size gives a model that never knows the bias.
  SilhouetteCentroidModel(const StereoCalibration& calib, const ik::BodySizes& sizes, int downscale = 4);

  // The triangulated centroid of the posture's silhouette in both views minus the posture's CoM
  // (com_W), metres, world frame. Across the line of sight from the pair: the arms' share of it
  // (their image area against their mass, relative to the armless body, whose centroid is taken
  // as its mass centre). Along it (with ArmsAcrossAndBodyDepth, else 0): the whole drawn body's
  // centroid depth minus the CoM's. nullopt when the posture is invalid or its silhouette leaves
  // no pixel in a view. Parts outside the image are clipped as the camera clips them. No
  // allocation.
  std::optional<Eigen::Vector3d> centroidBias(const ik::Posture& posture, CentroidBiasParts parts);

  // The centroid in pixels (full resolution) of the posture's silhouette in view 0 (left) or 1,
  // as drawn by the last centroidBias call; for tests.
  const Eigen::Vector2d& lastCentroidPx(int view) const { return m_centroid_px[view]; }

 private:
  void clear();
  void drawCapsule(int view, const Eigen::Vector3d& a, const Eigen::Vector3d& b, double radius);
  // The trunk's frontal silhouette: the quadrilateral of the hips and shoulders, widened.
  void drawQuad(int view, const std::array<Eigen::Vector3d, 4>& corners_W, double widen);
  Eigen::Vector2d toMask(int view, const Eigen::Vector3d& p_W) const;  // NaN behind the camera
  bool centroid(int view, Eigen::Vector2d& px);
  // Both views' mask centroids triangulated (m_centroid_px set); nullopt without pixels.
  std::optional<Eigen::Vector3d> triangulatedCentroid();

  StereoCalibration m_calib;
  ik::BodySizes m_sizes;
  double m_arm_mass = ik::SegmentMasses{}.arm;  // each arm's share of the body mass
  int m_scale = 4;
  int m_width = 0, m_height = 0;
  std::array<std::vector<std::uint8_t>, 2> m_mask;
  std::array<Eigen::Vector2d, 2> m_centroid_px{};
};

}  // namespace reachlab::pipeline
