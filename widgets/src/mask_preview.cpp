#include "mask_preview.h"

#include <algorithm>
#include <opencv2/imgproc.hpp>

namespace reachlab::widgets {

void maskPreview(const cv::Mat& image, const cv::Mat& mask, Rgb tint, double tint_weight, cv::Mat& out) {
  cv::Mat converted;
  if (image.type() == CV_8UC1) cv::cvtColor(image, converted, cv::COLOR_GRAY2BGR);
  const cv::Mat& bgr = image.type() == CV_8UC1 ? converted : image;
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    out = cv::Mat();
    return;
  }
  out.create(bgr.size(), CV_8UC3);
  const bool use_mask = !mask.empty() && mask.size() == bgr.size() && mask.type() == CV_8U;
  const double w = std::clamp(tint_weight, 0.0, 1.0);
  const double tint_bgr[3] = {tint.b * w, tint.g * w, tint.r * w};
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* in = bgr.ptr<cv::Vec3b>(y);
    const unsigned char* m = use_mask ? mask.ptr<unsigned char>(y) : nullptr;
    cv::Vec3b* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (m && m[x]) {
        for (int c = 0; c < 3; ++c)
          o[x][c] = cv::saturate_cast<unsigned char>(in[x][c] * (1.0 - w) + tint_bgr[c]);
      } else {
        for (int c = 0; c < 3; ++c) o[x][c] = static_cast<unsigned char>(in[x][c] / 4);
      }
    }
  }
}

double maskFraction(const cv::Mat& mask) {
  if (mask.empty()) return 0.0;
  return static_cast<double>(cv::countNonZero(mask)) / static_cast<double>(mask.total());
}

}  // namespace reachlab::widgets
