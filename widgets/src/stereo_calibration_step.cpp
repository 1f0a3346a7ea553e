#include "stereo_calibration_step.h"

#include <QCheckBox>
#include <QDoubleSpinBox>
#include <QElapsedTimer>
#include <QEventLoop>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QProgressBar>
#include <QPushButton>
#include <QSpinBox>
#include <QThread>
#include <QTimer>
#include <QVBoxLayout>
#include <cmath>
#include <memory>
#include <opencv2/calib3d.hpp>

#include "reachlab/widgets/image_overlay.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/stereo_view.h"

namespace reachlab::widgets {
namespace {

constexpr int kGridColumns = 8, kGridRows = 6;
constexpr int kLiveIntervalMs = 300;  // live board detection, at least this far apart
constexpr Rgb kFound{80, 230, 120};
constexpr Rgb kCaptured{90, 160, 255};

// The board's outline through its four outer corners (detection order is row-major).
std::vector<cv::Point2d> outline(const std::vector<cv::Point2f>& corners, cv::Size inner) {
  if (static_cast<int>(corners.size()) != inner.area()) return {};
  const int w = inner.width, h = inner.height;
  return {corners[0], corners[w - 1], corners[w * h - 1], corners[w * (h - 1)]};
}

}  // namespace

EpipolarError epipolarError(const pipeline::StereoCalibration& calib, const std::vector<cv::Point2f>& left_px,
                            const std::vector<cv::Point2f>& right_px, double distance_m) {
  EpipolarError e;
  if (left_px.empty() || left_px.size() != right_px.size()) return e;
  std::vector<cv::Point2f> ul, ur;
  cv::undistortPoints(left_px, ul, cv::Mat(calib.M1), calib.D1, cv::noArray(), cv::Mat(calib.M1));
  cv::undistortPoints(right_px, ur, cv::Mat(calib.M2), calib.D2, cv::noArray(), cv::Mat(calib.M2));
  std::vector<cv::Vec3f> lines;
  cv::computeCorrespondEpilines(ul, 1, cv::Mat(calib.F), lines);
  double sum_px = 0.0, sum_gap = 0.0;
  for (std::size_t i = 0; i < ul.size(); ++i) {
    const cv::Vec3f& l = lines[i];
    sum_px += std::abs(l[0] * ur[i].x + l[1] * ur[i].y + l[2]) / std::hypot(l[0], l[1]);
    sum_gap += pipeline::triangulate(calib, left_px[i], right_px[i]).ray_gap;
  }
  const double n = static_cast<double>(ul.size());
  e.points = static_cast<int>(ul.size());
  e.mean_px = sum_px / n;
  // A pixel spans distance / focal length metres at that distance (right camera's focal).
  e.mean_mm_at_distance = e.mean_px * distance_m / calib.M2(1, 1) * 1e3;
  e.mean_ray_gap_mm = sum_gap / n * 1e3;
  return e;
}

double cornerCoverage(const std::vector<std::vector<cv::Point2f>>& corners, cv::Size image_size) {
  if (image_size.area() <= 0) return 0.0;
  std::array<bool, kGridColumns * kGridRows> covered{};
  for (const auto& board : corners)
    for (const auto& p : board) {
      const int cx = std::clamp(static_cast<int>(p.x * kGridColumns / image_size.width), 0, kGridColumns - 1);
      const int cy = std::clamp(static_cast<int>(p.y * kGridRows / image_size.height), 0, kGridRows - 1);
      covered[cy * kGridColumns + cx] = true;
    }
  return static_cast<double>(std::count(covered.begin(), covered.end(), true)) / covered.size();
}

StereoCalibrationStep::StereoCalibrationStep(QWidget* parent) : QWidget(parent) {
  auto* root = new QHBoxLayout(this);
  root->addLayout(buildCameraViews(), 1);

  auto* side_panel = new QWidget;
  side_panel->setFixedWidth(400);
  auto* side = new QVBoxLayout(side_panel);
  side->setContentsMargins(0, 0, 0, 0);
  root->addWidget(side_panel);

  side->addWidget(buildFileBox());
  side->addWidget(buildBoardBox());
  side->addWidget(buildResultBox());
  side->addStretch(1);

  createLiveTimer();
  connectBoardSettings();
  setBoard(m_board);
  setWorkingDistance(m_distance_m);
  refreshStatus();
  showResult();
}

// The introduction above the two camera views.
QLayout* StereoCalibrationStep::buildCameraViews() {
  auto* views = new QVBoxLayout;
  auto* intro = new QLabel(
      "Load the rig's calibration file, or show a printed chessboard to both cameras at a dozen "
      "positions and angles covering the whole image, capture each pair, then calibrate.");
  intro->setWordWrap(true);
  views->addWidget(intro);
  auto* pair = new QHBoxLayout;
  m_left = new StereoView("Left camera");
  m_right = new StereoView("Right camera");
  pair->addWidget(m_left);
  pair->addWidget(m_right);
  views->addLayout(pair, 1);
  return views;
}

// Loading and saving the calibration file.
QGroupBox* StereoCalibrationStep::buildFileBox() {
  auto* file_box = new QGroupBox("Calibration file");
  auto* file_layout = new QHBoxLayout(file_box);
  auto* load = new QPushButton("Load…");
  auto* save = new QPushButton("Save…");
  file_layout->addWidget(load);
  file_layout->addWidget(save);
  connect(load, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Load stereo calibration", {},
                                                      "Calibration (*.yml *.yaml *.xml *.json)");
    if (!path.isEmpty()) loadFile(path);
  });
  connect(save, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Save stereo calibration",
                                                      "stereo_calibration.yml", "YAML (*.yml)");
    if (!path.isEmpty()) saveFile(path);
  });
  return file_box;
}

// Chessboard capture: the board and its detection, then capturing pairs and calibrating.
QGroupBox* StereoCalibrationStep::buildBoardBox() {
  auto* board_box = new QGroupBox("Chessboard capture");
  auto* form = new QFormLayout(board_box);
  addBoardSettingRows(form);
  addCaptureRows(form);
  return board_box;
}

// The board's inner corners and square side, the working distance and the live detection switch.
void StereoCalibrationStep::addBoardSettingRows(QFormLayout* form) {
  m_cols = new QSpinBox;
  m_cols->setRange(2, 30);
  m_rows = new QSpinBox;
  m_rows->setRange(2, 30);
  auto* size_row = new QHBoxLayout;
  size_row->addWidget(m_cols);
  size_row->addWidget(new QLabel("×"));
  size_row->addWidget(m_rows);
  form->addRow("Inner corners", size_row);
  m_square = new QDoubleSpinBox;
  m_square->setRange(1.0, 500.0);
  m_square->setDecimals(1);
  m_square->setSuffix(" mm");
  form->addRow("Square side", m_square);
  m_distance = new QDoubleSpinBox;
  m_distance->setRange(0.3, 20.0);
  m_distance->setDecimals(2);
  m_distance->setSuffix(" m");
  m_distance->setToolTip("Subject distance at which the epipolar error is stated in millimetres");
  form->addRow("Working distance", m_distance);
  m_live_box = new QCheckBox("Live detection");
  m_live_box->setChecked(true);
  form->addRow(m_live_box);
}

// The capture and calibrate buttons with the pair count and the calibration's progress.
void StereoCalibrationStep::addCaptureRows(QFormLayout* form) {
  auto* buttons = new QHBoxLayout;
  m_capture = new QPushButton("Capture pair");
  auto* clear = new QPushButton("Clear pairs");
  buttons->addWidget(m_capture);
  buttons->addWidget(clear);
  form->addRow(buttons);
  m_status = new QLabel;
  m_status->setWordWrap(true);
  form->addRow(m_status);
  m_calibrate = new QPushButton("Calibrate from the pairs");
  form->addRow(m_calibrate);
  m_progress = new QProgressBar;
  m_progress->setVisible(false);
  form->addRow(m_progress);
  connect(m_capture, &QPushButton::clicked, this, [this] { capturePair(); });
  connect(clear, &QPushButton::clicked, this, [this] { clearPairs(); });
  connect(m_calibrate, &QPushButton::clicked, this, [this] { startCalibration(); });
}

// The calibration in use: its origin, RMS and epipolar error (showResult).
QGroupBox* StereoCalibrationStep::buildResultBox() {
  auto* result_box = new QGroupBox("Calibration in use");
  auto* result_layout = new QVBoxLayout(result_box);
  m_result = new QLabel;
  m_result->setWordWrap(true);
  m_result->setTextInteractionFlags(Qt::TextSelectableByMouse);
  result_layout->addWidget(m_result);
  return result_box;
}

// The live detection's timer. One shot, started again after each detection: the detection runs
// on the GUI thread, so the next one waits at least three times as long as the last took (the
// window stays responsive on a slow machine).
void StereoCalibrationStep::createLiveTimer() {
  m_timer = new QTimer(this);
  m_timer->setSingleShot(true);
  m_timer->setInterval(kLiveIntervalMs);
  connect(m_timer, &QTimer::timeout, this, [this] {
    QElapsedTimer cost;
    cost.start();
    if (m_live_box->isChecked()) refreshLive();
    m_timer->start(std::max<int>(kLiveIntervalMs, static_cast<int>(3 * cost.elapsed())));
  });
}

// The board's size and the working distance as they are edited.
void StereoCalibrationStep::connectBoardSettings() {
  auto board_changed = [this] {
    m_board.inner_corners = {m_cols->value(), m_rows->value()};
    m_board.square_m = m_square->value() / 1000.0;
  };
  connect(m_cols, qOverload<int>(&QSpinBox::valueChanged), this, board_changed);
  connect(m_rows, qOverload<int>(&QSpinBox::valueChanged), this, board_changed);
  connect(m_square, qOverload<double>(&QDoubleSpinBox::valueChanged), this, board_changed);
  connect(m_distance, qOverload<double>(&QDoubleSpinBox::valueChanged), this, [this](double d) {
    m_distance_m = d;
    showResult();
  });
}

StereoCalibrationStep::~StereoCalibrationStep() {
  if (m_worker) m_worker->wait();
}

void StereoCalibrationStep::setBoard(const pipeline::ChessboardSpec& board) {
  m_board = board;
  const pipeline::ChessboardSpec copy = board;
  m_cols->setValue(copy.inner_corners.width);
  m_rows->setValue(copy.inner_corners.height);
  m_square->setValue(copy.square_m * 1000.0);
  m_board = copy;
}

void StereoCalibrationStep::setWorkingDistance(double metres) {
  m_distance->setValue(metres);
  m_distance_m = metres;
}

void StereoCalibrationStep::setLiveDetection(bool on) {
  m_live_box->setChecked(on);
}

void StereoCalibrationStep::setCalibration(const pipeline::StereoCalibration& calib, const QString& origin) {
  m_calib = calib;
  m_report.reset();
  m_origin = origin;
  m_error.clear();
  showResult();
  emit calibrationChanged(calib);
}

bool StereoCalibrationStep::loadFile(const QString& path) {
  try {
    const pipeline::StereoCalibration calib = pipeline::loadStereoCalibration(path.toStdString());
    setCalibration(calib, "loaded from " + path);
    return true;
  } catch (const std::exception& e) {
    m_error = QString("Not loaded: %1").arg(e.what());
    showResult();
    return false;
  }
}

bool StereoCalibrationStep::saveFile(const QString& path) {
  if (!m_calib) {
    m_error = "Nothing to save: no calibration yet.";
    showResult();
    return false;
  }
  try {
    pipeline::saveStereoCalibration(*m_calib, path.toStdString());
    m_origin += " · saved to " + path;
    m_error.clear();
    showResult();
    return true;
  } catch (const std::exception& e) {
    m_error = QString("Not saved: %1").arg(e.what());
    showResult();
    return false;
  }
}

void StereoCalibrationStep::drawDetections(const std::vector<cv::Point2f>& left,
                                           const std::vector<cv::Point2f>& right) {
  const std::vector<cv::Point2f>* found[2] = {&left, &right};
  StereoView* views[2] = {m_left, m_right};
  for (int s = 0; s < 2; ++s) {
    ImageOverlay overlay;
    // Boards captured so far, so the operator sees which parts of the image still lack one.
    for (const CapturedPair& p : m_pairs) {
      const auto& corners = s == 0 ? p.left_corners : p.right_corners;
      overlay.polylines.push_back({outline(corners, m_board.inner_corners), true, kCaptured});
    }
    const Rgb colour = !left.empty() && !right.empty() ? kFound : colours::kUnreachable;
    for (const auto& c : *found[s]) overlay.markers.push_back({c, 3.0, MarkerShape::Circle, colour});
    if (!found[s]->empty())
      overlay.polylines.push_back({outline(*found[s], m_board.inner_corners), true, colour});
    views[s]->setOverlay(overlay);
    views[s]->render();
  }
}

void StereoCalibrationStep::refreshLive() {
  if (!m_grabber || calibrating()) return;
  cv::Mat left, right;
  QString caption;
  if (!m_grabber(left, right, caption)) {
    m_live = "No frame: " + caption;
    refreshStatus();
    return;
  }
  m_left->setImage(left);
  m_right->setImage(right);
  m_left->setCaption(caption);
  m_right->setCaption(caption);
  const auto l = pipeline::detectChessboardPreview(left, m_board.inner_corners);
  const auto r = pipeline::detectChessboardPreview(right, m_board.inner_corners);
  m_live = !l.empty() && !r.empty() ? "Board found in both images: Capture to keep this pair."
           : l.empty() && r.empty() ? "Board not found in either image."
           : l.empty()              ? "Board not found in the left image."
                                    : "Board not found in the right image.";
  drawDetections(l, r);
  refreshStatus();
}

bool StereoCalibrationStep::capturePair() {
  if (!m_grabber) {
    m_live = "No frame source to capture from.";
    refreshStatus();
    return false;
  }
  cv::Mat left, right;
  QString caption;
  if (!m_grabber(left, right, caption)) {
    m_live = "No frame: " + caption;
    refreshStatus();
    return false;
  }
  m_left->setImage(left);
  m_right->setImage(right);
  m_left->setCaption(caption);
  m_right->setCaption(caption);
  CapturedPair pair;
  pair.left_corners = pipeline::detectChessboard(left, m_board.inner_corners);
  pair.right_corners = pipeline::detectChessboard(right, m_board.inner_corners);
  bool kept = false;
  if (pair.left_corners.empty() || pair.right_corners.empty()) {
    m_live = QString("Pair not kept: the %1x%2 board is not found completely in the %3.")
                 .arg(m_board.inner_corners.width)
                 .arg(m_board.inner_corners.height)
                 .arg(pair.left_corners.empty() && pair.right_corners.empty() ? "two images"
                      : pair.left_corners.empty()                             ? "left image"
                                                                              : "right image");
  } else if (!m_pairs.empty() && left.size() != m_pairs.front().images.left.size()) {
    m_live = "Pair not kept: its image size differs from the first pair's.";
  } else {
    pair.images = {caption.toStdString() + " (left)", caption.toStdString() + " (right)", left.clone(),
                   right.clone()};
    m_pairs.push_back(std::move(pair));
    m_live = QString("Pair %1 kept (%2).").arg(m_pairs.size()).arg(caption);
    kept = true;
  }
  drawDetections(kept ? std::vector<cv::Point2f>{} : pair.left_corners,
                 kept ? std::vector<cv::Point2f>{} : pair.right_corners);
  refreshStatus();
  return kept;
}

void StereoCalibrationStep::clearPairs() {
  m_pairs.clear();
  m_live = "Pairs cleared.";
  drawDetections({}, {});
  refreshStatus();
}

double StereoCalibrationStep::coverage(StereoSide side) const {
  if (m_pairs.empty()) return 0.0;
  std::vector<std::vector<cv::Point2f>> corners;
  for (const CapturedPair& p : m_pairs)
    corners.push_back(side == StereoSide::Left ? p.left_corners : p.right_corners);
  const cv::Mat& image =
      side == StereoSide::Left ? m_pairs.front().images.left : m_pairs.front().images.right;
  return cornerCoverage(corners, image.size());
}

void StereoCalibrationStep::refreshStatus() {
  QString text = QString("<b>%1 good pair%2</b> · coverage left %3 %, right %4 %")
                     .arg(m_pairs.size())
                     .arg(m_pairs.size() == 1 ? "" : "s")
                     .arg(coverage(StereoSide::Left) * 100.0, 0, 'f', 0)
                     .arg(coverage(StereoSide::Right) * 100.0, 0, 'f', 0);
  if (!m_pairs.empty() && coverage(StereoSide::Left) < 0.5)
    text += "<br>Move the board toward the image corners and edges not yet covered (blue outlines).";
  if (!m_live.isEmpty()) text += "<br>" + m_live.toHtmlEscaped();
  m_status->setText(text);
  m_calibrate->setEnabled(m_pairs.size() >= 3 && !calibrating());
}

QString StereoCalibrationStep::statusText() const {
  return m_status->text();
}
QString StereoCalibrationStep::resultText() const {
  return m_result->text();
}

bool StereoCalibrationStep::calibrating() const {
  return m_worker != nullptr;
}

bool StereoCalibrationStep::startCalibration() {
  if (calibrating()) return false;
  if (m_pairs.size() < 3) {
    m_error = QString("Calibration needs at least 3 good pairs; %1 captured.").arg(m_pairs.size());
    showResult();
    return false;
  }
  std::vector<pipeline::StereoImagePair> pairs;
  for (const CapturedPair& p : m_pairs) pairs.push_back(p.images);
  pipeline::StereoCalibrationOptions options;
  options.board = m_board;
  auto report = std::make_shared<pipeline::StereoCalibrationReport>();
  auto error = std::make_shared<std::string>();
  m_progress->setRange(0, static_cast<int>(pairs.size()));
  m_progress->setValue(0);
  m_progress->setFormat("detecting corners %v / %m, then calibrating…");
  m_progress->setVisible(true);
  // Seconds of work: on a worker thread, so the window keeps drawing and the live view runs.
  m_worker = QThread::create([this, pairs, options, report, error] {
    try {
      *report = pipeline::calibrateStereoFromChessboards(pairs, options, [this](int done, int) {
        QMetaObject::invokeMethod(
            m_progress, [bar = m_progress, done] { bar->setValue(done); }, Qt::QueuedConnection);
      });
    } catch (const std::exception& e) {
      *error = e.what();
    }
  });
  connect(m_worker, &QThread::finished, this, [this, report, error] {
    m_worker->deleteLater();
    m_worker = nullptr;
    m_progress->setVisible(false);
    if (!error->empty()) {
      m_error = QString("Calibration failed: %1").arg(QString::fromStdString(*error));
      showResult();
    } else {
      const pipeline::StereoCalibrationReport r = *report;
      setCalibration(r.calib, QString("calibrated from %1 of %2 pairs").arg(r.pairs_used).arg(r.pairs_total));
      m_report = r;
      showResult();
    }
    refreshStatus();
  });
  m_worker->start();
  refreshStatus();
  return true;
}

void StereoCalibrationStep::waitForCalibration() {
  while (calibrating()) {
    QEventLoop loop;
    QTimer::singleShot(20, &loop, &QEventLoop::quit);
    loop.exec();
  }
}

void StereoCalibrationStep::showResult() {
  QString text;
  if (!m_calib) {
    text = "No calibration yet.";
  } else {
    const pipeline::StereoCalibration& c = *m_calib;
    text = QString("<b>%1</b><br>%2×%3 px, baseline %4 mm, focal %5 px")
               .arg(m_origin.toHtmlEscaped())
               .arg(c.image_size.width)
               .arg(c.image_size.height)
               .arg(c.baseline() * 1e3, 0, 'f', 1)
               .arg(c.M1(0, 0), 0, 'f', 1);
    if (c.rms_px > 0.0) text += QString("<br>RMS reprojection error <b>%1 px</b>").arg(c.rms_px, 0, 'f', 3);
    if (m_report) {
      text += QString(" (left camera %1 px, right %2 px)")
                  .arg(m_report->left_rms_px, 0, 'f', 3)
                  .arg(m_report->right_rms_px, 0, 'f', 3);
      std::vector<cv::Point2f> left, right;
      for (std::size_t i = 0; i < m_report->left_corners.size(); ++i) {
        left.insert(left.end(), m_report->left_corners[i].begin(), m_report->left_corners[i].end());
        right.insert(right.end(), m_report->right_corners[i].begin(), m_report->right_corners[i].end());
      }
      const EpipolarError e = epipolarError(c, left, right, m_distance_m);
      text += QString(
                  "<br>Epipolar error <b>%1 px = %2 mm at %3 m</b> (%4 corners; mean ray gap %5 mm at the "
                  "board)")
                  .arg(e.mean_px, 0, 'f', 3)
                  .arg(e.mean_mm_at_distance, 0, 'f', 2)
                  .arg(m_distance_m, 0, 'f', 2)
                  .arg(e.points)
                  .arg(e.mean_ray_gap_mm, 0, 'f', 2);
      for (const auto& s : m_report->skipped)
        text += QString("<br>skipped %1: %2")
                    .arg(QString::fromStdString(s.left_name).toHtmlEscaped(),
                         QString::fromStdString(s.reason).toHtmlEscaped());
    }
  }
  if (!m_error.isEmpty())
    text += "<br><span style='color:#ff7070'><b>" + m_error.toHtmlEscaped() + "</b></span>";
  m_result->setText(text);
}

void StereoCalibrationStep::showEvent(QShowEvent* event) {
  QWidget::showEvent(event);
  m_timer->start(kLiveIntervalMs);
}

void StereoCalibrationStep::hideEvent(QHideEvent* event) {
  m_timer->stop();
  QWidget::hideEvent(event);
}

}  // namespace reachlab::widgets
