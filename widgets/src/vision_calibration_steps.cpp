#include "vision_calibration_steps.h"

#include <QVTKOpenGLNativeWidget.h>

#include <QDoubleSpinBox>
#include <QEvent>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QMouseEvent>
#include <QPushButton>
#include <QSpinBox>
#include <QVBoxLayout>
#include <opencv2/imgproc.hpp>

#include "mask_preview.h"
#include "reachlab/widgets/image_overlay.h"
#include "reachlab/widgets/stereo_view.h"
#include "step_page.h"

namespace reachlab::widgets {
namespace {

constexpr Rgb kSkinTint{255, 60, 220};

// The blobs' ellipses as overlay polylines.
void addBlobs(const std::vector<pipeline::SkinBlob>& blobs, ImageOverlay& overlay) {
  for (const auto& blob : blobs) {
    std::vector<cv::Point> pts;
    cv::ellipse2Poly(cv::Point(cvRound(blob.ellipse.center.x), cvRound(blob.ellipse.center.y)),
                     cv::Size(cvRound(blob.ellipse.size.width / 2), cvRound(blob.ellipse.size.height / 2)),
                     cvRound(blob.ellipse.angle), 0, 360, 15, pts);
    ImageOverlay::Polyline line;
    line.closed = true;
    line.colour = colours::kHead;
    for (const auto& p : pts) line.points_px.emplace_back(p.x, p.y);
    overlay.polylines.push_back(std::move(line));
    overlay.markers.push_back({blob.centroid, 3.0, MarkerShape::Cross, colours::kHead});
  }
}

QString rgText(const pipeline::SkinSettings& skin) {
  return QString("skin model: mean r %1, g %2 (σ r %3, g %4)")
      .arg(skin.mean_rg[0], 0, 'f', 3)
      .arg(skin.mean_rg[1], 0, 'f', 3)
      .arg(std::sqrt(std::max(skin.cov_rg[0], 0.0)), 0, 'f', 3)
      .arg(std::sqrt(std::max(skin.cov_rg[2], 0.0)), 0, 'f', 3);
}

}  // namespace

SegmentationPreview previewSegmentation(const cv::Mat& bgr, const pipeline::PipelineSettings& settings,
                                        const pipeline::BackgroundImage* background) {
  SegmentationPreview out;
  if (bgr.empty() || bgr.type() != CV_8UC3) return out;
  pipeline::ColourClassifier classifier;
  classifier.configure(settings.segmentation, settings.skin);
  pipeline::ImageSegmenter segmenter;
  segmenter.configure(settings);
  pipeline::SceneBackgroundModel scene;
  scene.configure(settings.segmentation);
  if (background && !background->empty() && background->mean.size() == bgr.size()) {
    scene.setLearned(*background);
    segmenter.setSceneModel(&scene);
  }
  segmenter.process(bgr, classifier, out.blobs);
  out.silhouette = segmenter.silhouette().clone();
  out.skin = cv::Mat::zeros(bgr.size(), CV_8U);
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const unsigned char* s = out.silhouette.empty() ? nullptr : out.silhouette.ptr<unsigned char>(y);
    unsigned char* k = out.skin.ptr<unsigned char>(y);
    for (int x = 0; x < bgr.cols; ++x)
      if ((classifier.classOf(p[x]) & pipeline::ColourClassifier::kSkinBit) && (!s || s[x])) k[x] = 255;
  }
  return out;
}

// ---------------------------------------------------------------- chroma key

ChromaKeyStep::ChromaKeyStep(QWidget* parent) : QWidget(parent) {
  const StepPage page = buildStepPage(
      *this,
      "Ask the subject to step out of view and capture a few frames of the empty background; then learn "
      "the key colour. The views show what the silhouette keeps (in colour) on the current frame.",
      "Left camera · silhouette", "Right camera · silhouette");
  m_left = page.views[0];
  m_right = page.views[1];
  QVBoxLayout* side = page.side;
  auto* box = new QGroupBox("Chroma key");
  auto* form = new QFormLayout(box);
  auto* capture = new QPushButton("Capture background frame");
  auto* clear = new QPushButton("Clear");
  auto* row = new QHBoxLayout;
  row->addWidget(capture);
  row->addWidget(clear);
  form->addRow(row);
  auto* learn = new QPushButton("Learn key colour from the background");
  form->addRow(learn);
  m_hue = new QDoubleSpinBox;
  m_hue->setRange(0.0, 360.0);
  m_hue->setSuffix(" °");
  form->addRow("Key hue", m_hue);
  m_tolerance = new QDoubleSpinBox;
  m_tolerance->setRange(1.0, 90.0);
  m_tolerance->setSuffix(" °");
  form->addRow("Hue tolerance", m_tolerance);
  m_saturation = new QDoubleSpinBox;
  m_saturation->setRange(0.0, 1.0);
  m_saturation->setSingleStep(0.05);
  form->addRow("Min. saturation", m_saturation);
  auto* preview = new QPushButton("Preview on the current frame");
  form->addRow(preview);
  m_status = wrappedLabel("");
  form->addRow(m_status);
  side->addWidget(box);
  side->addStretch(1);

  connect(capture, &QPushButton::clicked, this, [this] { captureBackground(); });
  connect(clear, &QPushButton::clicked, this, [this] { clearBackground(); });
  connect(learn, &QPushButton::clicked, this, [this] { learnKey(); });
  connect(preview, &QPushButton::clicked, this, [this] { refreshPreview(); });
  auto edited = [this] {
    if (m_quiet) return;
    m_settings.segmentation.key_hue_deg = m_hue->value();
    m_settings.segmentation.key_hue_tolerance_deg = m_tolerance->value();
    m_settings.segmentation.key_min_saturation = m_saturation->value();
    emit settingsChanged(m_settings);
    refreshPreview();
  };
  for (QDoubleSpinBox* b : {m_hue, m_tolerance, m_saturation})
    connect(b, qOverload<double>(&QDoubleSpinBox::valueChanged), this, edited);
  showSettings();
}

void ChromaKeyStep::setSettings(const pipeline::PipelineSettings& settings) {
  m_settings = settings;
  showSettings();
}

void ChromaKeyStep::showSettings() {
  m_quiet = true;
  m_hue->setValue(m_settings.segmentation.key_hue_deg);
  m_tolerance->setValue(m_settings.segmentation.key_hue_tolerance_deg);
  m_saturation->setValue(m_settings.segmentation.key_min_saturation);
  m_quiet = false;
  QString text = QString("<b>%1 background frame%2</b> captured")
                     .arg(m_background.size())
                     .arg(m_background.size() == 1 ? "" : "s");
  text += QString("<br>Subject covers %1 % (left), %2 % (right) of the current frame")
              .arg(m_fraction[0] * 100.0, 0, 'f', 1)
              .arg(m_fraction[1] * 100.0, 0, 'f', 1);
  if (!m_message.isEmpty()) text += "<br>" + m_message;
  m_status->setText(text);
}

QString ChromaKeyStep::statusText() const {
  return m_status->text();
}

bool ChromaKeyStep::captureBackground() {
  cv::Mat left, right;
  QString caption;
  if (!m_grabber || !m_grabber(left, right, caption)) {
    m_message = "<span style='color:#ff7070'>No frame to capture: " + caption.toHtmlEscaped() + "</span>";
    showSettings();
    return false;
  }
  m_background.push_back(left.clone());
  m_background.push_back(right.clone());
  m_message = "Captured " + caption.toHtmlEscaped() + ".";
  showPreview(left, right, caption);
  return true;
}

void ChromaKeyStep::clearBackground() {
  m_background.clear();
  m_message = "Background frames cleared.";
  showSettings();
}

bool ChromaKeyStep::learnKey() {
  pipeline::SegmentationSettings seg = m_settings.segmentation;
  const pipeline::ModelFitResult fit =
      m_background.empty() ? pipeline::ModelFitResult{false, "no background frame captured yet", 0}
                           : pipeline::learnChromaKey(m_background, seg);
  if (!fit.ok) {
    m_message = "<span style='color:#ff7070'><b>Key not learned:</b> " +
                QString::fromStdString(fit.error).toHtmlEscaped() + "</span>";
    showSettings();
    return false;
  }
  m_settings.segmentation = seg;
  m_message = QString("Learned key hue %1° ± %2° from %3 pixels.")
                  .arg(seg.key_hue_deg, 0, 'f', 1)
                  .arg(seg.key_hue_tolerance_deg, 0, 'f', 1)
                  .arg(fit.samples);
  emit settingsChanged(m_settings);
  refreshPreview();
  return true;
}

void ChromaKeyStep::refreshPreview() {
  cv::Mat left, right;
  QString caption;
  if (!m_grabber || !m_grabber(left, right, caption)) {
    showSettings();
    return;
  }
  showPreview(left, right, caption);
}

void ChromaKeyStep::showPreview(const cv::Mat& left, const cv::Mat& right, const QString& caption) {
  const cv::Mat* images[2] = {&left, &right};
  StereoView* views[2] = {m_left, m_right};
  for (int s = 0; s < 2; ++s) {
    const SegmentationPreview p = previewSegmentation(*images[s], m_settings);
    m_fraction[s] = maskFraction(p.silhouette);
    cv::Mat shown;
    maskPreview(*images[s], p.silhouette, colours::kSilhouette, 0.0, shown);
    views[s]->setImage(shown);
    views[s]->setCaption(caption);
    views[s]->setOverlay({});
    views[s]->render();
  }
  showSettings();
}

// ---------------------------------------------------------------- skin sampling

SkinSamplingStep::SkinSamplingStep(QWidget* parent) : QWidget(parent) {
  const StepPage page = buildStepPage(
      *this,
      "Freeze a frame with the hands in view, then click on the back of a hand (either view, a few "
      "clicks on both hands). The views show the skin pixels the model keeps (magenta) and the blobs "
      "found.",
      "Left camera · skin", "Right camera · skin");
  m_left = page.views[0];
  m_right = page.views[1];
  for (StereoView* v : {m_left, m_right})
    if (auto* surface = v->findChild<QVTKOpenGLNativeWidget*>()) surface->installEventFilter(this);
  QVBoxLayout* side = page.side;
  auto* box = new QGroupBox("Skin samples");
  auto* form = new QFormLayout(box);
  auto* grab = new QPushButton("Freeze the current frame");
  form->addRow(grab);
  m_radius = new QSpinBox;
  m_radius->setRange(1, 40);
  m_radius->setValue(6);
  m_radius->setSuffix(" px");
  form->addRow("Sample radius", m_radius);
  auto* clear = new QPushButton("Clear samples");
  form->addRow(clear);
  m_status = wrappedLabel("");
  form->addRow(m_status);
  side->addWidget(box);
  side->addStretch(1);
  connect(grab, &QPushButton::clicked, this, [this] { grabFrame(); });
  connect(clear, &QPushButton::clicked, this, [this] { clearSamples(); });
  showPreview();
}

void SkinSamplingStep::setSettings(const pipeline::PipelineSettings& settings) {
  m_settings = settings;
  showPreview();
}

bool SkinSamplingStep::grabFrame() {
  cv::Mat left, right;
  QString caption;
  if (!m_grabber || !m_grabber(left, right, caption)) {
    m_message = "<span style='color:#ff7070'>No frame: " + caption.toHtmlEscaped() + "</span>";
    showPreview();
    return false;
  }
  setFrame(left, right, caption);
  return true;
}

void SkinSamplingStep::setFrame(const cv::Mat& left, const cv::Mat& right, const QString& caption) {
  m_frame[0] = left.clone();
  m_frame[1] = right.clone();
  m_caption = caption;
  clearSamples();
  m_message = "Frame frozen: click on a hand.";
  showPreview();
}

void SkinSamplingStep::clearSamples() {
  for (int s = 0; s < 2; ++s)
    m_selection[s] = m_frame[s].empty() ? cv::Mat() : cv::Mat::zeros(m_frame[s].size(), CV_8U);
  m_samples = 0;
  m_message = "Samples cleared.";
  showPreview();
}

bool SkinSamplingStep::sampleAt(StereoSide side, const cv::Point2d& px) {
  const int s = static_cast<int>(side);
  if (m_frame[s].empty()) {
    m_message = "<span style='color:#ff7070'>Freeze a frame first.</span>";
    showPreview();
    return false;
  }
  if (px.x < 0 || px.y < 0 || px.x >= m_frame[s].cols || px.y >= m_frame[s].rows) {
    m_message = "<span style='color:#ff7070'>That click is outside the image.</span>";
    showPreview();
    return false;
  }
  // Only pixels the silhouette keeps: a click at the hand's edge must not sample the backdrop.
  const SegmentationPreview seg = previewSegmentation(m_frame[s], m_settings);
  cv::Mat disc = cv::Mat::zeros(m_frame[s].size(), CV_8U);
  cv::circle(disc, cv::Point(cvRound(px.x), cvRound(px.y)), m_radius->value(), cv::Scalar(255), cv::FILLED);
  if (!seg.silhouette.empty()) cv::bitwise_and(disc, seg.silhouette, disc);
  const cv::Mat before = m_selection[s].clone();
  cv::bitwise_or(m_selection[s], disc, m_selection[s]);
  // Both views' samples train one model: side by side in one image.
  cv::Mat images, selection;
  cv::hconcat(m_frame[0], m_frame[1], images);
  cv::hconcat(m_selection[0], m_selection[1], selection);
  pipeline::SkinSettings skin = m_settings.skin;
  const pipeline::ModelFitResult fit = pipeline::trainSkinModel(images, selection, skin);
  if (!fit.ok) {
    m_selection[s] = before;
    m_message = "<span style='color:#ff7070'><b>Sample not used:</b> " +
                QString::fromStdString(fit.error).toHtmlEscaped() + "</span>";
    showPreview();
    return false;
  }
  m_settings.skin = skin;
  m_samples = fit.samples;
  m_message = QString("Trained on %1 pixels.").arg(fit.samples);
  emit settingsChanged(m_settings);
  showPreview();
  return true;
}

QString SkinSamplingStep::statusText() const {
  return m_status->text();
}

QWidget* SkinSamplingStep::clickSurface(StereoSide side) const {
  return view(side)->findChild<QVTKOpenGLNativeWidget*>();
}

bool SkinSamplingStep::eventFilter(QObject* watched, QEvent* event) {
  if (event->type() == QEvent::MouseButtonPress &&
      static_cast<QMouseEvent*>(event)->button() == Qt::LeftButton) {
    for (StereoSide side : {StereoSide::Left, StereoSide::Right}) {
      if (watched != clickSurface(side)) continue;
      cv::Point2d px;
      if (view(side)->imagePixelAt(static_cast<QMouseEvent*>(event)->pos(), px)) sampleAt(side, px);
      return true;
    }
  }
  return QWidget::eventFilter(watched, event);
}

void SkinSamplingStep::showPreview() {
  StereoView* views[2] = {m_left, m_right};
  for (int s = 0; s < 2; ++s) {
    if (m_frame[s].empty()) {
      m_blobs[s] = 0;
      continue;
    }
    const SegmentationPreview p = previewSegmentation(m_frame[s], m_settings);
    m_blobs[s] = static_cast<int>(p.blobs.size());
    // The frame at full brightness where skin is found, tinted; darkened elsewhere.
    cv::Mat shown;
    maskPreview(m_frame[s], p.skin, kSkinTint, 0.55, shown);
    ImageOverlay overlay;
    addBlobs(p.blobs, overlay);
    if (!m_selection[s].empty() && cv::countNonZero(m_selection[s]) > 0) {
      std::vector<std::vector<cv::Point>> contours;
      cv::findContours(m_selection[s].clone(), contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE);
      for (const auto& c : contours) {
        ImageOverlay::Polyline line;
        line.closed = true;
        line.colour = colours::kEpipolar;
        for (const auto& p2 : c) line.points_px.emplace_back(p2.x, p2.y);
        overlay.polylines.push_back(std::move(line));
      }
    }
    views[s]->setImage(shown);
    views[s]->setCaption(m_caption);
    views[s]->setOverlay(overlay);
    views[s]->render();
  }
  QString text = QString("<b>%1 sampled pixels</b> · blobs found: left %2, right %3<br>%4")
                     .arg(m_samples)
                     .arg(m_blobs[0])
                     .arg(m_blobs[1])
                     .arg(rgText(m_settings.skin));
  if (!m_message.isEmpty()) text += "<br>" + m_message;
  m_status->setText(text);
}

}  // namespace reachlab::widgets
