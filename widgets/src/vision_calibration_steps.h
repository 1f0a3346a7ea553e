// The two vision steps of the calibration flow: learning the chroma key from background frames
// and the skin model from pixels clicked on a hand, each with a live preview of the mask it
// produces on the current frame, so the operator judges the result before moving on.
#pragma once

#include <QWidget>
#include <opencv2/core.hpp>
#include <utility>
#include <vector>

#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/segmentation.h"
#include "reachlab/widgets/calibration_frames.h"
#include "reachlab/widgets/epipolar.h"

class QDoubleSpinBox;
class QLabel;
class QPushButton;
class QSpinBox;

namespace reachlab::widgets {

class StereoView;

// What one view's segmentation gives with given settings (silhouette, skin pixels, blobs).
struct SegmentationPreview {
  cv::Mat silhouette;  // CV_8U, 255 = subject
  cv::Mat skin;        // CV_8U, 255 = skin inside the silhouette
  std::vector<pipeline::SkinBlob> blobs;
};
// `background`: the view's empty scene for the EmptyScene method (without one that method finds
// nothing, as live).
SegmentationPreview previewSegmentation(const cv::Mat& bgr, const pipeline::PipelineSettings& settings,
                                        const pipeline::BackgroundImage* background = nullptr);

// Step 2: chroma key. Capture frames of the empty background, learn the key colour, adjust the
// tolerance; both views preview the silhouette of the current frame.
class ChromaKeyStep : public QWidget {
  Q_OBJECT
 public:
  explicit ChromaKeyStep(QWidget* parent = nullptr);

  void setFrameGrabber(FrameGrabber grabber) { m_grabber = std::move(grabber); }
  void setSettings(const pipeline::PipelineSettings& settings);  // shows them without emitting
  const pipeline::PipelineSettings& settings() const { return m_settings; }

  bool captureBackground();  // grabs the current pair as background frames
  void clearBackground();
  bool learnKey();        // learnChromaKey over the captured frames; the reason shown when it fails
  void refreshPreview();  // grabs the current pair and shows its silhouettes
  int backgroundFrames() const { return static_cast<int>(m_background.size()); }
  double subjectFraction(StereoSide side) const { return m_fraction[static_cast<int>(side)]; }
  QString statusText() const;

 signals:
  void settingsChanged(const reachlab::pipeline::PipelineSettings& settings);

 private:
  void showSettings();
  void showPreview(const cv::Mat& left, const cv::Mat& right, const QString& caption);

  FrameGrabber m_grabber;
  pipeline::PipelineSettings m_settings;
  std::vector<cv::Mat> m_background;
  double m_fraction[2] = {0.0, 0.0};
  QString m_message;
  bool m_quiet = false;

  StereoView* m_left;
  StereoView* m_right;
  QDoubleSpinBox* m_hue;
  QDoubleSpinBox* m_tolerance;
  QDoubleSpinBox* m_saturation;
  QLabel* m_status;
};

// Step 3: skin sampling. Freeze a frame, click on a hand (either view): a disc of pixels inside
// the silhouette around each click trains the skin model; the views preview the skin mask and
// the blobs found.
class SkinSamplingStep : public QWidget {
  Q_OBJECT
 public:
  explicit SkinSamplingStep(QWidget* parent = nullptr);

  void setFrameGrabber(FrameGrabber grabber) { m_grabber = std::move(grabber); }
  void setSettings(const pipeline::PipelineSettings& settings);  // shows them without emitting
  const pipeline::PipelineSettings& settings() const { return m_settings; }

  bool grabFrame();  // freezes the current pair for clicking
  void setFrame(const cv::Mat& left, const cv::Mat& right, const QString& caption);
  // A click at image pixel `px` of `side`: adds the samples and retrains. False (reason shown)
  // when no frame is frozen, the click is outside the image or the model cannot be fitted.
  bool sampleAt(StereoSide side, const cv::Point2d& px);
  void clearSamples();
  int sampleCount() const { return m_samples; }
  int blobCount(StereoSide side) const { return m_blobs[static_cast<int>(side)]; }
  QString statusText() const;

  QWidget* clickSurface(StereoSide side) const;
  StereoView* view(StereoSide side) const { return side == StereoSide::Left ? m_left : m_right; }

 signals:
  void settingsChanged(const reachlab::pipeline::PipelineSettings& settings);

 protected:
  bool eventFilter(QObject* watched, QEvent* event) override;

 private:
  void showPreview();

  FrameGrabber m_grabber;
  pipeline::PipelineSettings m_settings;
  cv::Mat m_frame[2];
  cv::Mat m_selection[2];  // CV_8U, the sampled pixels
  QString m_caption;
  int m_samples = 0;
  int m_blobs[2] = {0, 0};
  QString m_message;

  StereoView* m_left;
  StereoView* m_right;
  QSpinBox* m_radius;
  QLabel* m_status;
};

}  // namespace reachlab::widgets
