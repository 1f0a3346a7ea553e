// One camera image of the stereo pair in a VTK view, with the frame's overlays drawn on top
// and the epipolar curve of the point under the cursor in the other view. The image always
// fits the widget; the mouse position is reported in image pixels.
#pragma once

#include <QWidget>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "reachlab/widgets/image_overlay.h"

namespace reachlab::widgets {

class StereoView : public QWidget {
  Q_OBJECT
 public:
  explicit StereoView(const QString& title, QWidget* parent = nullptr);
  ~StereoView() override;

  // Copies the pixels (BGR or grey, 8-bit) into the view's image; reallocates on size change.
  void setImage(const cv::Mat& image);
  void setOverlay(const ImageOverlay& overlay);
  // The epipolar curve (image pixels) of the other view's cursor; empty hides it.
  void setEpipolarCurve(const std::vector<cv::Point2d>& curve_px);
  // A cross-hair at the cursor position (or hidden).
  void setCursorMarker(bool visible, const cv::Point2d& p_px = {});
  void setCaption(const QString& text);  // second line under the title (frame, state)
  void render();                         // one Render() of the VTK window

  // For tests: what the view currently holds.
  cv::Size imageSize() const;
  int overlayLineCount() const;  // line segments in the overlay geometry
  int labelCount() const;        // visible text labels
  int epipolarPointCount() const;
  // Image pixel under a widget position (logical pixels); false outside the image.
  bool imagePixelAt(const QPoint& widget_pos, cv::Point2d& px) const;

 signals:
  void cursorMoved(double u_px, double v_px);  // image pixels of the point under the mouse
  void cursorLeft();

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  struct Impl;
  std::unique_ptr<Impl> m_impl;
};

}  // namespace reachlab::widgets
