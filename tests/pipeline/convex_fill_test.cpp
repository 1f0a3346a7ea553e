// fillConvexPolygon must set exactly the pixels cv::fillConvexPoly(LINE_8) sets (the synthetic
// images stayed bit-identical when the renderer switched to it), without allocating.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <stdexcept>
#include <vector>

#include "performer/convex_fill.h"
#include "support/allocation_counter.h"

namespace reachlab::pipeline {
namespace {

// A random convex polygon: points on an ellipse at sorted random angles, optionally far
// outside the image, with `shift` fractional bits.
std::vector<cv::Point> randomConvex(std::mt19937& rng, cv::Size size, int shift, bool far) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double scale = 1 << shift;
  const double spread = far ? 2.0 : 1.0;
  const double cx = (unit(rng) * spread * 1.4 - 0.2 * spread) * size.width;
  const double cy = (unit(rng) * spread * 1.4 - 0.2 * spread) * size.height;
  const double rx = 0.3 + unit(rng) * (far ? 2.0 : 0.5) * size.width;
  const double ry = 0.3 + unit(rng) * (far ? 2.0 : 0.5) * size.height;
  const double tilt = unit(rng) * 6.283;
  const int n = 3 + static_cast<int>(unit(rng) * 30);
  std::vector<double> angles(static_cast<std::size_t>(n));
  for (double& a : angles) a = unit(rng) * 6.283;
  std::sort(angles.begin(), angles.end());
  if (unit(rng) < 0.5) std::reverse(angles.begin(), angles.end());  // either winding
  std::vector<cv::Point> pts;
  for (double a : angles) {
    const double x = rx * std::cos(a), y = ry * std::sin(a);
    pts.emplace_back(static_cast<int>(std::lround((cx + x * std::cos(tilt) - y * std::sin(tilt)) * scale)),
                     static_cast<int>(std::lround((cy + x * std::sin(tilt) + y * std::cos(tilt)) * scale)));
  }
  return pts;
}

void expectSameAsOpenCv(int type, int shift, bool far, int polygons) {
  std::mt19937 rng(1234 + type * 17 + shift * 3 + far);
  const cv::Size size(97, 61);  // odd sizes: edges of the image fall between the usual steps
  cv::Mat ours(size, type), theirs(size, type);
  int differing = 0, drawn = 0;
  for (int p = 0; p < polygons; ++p) {
    const std::vector<cv::Point> pts = randomConvex(rng, size, shift, far);
    ours.setTo(cv::Scalar::all(0));
    theirs.setTo(cv::Scalar::all(0));
    const cv::Scalar colour(200, 100 + p % 100, 7, 255);
    fillConvexPolygon(ours, pts.data(), static_cast<int>(pts.size()), colour, shift);
    cv::fillConvexPoly(theirs, pts.data(), static_cast<int>(pts.size()), colour, cv::LINE_8, shift);
    drawn += cv::countNonZero(theirs.reshape(1)) > 0;
    if (cv::norm(ours, theirs, cv::NORM_INF) != 0.0) {
      ++differing;
      ADD_FAILURE() << "polygon " << p << " (type " << type << ", shift " << shift << ", " << pts.size()
                    << " points, first " << pts[0] << ") differs in "
                    << cv::countNonZero(cv::Mat(ours != theirs).reshape(1)) << " channel values";
      if (differing > 3) return;
    }
  }
  EXPECT_GT(drawn, polygons / 3);  // most polygons really touched the image
}

TEST(ConvexFill, SamePixelsAsOpenCvGreyShift4) {
  expectSameAsOpenCv(CV_8UC1, 4, false, 3000);
}
TEST(ConvexFill, SamePixelsAsOpenCvColourShift4) {
  expectSameAsOpenCv(CV_8UC3, 4, false, 3000);
}
TEST(ConvexFill, SamePixelsAsOpenCvPolygonsReachingFarOutside) {
  expectSameAsOpenCv(CV_8UC3, 4, true, 3000);
  expectSameAsOpenCv(CV_8UC1, 4, true, 3000);
}
TEST(ConvexFill, SamePixelsAsOpenCvOtherShiftsAndChannels) {
  for (int shift : {1, 2, 8, 16}) expectSameAsOpenCv(CV_8UC3, shift, false, 500);
  expectSameAsOpenCv(CV_8UC4, 4, false, 500);
  expectSameAsOpenCv(CV_8UC2, 3, true, 500);
}

TEST(ConvexFill, DegeneratePolygonsMatchOpenCvToo) {
  const cv::Size size(40, 30);
  const std::vector<std::vector<cv::Point>> cases = {
      {{160, 160}},                                   // one point
      {{16, 16}, {400, 300}},                         // a segment
      {{16, 16}, {400, 16}, {200, 16}},               // collinear, horizontal
      {{100, 20}, {100, 400}, {100, 200}},            // collinear, vertical
      {{-1000, -1000}, {-500, -1000}, {-500, -400}},  // wholly outside
      {{0, 0}, {639, 0}, {639, 479}, {0, 479}},       // the whole image
  };
  for (const auto& pts : cases) {
    cv::Mat ours = cv::Mat::zeros(size, CV_8UC1), theirs = cv::Mat::zeros(size, CV_8UC1);
    fillConvexPolygon(ours, pts.data(), static_cast<int>(pts.size()), cv::Scalar(9), 4);
    cv::fillConvexPoly(theirs, pts.data(), static_cast<int>(pts.size()), cv::Scalar(9), cv::LINE_8, 4);
    EXPECT_EQ(cv::norm(ours, theirs, cv::NORM_INF), 0.0) << pts.size() << " points, first " << pts[0];
  }
}

TEST(ConvexFill, DrawsWithoutAllocating) {
  cv::Mat image(480, 640, CV_8UC3, cv::Scalar::all(0));
  const cv::Point pts[4] = {{800, 800}, {4000, 900}, {3000, 5000}, {1000, 4000}};
  std::size_t news = 0;
  {
    test::AllocationScope scope;
    for (int i = 0; i < 100; ++i) fillConvexPolygon(image, pts, 4, cv::Scalar(1, 2, 3), 4);
    news = scope.count();
  }
  EXPECT_EQ(news, 0u);
  EXPECT_GT(cv::countNonZero(image.reshape(1)), 1000);
  // OpenCV's own call allocates (why this function exists); if that changes, this says so.
  {
    test::AllocationScope scope;
    cv::fillConvexPoly(image, pts, 4, cv::Scalar(1, 2, 3), cv::LINE_8, 4);
    news = scope.count();
  }
  EXPECT_GT(news, 0u);
}

TEST(ConvexFill, BadArgumentsAreNamed) {
  cv::Mat floats(10, 10, CV_32F), image(10, 10, CV_8UC1);
  const cv::Point pts[3] = {{0, 0}, {50, 0}, {0, 50}};
  try {
    fillConvexPolygon(floats, pts, 3, cv::Scalar(1), 4);
    ADD_FAILURE() << "a float image was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("8-bit"), std::string::npos) << e.what();
  }
  for (int shift : {0, 17, -1}) {
    try {
      fillConvexPolygon(image, pts, 3, cv::Scalar(1), shift);
      ADD_FAILURE() << "shift " << shift << " was accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("shift"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace reachlab::pipeline
