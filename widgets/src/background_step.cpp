#include "background_step.h"

#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QTimer>
#include <QVBoxLayout>
#include <opencv2/imgproc.hpp>

#include "mask_preview.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/stereo_view.h"
#include "step_page.h"
#include "vision_calibration_steps.h"

namespace reachlab::widgets {
namespace {

constexpr int kMaxMisses = 150;  // ~5 s at the timer's rate without a new frame: give up

QString error(const QString& text) {
  return "<span style='color:#ff7070'>" + text.toHtmlEscaped() + "</span>";
}

}  // namespace

BackgroundStep::BackgroundStep(QWidget* parent) : QWidget(parent), m_timer(new QTimer(this)) {
  const StepPage page = buildStepPage(
      *this,
      "Without a green screen the person is found as what differs from the empty room. Ask the subject to "
      "step out of view, then capture one second of the empty scene. The views show the learned scene; "
      "once the subject is back, Preview shows what the silhouette keeps (in colour). Shadows and light "
      "changes stay background.",
      "Left camera", "Right camera");
  m_views = page.views;
  QVBoxLayout* side = page.side;
  auto* box = new QGroupBox("Empty scene");
  auto* form = new QVBoxLayout(box);
  m_capture = new QPushButton("Capture the empty scene (1 s)");
  m_clear = new QPushButton("Forget it (back to the chroma key)");
  auto* preview = new QPushButton("Preview on the current frame");
  form->addWidget(m_capture);
  form->addWidget(preview);
  form->addWidget(m_clear);
  m_status = wrappedLabel("");
  m_status->setTextFormat(Qt::RichText);
  form->addWidget(m_status);
  side->addWidget(box);
  side->addStretch(1);

  m_timer->setInterval(33);
  connect(m_timer, &QTimer::timeout, this, [this] { captureFrame(); });
  connect(m_capture, &QPushButton::clicked, this, [this] {
    if (startCapture()) m_timer->start();
  });
  connect(m_clear, &QPushButton::clicked, this, [this] { clear(); });
  connect(preview, &QPushButton::clicked, this, [this] { refreshPreview(); });
  showStatus();
}

void BackgroundStep::setSettings(const pipeline::PipelineSettings& settings) {
  m_settings = settings;
}

bool BackgroundStep::startCapture(int frames) {
  cv::Mat left, right;
  QString caption;
  if (!m_grabber || !m_grabber(left, right, caption)) {
    m_message = error("No frame to capture: " + caption);
    showStatus();
    return false;
  }
  m_learner.start(left.size());
  m_target = std::max(1, frames);
  m_misses = 0;
  m_last_caption.clear();
  m_message = "Capturing: keep out of view…";
  showStatus();
  return true;
}

bool BackgroundStep::captureFrame() {
  if (m_target <= 0) return false;
  cv::Mat left, right;
  QString caption;
  const bool got = m_grabber && m_grabber(left, right, caption);
  if (!got || caption == m_last_caption) {  // the source has not moved on yet
    if (++m_misses > kMaxMisses) {
      m_message = error(QString("The capture stopped after %1 pairs: no new frame for 5 s (%2)")
                            .arg(m_learner.frames())
                            .arg(caption));
      m_target = 0;
      m_timer->stop();
      showStatus();
    }
    return false;
  }
  m_last_caption = caption;
  std::string problem;
  if (!m_learner.add(left, right, problem)) {
    m_message = error(QString::fromStdString(problem));
    m_target = 0;
    m_timer->stop();
    showStatus();
    return false;
  }
  if (m_learner.frames() >= m_target) finishCapture();
  return true;
}

void BackgroundStep::finishCapture() {
  m_target = 0;
  m_timer->stop();
  pipeline::StereoBackground learned;
  const pipeline::ModelFitResult fit = m_learner.finish(learned);
  m_learner = pipeline::BackgroundLearner{};
  if (!fit.ok) {
    m_message = error(QString::fromStdString(fit.error));
    showStatus();
    return;
  }
  m_background = learned;
  m_message = QString("Learned the empty scene from %1 pairs.").arg(learned.frames);
  showModel();
  emit backgroundLearned(*m_background);
}

void BackgroundStep::clear() {
  m_background.reset();
  m_fraction[0] = m_fraction[1] = 0.0;
  m_message = "The empty scene is forgotten: segmentation goes back to the chroma key.";
  for (StereoView* v : m_views) {
    v->setImage(cv::Mat());
    v->render();
  }
  showStatus();
  emit backgroundCleared();
}

// Each view's learned mean image, with its noisiest pixels (spread above 3 grey levels, where
// something moved during the capture) tinted.
void BackgroundStep::showModel() {
  for (int v = 0; v < 2 && m_background; ++v) {
    const pipeline::BackgroundImage& b = m_background->views[static_cast<std::size_t>(v)];
    cv::Mat mean8, noisy, shown;
    b.mean.convertTo(mean8, CV_8UC3);
    cv::compare(b.spread, 3.0, noisy, cv::CMP_GT);
    cv::bitwise_not(noisy, noisy);
    maskPreview(mean8, noisy, colours::kUnlabelled, 0.0, shown);
    m_views[v]->setImage(shown);
    m_views[v]->setCaption(
        QString("learned from %1 pairs; darkened: moved while capturing").arg(m_background->frames));
    m_views[v]->render();
  }
  showStatus();
}

void BackgroundStep::refreshPreview() {
  cv::Mat left, right;
  QString caption;
  if (!m_background) {
    m_message = error("Capture the empty scene first.");
    showStatus();
    return;
  }
  if (!m_grabber || !m_grabber(left, right, caption)) {
    m_message = error("No frame to preview: " + caption);
    showStatus();
    return;
  }
  pipeline::PipelineSettings settings = m_settings;
  settings.segmentation.method = pipeline::SegmentationMethod::EmptyScene;
  const cv::Mat* images[2] = {&left, &right};
  for (int v = 0; v < 2; ++v) {
    const SegmentationPreview p =
        previewSegmentation(*images[v], settings, &m_background->views[static_cast<std::size_t>(v)]);
    m_fraction[v] = maskFraction(p.silhouette);
    cv::Mat shown;
    maskPreview(*images[v], p.silhouette, colours::kSilhouette, 0.0, shown);
    m_views[v]->setImage(shown);
    m_views[v]->setCaption(caption + " · silhouette");
    m_views[v]->render();
  }
  m_message = QString("The subject covers %1 % (left), %2 % (right) of the frame.")
                  .arg(m_fraction[0] * 100.0, 0, 'f', 1)
                  .arg(m_fraction[1] * 100.0, 0, 'f', 1);
  showStatus();
}

QString BackgroundStep::statusText() const {
  return m_status->text();
}

void BackgroundStep::showStatus() {
  QString text = m_background ? QString("<b>Empty scene learned</b> from %1 pairs").arg(m_background->frames)
                              : QString("<b>No empty scene yet</b>: the chroma key segments");
  if (m_target > 0) text += QString("<br>Captured %1 of %2 pairs").arg(m_learner.frames()).arg(m_target);
  if (!m_message.isEmpty()) text += "<br>" + m_message;
  m_status->setText(text);
  m_capture->setEnabled(m_target == 0);
  m_clear->setEnabled(m_background.has_value());
}

}  // namespace reachlab::widgets
