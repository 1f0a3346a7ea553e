#include "reachlab/pipeline/vision/tracking.h"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <cmath>
#include <limits>

namespace reachlab::pipeline {

void EffectorKalman::configure(double process_noise_accel, double measurement_noise_m) {
  m_q = process_noise_accel;
  m_r2 = measurement_noise_m * measurement_noise_m;
}

void EffectorKalman::initialise(const Eigen::Vector3d& p_W) {
  m_x.setZero();
  m_x.head<3>() = p_W;
  m_P.setZero();
  m_P.topLeftCorner<3, 3>().diagonal().setConstant(m_r2);
  m_P.bottomRightCorner<3, 3>().diagonal().setConstant(1.0);  // (1 m/s)^2: speed unknown
  m_initialised = true;
}

void EffectorKalman::predict(double dt) {
  if (!(dt > 0.0)) return;
  Matrix6 F = Matrix6::Identity();
  F.topRightCorner<3, 3>().diagonal().setConstant(dt);
  Matrix6 Q = Matrix6::Zero();
  const double dt2 = dt * dt, dt3 = dt2 * dt;
  Q.topLeftCorner<3, 3>().diagonal().setConstant(m_q * dt3 / 3.0);
  Q.topRightCorner<3, 3>().diagonal().setConstant(m_q * dt2 / 2.0);
  Q.bottomLeftCorner<3, 3>().diagonal().setConstant(m_q * dt2 / 2.0);
  Q.bottomRightCorner<3, 3>().diagonal().setConstant(m_q * dt);
  m_x = F * m_x;
  m_P = F * m_P * F.transpose() + Q;
}

double EffectorKalman::mahalanobis2(const Eigen::Vector3d& z_W) const {
  return mahalanobis2(z_W, m_r2 * Eigen::Matrix3d::Identity());
}

double EffectorKalman::mahalanobis2(const Eigen::Vector3d& z_W, const Eigen::Matrix3d& R) const {
  const Eigen::Matrix3d S = m_P.topLeftCorner<3, 3>() + R;
  const Eigen::Vector3d y = z_W - m_x.head<3>();
  return y.dot(S.ldlt().solve(y));
}

void EffectorKalman::update(const Eigen::Vector3d& z_W, double noise_scale) {
  update(z_W, noise_scale * noise_scale * m_r2 * Eigen::Matrix3d::Identity());
}

void EffectorKalman::update(const Eigen::Vector3d& z_W, const Eigen::Matrix3d& R) {
  const Eigen::Matrix3d S = m_P.topLeftCorner<3, 3>() + R;
  const Eigen::Matrix<double, 6, 3> PHt = m_P.leftCols<3>();
  const Eigen::Matrix<double, 6, 3> K = PHt * S.inverse();
  m_x += K * (z_W - m_x.head<3>());
  m_P -= K * PHt.transpose();
  m_P = 0.5 * (m_P + m_P.transpose()).eval();
}

EffectorKalman::AcrossRay EffectorKalman::acrossRay(const Eigen::Vector3d& origin_W,
                                                    const Eigen::Vector3d& direction_W) const {
  AcrossRay a;
  const Eigen::Vector3d e1 = direction_W.unitOrthogonal();
  a.E.col(0) = e1;
  a.E.col(1) = direction_W.cross(e1);
  a.y = a.E.transpose() * (origin_W - m_x.head<3>());
  a.S = a.E.transpose() * m_P.topLeftCorner<3, 3>() * a.E + m_r2 * Eigen::Matrix2d::Identity();
  return a;
}

double EffectorKalman::mahalanobis2AcrossRay(const Eigen::Vector3d& origin_W,
                                             const Eigen::Vector3d& direction_W) const {
  const AcrossRay a = acrossRay(origin_W, direction_W);
  return a.y.dot(a.S.ldlt().solve(a.y));
}

// The Kalman update with the 2 x 6 measurement matrix [E^T 0]: only what the view sees moves.
void EffectorKalman::updateAcrossRay(const Eigen::Vector3d& origin_W, const Eigen::Vector3d& direction_W) {
  const AcrossRay a = acrossRay(origin_W, direction_W);
  const Eigen::Matrix<double, 6, 2> PHt = m_P.leftCols<3>() * a.E;
  const Eigen::Matrix<double, 6, 2> K = PHt * a.S.inverse();
  m_x += K * a.y;
  m_P -= K * PHt.transpose();
  m_P = 0.5 * (m_P + m_P.transpose()).eval();
}

void EffectorKalman::stopAlong(const Eigen::Vector3d& direction_W) {
  m_x.tail<3>() -= m_x.tail<3>().dot(direction_W) * direction_W;
}

Labelling2D labelBlobs(const std::array<Hypothesis2D, kEffectorCount>& hyp, std::vector<SkinBlob>& blobs,
                       const Tracking2DSettings& settings, int image_width) {
  Labelling2D best;
  for (auto& b : blobs) {
    b.effector = -1;
    b.labels = 0;
  }
  const int n = static_cast<int>(blobs.size());
  const double gate = settings.gate_px_fraction * image_width;
  constexpr double kMissCost = 1.0;  // leaving a valid hypothesis unassigned = one gate away
  // Per (effector, blob): the distance part of the cost, or infinity outside the gate.
  constexpr int kMaxBlobs = 16;
  std::array<std::array<double, kMaxBlobs>, kEffectorCount> dist{};
  for (std::size_t e = 0; e < kEffectorCount; ++e)
    for (int b = 0; b < n && b < kMaxBlobs; ++b) {
      if (!hyp[e].valid) {
        dist[e][b] = std::numeric_limits<double>::infinity();
        continue;
      }
      const double radius = std::sqrt(blobs[b].area_px / 3.14159265358979);
      const double d = cv::norm(blobs[b].centroid - hyp[e].predicted_px);
      // A hypothesis inside a large (merged) blob need not sit on its centroid.
      const double scale = gate + radius;
      dist[e][b] = d > scale ? std::numeric_limits<double>::infinity() : (d * d) / (scale * scale);
    }
  const int options = std::min(n, kMaxBlobs) + 1;  // option 0: no blob
  double best_cost = std::numeric_limits<double>::infinity();
  std::array<int, kEffectorCount> a{};
  for (a[0] = 0; a[0] < options; ++a[0])
    for (a[1] = 0; a[1] < options; ++a[1])
      for (a[2] = 0; a[2] < options; ++a[2]) {
        double cost = 0.0;
        for (std::size_t e = 0; e < kEffectorCount && cost < best_cost; ++e) {
          if (a[e] == 0) {
            cost += hyp[e].valid ? kMissCost : 0.0;
          } else {
            cost += dist[e][a[e] - 1];
          }
        }
        if (!(cost < best_cost)) continue;
        // Size: each used blob against the summed areas of the effectors assigned to it.
        for (std::size_t e = 0; e < kEffectorCount; ++e) {
          if (a[e] == 0) continue;
          bool first = true;
          for (std::size_t f = 0; f < e; ++f)
            if (a[f] == a[e]) first = false;
          if (!first) continue;
          double expected = 0.0;
          int sharing = 0;
          for (std::size_t f = 0; f < kEffectorCount; ++f)
            if (a[f] == a[e]) {
              expected += hyp[f].area_px;
              ++sharing;
            }
          const double area = blobs[a[e] - 1].area_px;
          if (sharing > 1) {
            // A merged blob must be clearly larger than any one of its members.
            double largest = 0.0;
            for (std::size_t f = 0; f < kEffectorCount; ++f)
              if (a[f] == a[e]) largest = std::max(largest, hyp[f].area_px);
            if (area < settings.merge_area_ratio * largest) {
              cost = std::numeric_limits<double>::infinity();
              break;
            }
          }
          if (expected > 0.0) {
            const double lr = std::log(area / expected);
            cost += settings.size_weight * lr * lr;
          }
        }
        if (cost < best_cost) {
          best_cost = cost;
          for (std::size_t e = 0; e < kEffectorCount; ++e) best.blob[e] = a[e] - 1;
        }
      }
  // A hypothesis left without a blob whose prediction lies on a blob another effector holds is
  // hidden in it (a hand behind the other hand, a hand over the face, when the union is too
  // small for the area test above): it stays in that blob as merged instead of going unseen.
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    if (!hyp[e].valid || best.blob[e] >= 0) continue;
    double best_inside = 1.0;  // normalised ellipse distance: 1 = on the moment ellipse
    for (std::size_t f = 0; f < kEffectorCount; ++f) {
      if (f == e || best.blob[f] < 0) continue;
      const SkinBlob& blob = blobs[static_cast<std::size_t>(best.blob[f])];
      const double th = blob.ellipse.angle * 3.14159265358979 / 180.0;
      const cv::Point2d d = hyp[e].predicted_px - blob.centroid;
      const double u = std::cos(th) * d.x + std::sin(th) * d.y, v = -std::sin(th) * d.x + std::cos(th) * d.y;
      const double a = std::max(1.0, 0.5 * blob.ellipse.size.width),
                   b = std::max(1.0, 0.5 * blob.ellipse.size.height);
      const double inside = std::sqrt((u / a) * (u / a) + (v / b) * (v / b));
      if (inside <= best_inside) {
        best_inside = inside;
        best.blob[e] = best.blob[f];
      }
    }
  }
  for (std::size_t e = 0; e < kEffectorCount; ++e) {
    best.merged[e] = false;
    if (best.blob[e] < 0) continue;
    for (std::size_t f = 0; f < kEffectorCount; ++f)
      if (f != e && best.blob[f] == best.blob[e]) best.merged[e] = true;
    SkinBlob& blob = blobs[static_cast<std::size_t>(best.blob[e])];
    blob.labels |= 1u << e;
    if (blob.effector < 0) blob.effector = static_cast<int>(e);
  }
  return best;
}

}  // namespace reachlab::pipeline
