// Mask previews of the vision calibration steps: what the segmentation keeps, shown on the
// camera image so the operator can judge it (kept pixels in colour, the rest darkened).
#pragma once

#include <opencv2/core.hpp>

#include "reachlab/widgets/palette.h"

namespace reachlab::widgets {

// `bgr` (8-bit BGR or grey; anything else gives an empty `out`) with the pixels outside `mask` (CV_8U,
// non-zero = kept) darkened to a quarter, and the kept pixels blended toward `tint` by `tint_weight` in [0,
// 1]. Writes into `out` (reallocated only on size change). An empty or mis-sized mask leaves the image
// darkened everywhere.
void maskPreview(const cv::Mat& bgr, const cv::Mat& mask, Rgb tint, double tint_weight, cv::Mat& out);

// Fraction of non-zero pixels of a CV_8U mask (0 for an empty mask).
double maskFraction(const cv::Mat& mask);

}  // namespace reachlab::widgets
