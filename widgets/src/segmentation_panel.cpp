#include "reachlab/widgets/segmentation_panel.h"

#include <QComboBox>
#include <QDateTime>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QImage>
#include <QLabel>
#include <QPixmap>
#include <QPushButton>
#include <QVBoxLayout>
#include <opencv2/imgproc.hpp>

#include "mask_preview.h"
#include "reachlab/widgets/palette.h"

namespace reachlab::widgets {
namespace {

constexpr int kThumbnailWidth = 132;
constexpr qint64 kPreviewIntervalMs = 200;

// A small copy of a BGR image for a label.
QPixmap thumbnail(const cv::Mat& bgr) {
  if (bgr.empty() || bgr.type() != CV_8UC3) return {};
  cv::Mat small, rgb;
  const double scale = static_cast<double>(kThumbnailWidth) / bgr.cols;
  cv::resize(bgr, small, cv::Size(), scale, scale, cv::INTER_AREA);
  cv::cvtColor(small, rgb, cv::COLOR_BGR2RGB);
  const QImage image(rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step), QImage::Format_RGB888);
  return QPixmap::fromImage(image.copy());
}

QLabel* imageLabel(const QString& tip) {
  auto* label = new QLabel;
  label->setFixedSize(kThumbnailWidth, kThumbnailWidth * 3 / 4);
  label->setAlignment(Qt::AlignCenter);
  label->setStyleSheet("background: #1e2026; color: #888;");
  label->setToolTip(tip);
  return label;
}

}  // namespace

SegmentationPanel::SegmentationPanel(QWidget* parent)
    : QWidget(parent),
      m_method(new QComboBox),
      m_state(new QLabel),
      m_capture(new QPushButton("Capture empty scene (1 s)")),
      m_clear(new QPushButton("Forget")),
      m_model_image(imageLabel("The learned empty scene (left camera)")),
      m_mask_image(imageLabel("The current frame's silhouette (left camera)")) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* box = new QGroupBox("Segmentation");
  auto* form = new QFormLayout(box);
  m_method->addItem("Chroma key (green studio)", static_cast<int>(pipeline::SegmentationMethod::ChromaKey));
  m_method->addItem("Empty scene (ordinary room)",
                    static_cast<int>(pipeline::SegmentationMethod::EmptyScene));
  m_method->addItem("Adaptive background (MOG2)",
                    static_cast<int>(pipeline::SegmentationMethod::BackgroundModel));
  m_method->setToolTip(
      "How the person is separated from the background. Empty scene: a model of the room learned while "
      "nobody is in view; shadows and light changes stay background.");
  form->addRow("Method", m_method);
  m_state->setWordWrap(true);
  m_state->setTextFormat(Qt::RichText);
  form->addRow(m_state);
  auto* buttons = new QHBoxLayout;
  m_capture->setToolTip("Step out of view first: the next second of frames is learned as the empty scene");
  buttons->addWidget(m_capture, 1);
  buttons->addWidget(m_clear);
  form->addRow(buttons);
  auto* images = new QHBoxLayout;
  images->addWidget(m_model_image);
  images->addWidget(m_mask_image);
  form->addRow(images);
  layout->addWidget(box);

  connect(m_method, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    refreshState();
    if (!m_quiet) emit methodChanged(method());
  });
  connect(m_capture, &QPushButton::clicked, this, [this] {
    m_capturing = true;
    m_message.clear();
    refreshState();
    emit captureRequested(kCaptureFrames);
  });
  connect(m_clear, &QPushButton::clicked, this, [this] { emit clearRequested(); });
  setBackground(std::nullopt, {});
}

void SegmentationPanel::setMethod(pipeline::SegmentationMethod method) {
  m_quiet = true;
  m_method->setCurrentIndex(m_method->findData(static_cast<int>(method)));
  m_quiet = false;
  refreshState();
}

pipeline::SegmentationMethod SegmentationPanel::method() const {
  return static_cast<pipeline::SegmentationMethod>(m_method->currentData().toInt());
}

void SegmentationPanel::setBackground(const std::optional<pipeline::StereoBackground>& background,
                                      const QString& origin) {
  m_has_background = background && !background->empty();
  m_background_frames = m_has_background ? background->frames : 0;
  m_origin = origin;
  m_capturing = false;
  if (m_has_background) {
    cv::Mat mean8;
    background->views[0].mean.convertTo(mean8, CV_8UC3);
    m_model_image->setPixmap(thumbnail(mean8));
  } else {
    m_model_image->setPixmap({});
    m_model_image->setText("no empty scene");
  }
  m_clear->setEnabled(m_has_background);
  refreshState();
}

void SegmentationPanel::setCaptureMessage(const QString& text, bool error) {
  m_message = text;
  m_message_is_error = error;
  if (error) m_capturing = false;
  refreshState();
}

void SegmentationPanel::showFrame(const cv::Mat& left, const pipeline::VisionResult& vision) {
  m_capturing = vision.capturing_background;
  m_gain = {vision.views[0].scene_gain, vision.views[1].scene_gain};
  const qint64 now = QDateTime::currentMSecsSinceEpoch();
  if (m_last_preview_ms >= 0 && now - m_last_preview_ms < kPreviewIntervalMs) return;
  m_last_preview_ms = now;
  cv::Mat shown;
  maskPreview(left, vision.views[0].silhouette, colours::kSilhouette, 0.35, shown);
  m_mask_image->setPixmap(thumbnail(shown));
  refreshState();
}

QString SegmentationPanel::stateText() const {
  return m_state->text();
}

void SegmentationPanel::refreshState() {
  const bool scene = method() == pipeline::SegmentationMethod::EmptyScene;
  QString text;
  if (m_capturing) {
    text = "<b>Capturing the empty scene…</b> keep out of view.";
  } else if (scene && !m_has_background) {
    text =
        "<span style='color:#ff7070'><b>No empty scene captured:</b> nothing is segmented. Step out of view "
        "and press Capture (or Calibration ▸ Empty scene).</span>";
  } else if (m_has_background) {
    text = QString("Empty scene learned from %1 pairs%2.")
               .arg(m_background_frames)
               .arg(m_origin.isEmpty() ? "" : " (" + m_origin.toHtmlEscaped() + ")");
    if (scene)
      text += QString(" Light now ×%1 / ×%2 of it.").arg(m_gain[0], 0, 'f', 2).arg(m_gain[1], 0, 'f', 2);
  } else if (method() == pipeline::SegmentationMethod::ChromaKey) {
    text = "The green studio's key colour (Calibration ▸ Chroma key).";
  } else {
    text = "Learns the background while it runs: a person who stands still fades into it.";
  }
  if (!m_message.isEmpty())
    text +=
        "<br>" + (m_message_is_error ? "<span style='color:#ff7070'>" + m_message.toHtmlEscaped() + "</span>"
                                     : m_message.toHtmlEscaped());
  m_state->setText(text);
  m_capture->setEnabled(!m_capturing);
}

}  // namespace reachlab::widgets
