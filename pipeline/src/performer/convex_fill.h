// Filling convex polygons without heap allocation, for the synthetic renderer's per-frame path.
// cv::fillConvexPoly copies its points into a std::vector<Point2l> on every call (one
// operator new per body part, per image, per frame); this draws the same pixels from the
// caller's array.
#pragma once

#include <opencv2/core.hpp>

namespace reachlab::pipeline {

// Fills the convex polygon `pts[0..n)` (coordinates with `shift` fractional bits) in `image`
// with `colour`, setting exactly the pixels cv::fillConvexPoly(image, pts, n, colour,
// cv::LINE_8, shift) sets: its outline (fixed-point lines between consecutive vertices) and
// its scanline interior, clipped to the image. Allocates nothing.
// `image`: 8-bit, 1 to 4 channels; `shift`: 1 to 16. Throws std::invalid_argument otherwise
// (naming the bad argument); n < 3 draws only the outline, as OpenCV does.
void fillConvexPolygon(cv::Mat& image, const cv::Point* pts, int n, const cv::Scalar& colour, int shift);

}  // namespace reachlab::pipeline
