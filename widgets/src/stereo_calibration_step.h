// The first step of the calibration flow: load a stereo calibration file, or capture chessboard
// pairs from the source (live detection overlay, good-pair count, image coverage) and calibrate
// off the GUI thread; shows the RMS in pixels and the epipolar error in mm at working distance.
#pragma once

#include <QWidget>
#include <array>
#include <optional>
#include <utility>
#include <vector>

#include "reachlab/pipeline/calibration/chessboard_calibration.h"
#include "reachlab/widgets/calibration_frames.h"
#include "reachlab/widgets/epipolar.h"

class QCheckBox;
class QDoubleSpinBox;
class QFormLayout;
class QGroupBox;
class QLabel;
class QLayout;
class QProgressBar;
class QPushButton;
class QSpinBox;
class QThread;
class QTimer;

namespace reachlab::widgets {

class StereoView;

// Epipolar consistency of corresponding points under a calibration: the mean distance of each
// right point to the epipolar line of its left point (undistorted pixels), that distance as
// millimetres at `distance_m`, and the mean ray gap of their triangulations.
struct EpipolarError {
  double mean_px = 0.0;
  double mean_mm_at_distance = 0.0;
  double mean_ray_gap_mm = 0.0;
  int points = 0;
};
EpipolarError epipolarError(const pipeline::StereoCalibration& calib, const std::vector<cv::Point2f>& left_px,
                            const std::vector<cv::Point2f>& right_px, double distance_m);

// Fraction of an image's cells (8 × 6 grid) holding at least one detected corner.
double cornerCoverage(const std::vector<std::vector<cv::Point2f>>& corners, cv::Size image_size);

class StereoCalibrationStep : public QWidget {
  Q_OBJECT
 public:
  explicit StereoCalibrationStep(QWidget* parent = nullptr);
  ~StereoCalibrationStep() override;

  void setFrameGrabber(FrameGrabber grabber) { m_grabber = std::move(grabber); }
  void setBoard(const pipeline::ChessboardSpec& board);
  void setWorkingDistance(double metres);
  // Live detection grabs a frame every 0.3 s while the step is shown (on by default).
  void setLiveDetection(bool on);
  // A calibration known already (the source's, a previous session's): used until replaced.
  void setCalibration(const pipeline::StereoCalibration& calib, const QString& origin);
  const std::optional<pipeline::StereoCalibration>& calibration() const { return m_calib; }

  bool loadFile(const QString& path);  // YAML/XML/JSON (loadStereoCalibration); errors shown
  bool saveFile(const QString& path);
  // Grabs the current pair and keeps it when the board is found in both images; otherwise
  // says which image lacks it. Returns whether the pair was kept.
  bool capturePair();
  void clearPairs();
  // Detects the board in the current pair and draws it (the live overlay).
  void refreshLive();
  // Starts the calibration of the captured pairs on a worker thread (false, with the reason
  // shown, when it cannot start). calibrationChanged is emitted when it succeeds.
  bool startCalibration();
  bool calibrating() const;
  // For tests and scripts: processes events until the running calibration ends.
  void waitForCalibration();

  int goodPairs() const { return static_cast<int>(m_pairs.size()); }
  double coverage(StereoSide side) const;
  QString statusText() const;  // pairs, coverage, the live detection
  QString resultText() const;  // RMS, epipolar error, baseline, or the failure
  StereoView* view(StereoSide side) const { return side == StereoSide::Left ? m_left : m_right; }

 signals:
  void calibrationChanged(const reachlab::pipeline::StereoCalibration& calib);

 protected:
  void showEvent(QShowEvent* event) override;
  void hideEvent(QHideEvent* event) override;

 private:
  // The parts of the constructor.
  QLayout* buildCameraViews();
  QGroupBox* buildFileBox();
  QGroupBox* buildBoardBox();
  void addBoardSettingRows(QFormLayout* form);
  void addCaptureRows(QFormLayout* form);
  QGroupBox* buildResultBox();
  void createLiveTimer();
  void connectBoardSettings();

  void showResult();
  void refreshStatus();
  void drawDetections(const std::vector<cv::Point2f>& left, const std::vector<cv::Point2f>& right);

  struct CapturedPair {
    pipeline::StereoImagePair images;
    std::vector<cv::Point2f> left_corners, right_corners;
  };

  FrameGrabber m_grabber;
  pipeline::ChessboardSpec m_board;
  std::vector<CapturedPair> m_pairs;
  std::optional<pipeline::StereoCalibration> m_calib;
  std::optional<pipeline::StereoCalibrationReport> m_report;
  QString m_origin;           // where m_calib came from
  QString m_error;            // the last failure (load, calibrate)
  QString m_live;             // what the live detection found
  double m_distance_m = 2.5;  // working distance for the mm figure

  StereoView* m_left;
  StereoView* m_right;
  QSpinBox* m_cols;
  QSpinBox* m_rows;
  QDoubleSpinBox* m_square;
  QDoubleSpinBox* m_distance;
  QCheckBox* m_live_box;
  QPushButton* m_capture;
  QPushButton* m_calibrate;
  QProgressBar* m_progress;
  QLabel* m_status;
  QLabel* m_result;
  QTimer* m_timer;
  QThread* m_worker = nullptr;
};

}  // namespace reachlab::widgets
