#include "head_outline.h"

#include <algorithm>
#include <cmath>

#include "reachlab/pipeline/vision/scene_background.h"
#include "reachlab/pipeline/vision/segmentation.h"

namespace reachlab::pipeline::detail {

bool headCentreFromOutline(const ImageSegmenter& view, cv::Point2d predicted_px, double radius_px,
                           cv::Point2d& centre_px) {
  const cv::Mat& silhouette = view.silhouette();
  if (silhouette.empty() || silhouette.type() != CV_8UC1) return false;
  if (!std::isfinite(predicted_px.x) || !std::isfinite(predicted_px.y) || !(radius_px >= 2.0)) return false;
  // Columns: the head's width and a half on either side of the prediction; rows: from three
  // radii above it (the prediction lags a head that rises) to two below.
  const int x0 = std::max(0, static_cast<int>(std::floor(predicted_px.x - 1.5 * radius_px)));
  const int x1 = std::min(silhouette.cols, static_cast<int>(std::ceil(predicted_px.x + 1.5 * radius_px)) + 1);
  const int y0 = std::max(0, static_cast<int>(std::floor(predicted_px.y - 3.0 * radius_px)));
  const int y1 = std::min(silhouette.rows, static_cast<int>(std::ceil(predicted_px.y + 2.0 * radius_px)) + 1);
  if (x1 - x0 < 3 || y1 - y0 < 3) return false;
  const int min_run = std::max(2, static_cast<int>(radius_px / 3.0));
  // The subject, and with the empty-scene cues every pixel that test found changed, before the
  // silhouette dropped small parts (a crown cut off from the body by its hair), or found shaded:
  // the hair of a bowed head in front of a surface of its colour but lighter (a brown panel)
  // reads as that surface in shadow. Near the predicted head that is the head: its own shadow
  // falls elsewhere, and any other shadow triangulates onto the wall or floor it lies on,
  // outside the track's gate.
  constexpr unsigned char kCues = SceneBackgroundModel::kSubjectCue | SceneBackgroundModel::kShaded;
  const auto subject = [&](const uchar* row, int x, int y) {
    return row[x] != 0 || (view.sceneCueAt(x, y) & kCues) != 0;
  };
  const auto subjectIn = [&](int y) {
    const uchar* row = silhouette.ptr<uchar>(y);
    int n = 0;
    for (int x = x0; x < x1; ++x) n += subject(row, x, y);
    return n;
  };
  int top = -1;
  for (int y = y0; y < y1; ++y)
    if (subjectIn(y) >= min_run) {
      top = y;
      break;
    }
  // At the window's top edge (and not at the image's): the subject goes on above.
  if (top < 0 || (top == y0 && y0 > 0)) return false;
  double sum_x = 0.0;
  long count = 0;
  int full_rows = 0;  // rows where the subject touches both side edges of the window
  // The crown only (the top 0.6 radius): lower, a bowed head's outline merges with the
  // shoulders behind it, whose smaller disparity put the head 10 cm too far (CMU 115_02).
  const int band_end = std::min(y1, top + std::max(2, static_cast<int>(std::ceil(0.6 * radius_px))));
  for (int y = top; y < band_end; ++y) {
    const uchar* row = silhouette.ptr<uchar>(y);
    for (int x = x0; x < x1; ++x)
      if (subject(row, x, y)) {
        sum_x += x;
        ++count;
      }
    full_rows += subject(row, x0, y) && subject(row, x1 - 1, y);
  }
  // Wider than three head radii under its top: the shoulders or the back of a deep bow (seen
  // above the head by cameras higher than it), not the head.
  if (count == 0 || 2 * full_rows > band_end - top) return false;
  centre_px = cv::Point2d(sum_x / static_cast<double>(count), top + radius_px);
  return true;
}

}  // namespace reachlab::pipeline::detail
