// Effector tracking for vision: 2D labelling of skin blobs from predicted hypotheses (after
// Varona et al. 2005) and a constant-velocity Kalman filter per effector in 3D. Paper §4.
#pragma once

#include <Eigen/Core>
#include <array>
#include <vector>

#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/vision_result.h"

namespace reachlab::pipeline {

// Constant-velocity Kalman filter on a 3D point: state [p, v] (metres, metres/second),
// white-acceleration process noise. Fixed-size: never allocates.
class EffectorKalman {
 public:
  using Vector6 = Eigen::Matrix<double, 6, 1>;
  using Matrix6 = Eigen::Matrix<double, 6, 6>;

  void configure(double process_noise_accel, double measurement_noise_m);
  void initialise(const Eigen::Vector3d& p_W);
  // Propagates by dt seconds (dt <= 0 leaves the state as it is).
  void predict(double dt);
  // Squared Mahalanobis distance of a measurement to the predicted position; the second form
  // with the measurement covariance `R` instead of the configured isotropic noise.
  double mahalanobis2(const Eigen::Vector3d& z_W) const;
  double mahalanobis2(const Eigen::Vector3d& z_W, const Eigen::Matrix3d& R) const;
  // `noise_scale` multiplies the measurement's standard deviation (a measurement from a split
  // blob is less sure than one from a blob of its own).
  void update(const Eigen::Vector3d& z_W, double noise_scale = 1.0);
  // With the measurement covariance `R` (metres^2): a measurement sure across the viewing
  // ray and unsure along it.
  void update(const Eigen::Vector3d& z_W, const Eigen::Matrix3d& R);
  // A measurement of one view only: the effector lies on the viewing ray through `origin_W`
  // along the unit `direction_W`, which fixes the two position components across the ray (the
  // configured noise each) and says nothing along it (the depth stays the prediction's). The
  // squared Mahalanobis distance of the ray to the predicted position (2 degrees of freedom),
  // and the update.
  double mahalanobis2AcrossRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W) const;
  void updateAcrossRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W);
  // The velocity along the unit `direction_W` set to zero (the position is not extrapolated that
  // way; the covariance is left as it is).
  void stopAlong(const Eigen::Vector3d& direction_W);
  double measurementVariance() const { return m_r2; }

  bool initialised() const { return m_initialised; }
  Eigen::Vector3d position() const { return m_x.head<3>(); }
  Eigen::Vector3d velocity() const { return m_x.tail<3>(); }
  Eigen::Matrix3d positionCovariance() const { return m_P.topLeftCorner<3, 3>(); }
  void dampVelocity(double factor) { m_x.tail<3>() *= factor; }

 private:
  // The across-ray measurement's innovation and its covariance (see updateAcrossRay).
  struct AcrossRay {
    Eigen::Matrix<double, 3, 2> E;  // unit directions across the ray
    Eigen::Vector2d y;              // the ray's offset from the predicted position, along E
    Eigen::Matrix2d S;
  };
  AcrossRay acrossRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W) const;

  Vector6 m_x = Vector6::Zero();
  Matrix6 m_P = Matrix6::Identity();
  double m_q = 30.0;
  double m_r2 = 0.006 * 0.006;
  bool m_initialised = false;
};

// A 2D hypothesis of one effector in one image: where it is expected and how large it is.
struct Hypothesis2D {
  bool valid = false;
  cv::Point2d predicted_px;
  double area_px = 0.0;
};

// Result of labelling one image: blob index per effector (-1: none) and which effectors sit
// in a blob shared with another effector (merged: occluded).
struct Labelling2D {
  std::array<int, kEffectorCount> blob{-1, -1, -1};
  std::array<bool, kEffectorCount> merged{};
};

// Labels the blobs of one image by the hypotheses: the joint assignment (each effector to a
// blob or to nothing; several effectors may share one blob when it is large enough for
// them) of least cost, where the cost adds the squared normalised distance to the prediction
// and the squared log ratio of the blob area to the area expected. Exhaustive over at most
// (max_blobs + 1)^3 assignments; no allocation. A hypothesis left without a blob whose
// prediction lies inside the moment ellipse of a blob another effector holds is put in that
// blob as merged (hidden behind it). Writes the labels into the blobs too.
Labelling2D labelBlobs(const std::array<Hypothesis2D, kEffectorCount>& hypotheses,
                       std::vector<SkinBlob>& blobs, const Tracking2DSettings& settings, int image_width);

}  // namespace reachlab::pipeline
