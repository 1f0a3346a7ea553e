#include "reachlab/widgets/calibration_flow.h"

#include <QFile>
#include <QFileDialog>
#include <QHBoxLayout>
#include <QLabel>
#include <QListWidget>
#include <QPushButton>
#include <QStackedWidget>
#include <QVBoxLayout>

#include "background_step.h"
#include "reachlab/widgets/skeleton_calibration_step.h"
#include "stereo_calibration_step.h"
#include "vision_calibration_steps.h"

namespace reachlab::widgets {
namespace {

QString cm(double m) {
  return QString::number(m * 100.0, 'f', 1) + " cm";
}

}  // namespace

CalibrationFlow::CalibrationFlow(QWidget* parent) : QWidget(parent) {
  auto* root = new QHBoxLayout(this);
  m_steps = new QListWidget;
  m_steps->addItems(
      {"1  Stereo rig", "2  Chroma key", "3  Empty scene", "4  Skin", "5  Skeleton", "6  Apply"});
  m_steps->setFixedWidth(150);
  root->addWidget(m_steps);
  m_pages = new QStackedWidget;
  root->addWidget(m_pages, 1);

  addStepPages();
  m_pages->addWidget(buildApplyPage());
  connectSteps();
  m_steps->setCurrentRow(0);
  refreshSummary();
}

// The pages of steps 1 to 5, in the list's order.
void CalibrationFlow::addStepPages() {
  m_stereo = new StereoCalibrationStep;
  m_chroma = new ChromaKeyStep;
  m_background_step = new BackgroundStep;
  m_skin = new SkinSamplingStep;
  m_skeleton_step = new SkeletonCalibrationStep;
  m_pages->addWidget(m_stereo);
  m_pages->addWidget(m_chroma);
  m_pages->addWidget(m_background_step);
  m_pages->addWidget(m_skin);
  m_pages->addWidget(m_skeleton_step);
}

// Step 6: the summary, saving and loading the vision settings, and the Apply button.
QWidget* CalibrationFlow::buildApplyPage() {
  auto* apply_page = new QWidget;
  auto* apply_layout = new QVBoxLayout(apply_page);
  m_summary = new QLabel;
  m_summary->setWordWrap(true);
  m_summary->setTextInteractionFlags(Qt::TextSelectableByMouse);
  apply_layout->addWidget(m_summary);
  auto* file_row = new QHBoxLayout;
  auto* save = new QPushButton("Save vision settings…");
  auto* load = new QPushButton("Load vision settings…");
  file_row->addWidget(save);
  file_row->addWidget(load);
  file_row->addStretch(1);
  apply_layout->addLayout(file_row);
  m_apply = new QPushButton("Apply: initialise both solvers with this calibration and skeleton");
  apply_layout->addWidget(m_apply);
  apply_layout->addStretch(1);
  connect(m_apply, &QPushButton::clicked, this, [this] { apply(); });
  connect(save, &QPushButton::clicked, this, [this] {
    const QString path =
        QFileDialog::getSaveFileName(this, "Save vision settings", "vision_settings.json", "JSON (*.json)");
    if (!path.isEmpty()) saveSettings(path);
  });
  connect(load, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getOpenFileName(this, "Load vision settings", {}, "JSON (*.json)");
    if (!path.isEmpty()) loadSettings(path);
  });
  return apply_page;
}

// The step list turns the pages; each step's result updates the flow's state and summary.
void CalibrationFlow::connectSteps() {
  connect(m_steps, &QListWidget::currentRowChanged, this, [this](int row) {
    if (row < 0) return;
    m_pages->setCurrentIndex(row);
    // The skeleton is clicked on one still frame: take it when the step opens the first time.
    if (row == static_cast<int>(CalibrationStepId::Skeleton) && !m_skeleton_frame_taken) grabSkeletonFrame();
    refreshSummary();
  });
  connect(m_stereo, &StereoCalibrationStep::calibrationChanged, this,
          [this](const pipeline::StereoCalibration& c) {
            m_calib = c;
            m_skeleton_step->setCalibration(c);
            refreshSummary();
          });
  connect(m_chroma, &ChromaKeyStep::settingsChanged, this, [this](const pipeline::PipelineSettings& s) {
    m_chroma_learned = true;
    settingsEdited(s);
  });
  connect(m_background_step, &BackgroundStep::backgroundLearned, this,
          [this](const pipeline::StereoBackground& b) {
            m_background = b;
            settingsEdited(m_settings);
          });
  connect(m_background_step, &BackgroundStep::backgroundCleared, this, [this] {
    m_background.reset();
    settingsEdited(m_settings);
  });
  connect(m_skin, &SkinSamplingStep::settingsChanged, this, [this](const pipeline::PipelineSettings& s) {
    m_skin_trained = true;
    settingsEdited(s);
  });
  connect(m_skeleton_step, &SkeletonCalibrationStep::skeletonAccepted, this,
          [this](const ik::CalibrationJoints& j, const ik::Skeleton& s) {
            m_joints = j;
            m_skeleton = s;
            refreshSummary();
            showStep(CalibrationStepId::Apply);
          });
}

void CalibrationFlow::setFrameGrabber(FrameGrabber grabber) {
  m_grabber = grabber;
  m_stereo->setFrameGrabber(grabber);
  m_chroma->setFrameGrabber(grabber);
  m_background_step->setFrameGrabber(grabber);
  m_skin->setFrameGrabber(grabber);
}

void CalibrationFlow::setCalibration(const pipeline::StereoCalibration& calib, const QString& origin) {
  m_stereo->setCalibration(calib, origin);  // emits calibrationChanged → m_calib, skeleton step
}

void CalibrationFlow::setSettings(const pipeline::PipelineSettings& settings) {
  m_settings = settings;
  m_chroma->setSettings(settings);
  m_background_step->setSettings(settings);
  m_skin->setSettings(settings);
  refreshSummary();
}

void CalibrationFlow::settingsEdited(const pipeline::PipelineSettings& settings) {
  // Each vision step edits its own part; keep the other's.
  m_settings.segmentation = m_chroma_learned ? m_chroma->settings().segmentation : settings.segmentation;
  m_settings.skin = m_skin_trained ? m_skin->settings().skin : settings.skin;
  // A learned empty scene is what segments; without one the chroma key does.
  if (m_background)
    m_settings.segmentation.method = pipeline::SegmentationMethod::EmptyScene;
  else if (m_settings.segmentation.method == pipeline::SegmentationMethod::EmptyScene)
    m_settings.segmentation.method = pipeline::SegmentationMethod::ChromaKey;
  m_background_step->setSettings(m_settings);
  m_chroma->setSettings(m_settings);
  m_skin->setSettings(m_settings);
  refreshSummary();
}

void CalibrationFlow::showStep(CalibrationStepId step) {
  m_steps->setCurrentRow(static_cast<int>(step));
}

CalibrationStepId CalibrationFlow::currentStep() const {
  return static_cast<CalibrationStepId>(m_pages->currentIndex());
}

bool CalibrationFlow::grabSkeletonFrame() {
  cv::Mat left, right;
  QString caption;
  if (!m_grabber || !m_grabber(left, right, caption)) return false;
  m_skeleton_step->setImages(left, right, caption);
  m_skeleton_frame_taken = true;
  emit skeletonFrameTaken(caption);
  return true;
}

bool CalibrationFlow::saveSettings(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    m_message = QString("Cannot write %1: %2").arg(path, file.errorString());
    refreshSummary();
    return false;
  }
  file.write(QByteArray::fromStdString(pipeline::settingsToJson(m_settings)));
  m_message = "Saved the vision settings to " + path;
  refreshSummary();
  return true;
}

bool CalibrationFlow::loadSettings(const QString& path) {
  QFile file(path);
  if (!file.open(QIODevice::ReadOnly)) {
    m_message = QString("Cannot read %1: %2").arg(path, file.errorString());
    refreshSummary();
    return false;
  }
  try {
    setSettings(pipeline::settingsFromJson(file.readAll().toStdString()));
  } catch (const std::exception& e) {
    m_message = QString("Not loaded, %1: %2").arg(path, e.what());
    refreshSummary();
    return false;
  }
  m_chroma_learned = m_skin_trained = true;
  m_message = "Loaded the vision settings from " + path;
  refreshSummary();
  return true;
}

bool CalibrationFlow::apply() {
  if (!m_calib || !m_skeleton || !m_joints) {
    m_message = !m_calib ? "Cannot apply: no stereo calibration (step 1)."
                         : "Cannot apply: no accepted skeleton (step 5).";
    refreshSummary();
    return false;
  }
  CalibrationOutcome outcome{*m_calib, m_settings, *m_joints, *m_skeleton, m_background};
  m_message =
      "Applied: calibration, vision settings and skeleton handed to the workstation for both solvers.";
  refreshSummary();
  emit calibrationApplied(outcome);
  return true;
}

QString CalibrationFlow::summaryText() const {
  return m_summary->text();
}

void CalibrationFlow::refreshSummary() {
  auto mark = [](bool done) { return done ? QString("✔") : QString("✗"); };
  QString text = "<h3>Calibration summary</h3>";
  text += mark(m_calib.has_value()) + " <b>Stereo rig</b>: ";
  if (m_calib)
    text +=
        QString("%1×%2 px, baseline %3 mm%4")
            .arg(m_calib->image_size.width)
            .arg(m_calib->image_size.height)
            .arg(m_calib->baseline() * 1e3, 0, 'f', 1)
            .arg(m_calib->rms_px > 0 ? QString(", RMS %1 px").arg(m_calib->rms_px, 0, 'f', 3) : QString());
  else
    text += "missing";
  text += "<br>" + mark(m_chroma_learned) + " <b>Chroma key</b>: " +
          QString("hue %1° ± %2°%3")
              .arg(m_settings.segmentation.key_hue_deg, 0, 'f', 1)
              .arg(m_settings.segmentation.key_hue_tolerance_deg, 0, 'f', 1)
              .arg(m_chroma_learned ? "" : " (defaults)");
  text +=
      "<br>" + mark(m_background.has_value()) + " <b>Empty scene</b>: " +
      (m_background
           ? QString("learned from %1 pairs: the person is what differs from it").arg(m_background->frames)
           : QString("none (the chroma key segments)"));
  text += "<br>" + mark(m_skin_trained) + " <b>Skin model</b>: " +
          QString("mean rg (%1, %2)%3")
              .arg(m_settings.skin.mean_rg[0], 0, 'f', 3)
              .arg(m_settings.skin.mean_rg[1], 0, 'f', 3)
              .arg(m_skin_trained ? "" : " (defaults)");
  text += "<br>" + mark(m_skeleton.has_value()) + " <b>Skeleton</b>: ";
  if (m_skeleton)
    text += QString("height %1 m, upper arms %2 / %3, forearms %4 / %5, shoulders %6")
                .arg(m_skeleton->subject_height, 0, 'f', 3)
                .arg(cm(m_skeleton->upper_arm_length[0]), cm(m_skeleton->upper_arm_length[1]),
                     cm(m_skeleton->forearm_length[0]), cm(m_skeleton->forearm_length[1]),
                     cm(m_skeleton->shoulder_width));
  else
    text += "not accepted yet";
  if (!m_message.isEmpty()) text += "<p>" + m_message.toHtmlEscaped() + "</p>";
  m_summary->setText(text);
  m_apply->setEnabled(m_calib.has_value() && m_skeleton.has_value());
}

}  // namespace reachlab::widgets
