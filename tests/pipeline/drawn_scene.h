// Small stereo scenes drawn with OpenCV for vision tests: a green chroma-key background, a
// shirt-coloured torso and arms, skin-coloured head and hands at known 3D positions.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/imgproc.hpp>
#include <random>

#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/sources/stereo_frame.h"

namespace reachlab::pipeline::test {

// A proper (det +1) rig 2.5 m in front of the subject, looking back along -x from 1.3 m
// height, 0.3 m baseline: camera x = world +y, camera y = world -z, camera z = world -x.
inline StereoCalibration drawnRig(int width = 640, int height = 480) {
  StereoCalibration calib;
  calib.image_size = {width, height};
  const double f = 600.0 * width / 640.0;
  calib.M1 = calib.M2 = cv::Matx33d(f, 0, width / 2.0, 0, f, height / 2.0, 0, 0, 1);
  calib.T = cv::Vec3d(-0.3, 0, 0);
  Eigen::Matrix3d R_WC;
  R_WC << 0, 0, -1, 1, 0, 0, 0, -1, 0;
  calib.X_WCl.linear() = R_WC;
  calib.X_WCl.translation() = Eigen::Vector3d(2.5, -0.15, 1.1);
  calib.updateEssentialAndFundamental();
  return calib;
}

struct DrawnBody {
  Eigen::Vector3d head_W{0.0, 0.0, 1.64};
  Eigen::Vector3d hand_left_W{0.05, 0.24, 0.76};
  Eigen::Vector3d hand_right_W{0.05, -0.24, 0.76};
  Eigen::Vector3d shoulder_left_W{0.0, 0.19, 1.43};
  Eigen::Vector3d shoulder_right_W{0.0, -0.19, 1.43};
  bool draw_left_hand = true, draw_right_hand = true;
  bool face_seen = true;  // false: the head shows hair only (turned away, bowed to the floor)
};

inline const cv::Scalar kGreen(40, 175, 35), kShirt(150, 70, 40), kSkin(125, 155, 215), kHair(30, 45, 70);

// Draws one view of the body. Radii: head 0.10 m, hands 0.045 m; arms and torso as thick
// shirt-coloured lines and a polygon. Brightness scales every colour (a light change). In front
// of `backdrop` (BGR of the image's size: a room) instead of the green screen when given.
inline cv::Mat drawView(const StereoCalibration& calib, int view, const DrawnBody& body, double brightness,
                        std::mt19937& rng, double noise_sigma = 3.0, const cv::Mat* backdrop = nullptr) {
  auto proj = [&](const Eigen::Vector3d& p) {
    const cv::Point2d q = view == 0 ? projectLeft(calib, p) : projectRight(calib, p);
    return cv::Point(cvRound(q.x), cvRound(q.y));
  };
  auto radius = [&](const Eigen::Vector3d& p, double r) {
    const Eigen::Vector3d c = (view == 0 ? calib.X_WCl : calib.X_WCr()).inverse() * p;
    return std::max(1, cvRound(calib.M1(0, 0) * r / c.z()));
  };
  auto scaled = [&](const cv::Scalar& c) { return c * brightness; };
  // Sub-pixel discs (4 fractional bits): rounding centres to whole pixels would bias depth.
  auto disc = [&](cv::Mat& img, const Eigen::Vector3d& p, double r, const cv::Scalar& colour) {
    const cv::Point2d q = view == 0 ? projectLeft(calib, p) : projectRight(calib, p);
    const Eigen::Vector3d c = (view == 0 ? calib.X_WCl : calib.X_WCr()).inverse() * p;
    cv::circle(img, cv::Point(cvRound(q.x * 16), cvRound(q.y * 16)), cvRound(16 * calib.M1(0, 0) * r / c.z()),
               colour, cv::FILLED, cv::LINE_8, 4);
  };
  cv::Mat img(calib.image_size, CV_8UC3, scaled(kGreen));
  if (backdrop) backdrop->convertTo(img, CV_8UC3, brightness);
  const Eigen::Vector3d hip_l(0.0, 0.15, 0.9), hip_r(0.0, -0.15, 0.9);
  std::vector<cv::Point> torso = {proj(body.shoulder_left_W), proj(body.shoulder_right_W), proj(hip_r),
                                  proj(hip_l)};
  cv::fillConvexPoly(img, torso, scaled(kShirt));
  cv::line(img, proj({0, 0.1, 0.9}), proj({0, 0.1, 0.0}), scaled(kShirt), radius({0, 0, 0.5}, 0.12));
  cv::line(img, proj({0, -0.1, 0.9}), proj({0, -0.1, 0.0}), scaled(kShirt), radius({0, 0, 0.5}, 0.12));
  cv::line(img, proj({0, 0, 1.43}), proj(body.head_W), scaled(kShirt), radius(body.head_W, 0.08));
  const int arm = radius(body.shoulder_left_W, 0.09);
  // Forearm ends at the wrist, 0.06 m before the hand centre, along the arm.
  auto wristOf = [](const Eigen::Vector3d& s, const Eigen::Vector3d& h) -> Eigen::Vector3d {
    return h + (s - h).normalized() * 0.06;
  };
  disc(img, body.head_W, 0.10, scaled(body.face_seen ? kSkin : kHair));
  if (body.draw_left_hand) {
    cv::line(img, proj(body.shoulder_left_W), proj(wristOf(body.shoulder_left_W, body.hand_left_W)),
             scaled(kShirt), arm);
    disc(img, body.hand_left_W, 0.045, scaled(kSkin));
  }
  if (body.draw_right_hand) {
    cv::line(img, proj(body.shoulder_right_W), proj(wristOf(body.shoulder_right_W, body.hand_right_W)),
             scaled(kShirt), arm);
    disc(img, body.hand_right_W, 0.045, scaled(kSkin));
  }
  if (noise_sigma > 0) {
    cv::Mat noise(img.size(), CV_16SC3);
    cv::theRNG().state = rng();
    cv::randn(noise, 0, noise_sigma);
    cv::Mat tmp;
    img.convertTo(tmp, CV_16SC3);
    tmp += noise;
    tmp.convertTo(img, CV_8UC3);
  }
  return img;
}

inline StereoFrame drawFrame(const StereoCalibration& calib, const DrawnBody& body, std::int64_t index,
                             double brightness, std::mt19937& rng,
                             const std::array<cv::Mat, 2>* room = nullptr) {
  StereoFrame f;
  f.index = index;
  f.t_s = index / 30.0;
  f.left = drawView(calib, 0, body, brightness, rng, 3.0, room ? &(*room)[0] : nullptr);
  f.right = drawView(calib, 1, body, brightness, rng, 3.0, room ? &(*room)[1] : nullptr);
  return f;
}

// The skeleton whose rest posture matches DrawnBody's defaults closely enough to start on.
inline ik::Skeleton drawnSkeleton() {
  return ik::defaultSkeleton(1.75);
}

}  // namespace reachlab::pipeline::test
