#include "reachlab/widgets/session_player.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>
#include <QSlider>
#include <QStyle>
#include <QTimer>
#include <QVBoxLayout>
#include <opencv2/imgproc.hpp>

#include "reachlab/sessions/reanalysis.h"
#include "reachlab/widgets/image_overlay.h"
#include "reachlab/widgets/overlay_builder.h"
#include "reachlab/widgets/scene_view.h"
#include "reachlab/widgets/stereo_view.h"

namespace reachlab::widgets {
namespace {

const char* kRecorded = "recorded";

const ik::Posture& invalidPosture() {
  static const ik::Posture p;
  return p;
}

}  // namespace

SessionPlayer::SessionPlayer(QWidget* parent) : QWidget(parent) {
  auto* root = new QVBoxLayout(this);
  auto* views = new QHBoxLayout;
  m_left = new StereoView("Left camera (recorded)");
  m_right = new StereoView("Right camera (recorded)");
  m_scene = new SceneView("Postures at this time");
  views->addWidget(m_left, 1);
  views->addWidget(m_right, 1);
  views->addWidget(m_scene, 1);
  root->addLayout(views, 1);

  auto* controls = new QHBoxLayout;
  auto* back = new QPushButton;
  back->setIcon(style()->standardIcon(QStyle::SP_MediaSkipBackward));
  back->setToolTip("Previous frame (,)");
  back->setShortcut(QKeySequence(","));
  m_play = new QPushButton;
  m_play->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
  m_play->setToolTip("Play / pause (Space)");
  m_play->setShortcut(QKeySequence(Qt::Key_Space));
  auto* forward = new QPushButton;
  forward->setIcon(style()->standardIcon(QStyle::SP_MediaSkipForward));
  forward->setToolTip("Next frame (.)");
  forward->setShortcut(QKeySequence("."));
  m_slider = new QSlider(Qt::Horizontal);
  m_slider->setRange(0, 0);
  m_analysis_box = new QComboBox;
  m_analysis_box->setToolTip("Which postures are shown: the recording's or a stored reanalysis");
  m_analysis_box->setMinimumWidth(160);
  controls->addWidget(back);
  controls->addWidget(m_play);
  controls->addWidget(forward);
  controls->addWidget(m_slider, 1);
  controls->addWidget(new QLabel("Analysis"));
  controls->addWidget(m_analysis_box);
  root->addLayout(controls);
  m_status = new QLabel("No session open.");
  m_status->setWordWrap(true);
  root->addWidget(m_status);

  m_timer = new QTimer(this);
  connect(m_timer, &QTimer::timeout, this, [this] {
    if (m_frame + 1 >= frameCount()) {
      pause();
      return;
    }
    seek(m_frame + 1);
  });
  connect(back, &QPushButton::clicked, this, [this] { step(-1); });
  connect(forward, &QPushButton::clicked, this, [this] { step(1); });
  connect(m_play, &QPushButton::clicked, this, [this] { playing() ? pause() : play(); });
  connect(m_slider, &QSlider::valueChanged, this, [this](int v) {
    if (!m_quiet) seek(v);
  });
  connect(m_analysis_box, &QComboBox::currentTextChanged, this, [this](const QString& name) {
    if (!m_quiet && !name.isEmpty()) showAnalysis(name);
  });
}

SessionPlayer::~SessionPlayer() = default;

bool SessionPlayer::open(const QString& path) {
  pause();
  try {
    auto reader = std::make_unique<sessions::SessionReader>(path.toStdString());
    m_reader = std::move(reader);
  } catch (const std::exception& e) {
    m_error = QString::fromStdString(e.what());
    m_status->setText("<span style='color:#ff7070'><b>Cannot open the session: " + m_error.toHtmlEscaped() +
                      "</b></span>");
    return false;
  }
  m_error.clear();
  m_path = path;
  m_analysis.reset();
  if (m_reader->metadata().calibration) m_scene->setCalibration(*m_reader->metadata().calibration);
  showRecordedScene();
  m_quiet = true;
  m_slider->setRange(0, std::max(0, frameCount() - 1));
  m_quiet = false;
  refreshAnalysisList();
  noteDamagedAnalyses();
  m_frame = 0;
  showFrame();
  m_scene->resetCamera();
  emit opened(path);
  return true;
}

// A damaged analysis is said on opening (as `report` warns), not only when it is picked.
void SessionPlayer::noteDamagedAnalyses() {
  m_analysis_notes.clear();
  try {
    for (const auto& d : sessions::damagedAnalyses(*m_reader))
      m_analysis_notes << QString("Analysis '%1' is damaged and cannot be shown: %2")
                              .arg(QString::fromStdString(d.name), QString::fromStdString(d.message));
  } catch (const std::exception& e) {  // /analyses itself
    m_analysis_notes << QString("The stored analyses cannot be read: %1").arg(e.what());
  }
}

QStringList SessionPlayer::warnings() const {
  QStringList out;
  if (!m_reader) return out;
  for (const auto& w : m_reader->warnings()) out << QString::fromStdString(w);
  out << m_analysis_notes;
  if (!m_scene_note.isEmpty()) out << m_scene_note;
  return out;
}

void SessionPlayer::showRecordedScene() {
  m_scene_recorded = ik::Scene{};
  m_scene_note.clear();
  try {
    if (auto scene = sessions::recordedScene(*m_reader)) m_scene_recorded = std::move(*scene);
  } catch (const std::exception& e) {
    m_scene_note = QString("The recorded scene is not shown: %1").arg(e.what());
  }
  m_scene->setObstacles(m_scene_recorded.obstacles);
  m_scene->setTargets(m_scene_recorded.targets);
  m_cloud.clear();
  m_cloud_frames = 0;
  m_scene->clearReachCloud();
  m_scene->setReachCloudVisible(true);
}

const std::vector<ik::FrameReach>* SessionPlayer::reachColumn() const {
  // A vision reanalysis recomputed the reach tags with its goals; otherwise the recording's.
  if (m_analysis && m_analysis->frames && !m_analysis->frames->reach.empty())
    return &m_analysis->frames->reach;
  return m_reader->frames().reach.empty() ? nullptr : &m_reader->frames().reach;
}

void SessionPlayer::updateCloud(std::size_t frame) {
  const std::vector<ik::FrameReach>* reach = reachColumn();
  if (!reach) return;
  if (frame + 1 < m_cloud_frames) {  // back in time: start the cloud again
    m_cloud.clear();
    m_cloud_frames = 0;
    m_scene->clearReachCloud();
  }
  std::vector<ik::ReachSample> added;
  for (std::size_t i = m_cloud_frames; i <= frame && i < reach->size(); ++i)
    for (std::size_t side = 0; side < 2; ++side)
      for (const ik::ReachSample& sample : {(*reach)[i].analytic[side], (*reach)[i].numeric[side]})
        if (sample.valid) {
          m_cloud.add(sample);
          added.push_back(sample);
        }
  m_cloud_frames = std::max(m_cloud_frames, std::min(frame + 1, reach->size()));
  m_scene->addReachSamples(added);
  std::vector<bool> reached;
  for (const ik::TargetReach& t : ik::summarizeReach(m_cloud, m_scene_recorded.targets).targets)
    reached.push_back(t.reached);
  m_scene->setTargetsReached(reached);
}

void SessionPlayer::close() {
  pause();
  m_reader.reset();
  m_path.clear();
  m_analysis.reset();
  m_result = pipeline::FrameResult{};
  m_status->setText("No session open.");
}

int SessionPlayer::frameCount() const {
  return m_reader ? static_cast<int>(m_reader->frameCount()) : 0;
}

void SessionPlayer::seek(int frame) {
  if (!m_reader || frameCount() == 0) return;
  m_frame = std::clamp(frame, 0, frameCount() - 1);
  showFrame();
}

void SessionPlayer::step(int delta) {
  pause();
  seek(m_frame + delta);
}

void SessionPlayer::play() {
  if (!m_reader || frameCount() < 2) return;
  if (m_frame + 1 >= frameCount()) seek(0);
  const double rate = m_reader->metadata().frame_rate > 0.0 ? m_reader->metadata().frame_rate : 30.0;
  m_timer->start(static_cast<int>(1000.0 / rate));
  m_play->setIcon(style()->standardIcon(QStyle::SP_MediaPause));
}

void SessionPlayer::pause() {
  m_timer->stop();
  m_play->setIcon(style()->standardIcon(QStyle::SP_MediaPlay));
}

bool SessionPlayer::playing() const {
  return m_timer->isActive();
}

QStringList SessionPlayer::analyses() const {
  QStringList out{kRecorded};
  if (m_reader)
    for (const auto& name : m_reader->analysisNames()) out << QString::fromStdString(name);
  return out;
}

void SessionPlayer::refreshAnalysisList() {
  m_quiet = true;
  const QString shown = analysisShown();
  m_analysis_box->clear();
  m_analysis_box->addItems(analyses());
  const int i = m_analysis_box->findText(shown);
  m_analysis_box->setCurrentIndex(i >= 0 ? i : 0);
  m_quiet = false;
}

void SessionPlayer::releaseFile() {
  pause();
  if (!m_reader) return;
  m_released_analysis = analysisShown();
  m_reader.reset();
  m_status->setText("Session closed while an analysis is written into it…");
}

void SessionPlayer::reloadAnalyses() {
  if (m_path.isEmpty()) return;
  // The reader loaded the file when opened: reopen to see analyses written since.
  const QString shown = m_reader ? analysisShown() : m_released_analysis;
  const int frame = m_frame;
  if (!open(m_path)) return;
  if (shown != kRecorded) showAnalysis(shown);
  seek(frame);
}

bool SessionPlayer::showAnalysis(const QString& name) {
  if (!m_reader) return false;
  if (name == kRecorded) {
    m_analysis.reset();
  } else {
    try {
      m_analysis = m_reader->readAnalysis(name.toStdString());
    } catch (const std::exception& e) {
      m_error = QString("Analysis '%1' not shown: %2").arg(name, e.what());
      showFrame();
      return false;
    }
  }
  m_error.clear();
  m_cloud_frames = m_reader->frameCount() + 1;  // the reach tags may differ: rebuild the cloud
  m_quiet = true;
  m_analysis_box->setCurrentIndex(std::max(0, m_analysis_box->findText(name)));
  m_quiet = false;
  showFrame();
  return true;
}

QString SessionPlayer::analysisShown() const {
  return m_analysis ? QString::fromStdString(m_analysis->name) : QString(kRecorded);
}

const ik::Posture& SessionPlayer::shownPosture(ik::SolverKind kind) const {
  if (!m_reader) return invalidPosture();
  return kind == ik::SolverKind::Analytic ? m_result.analytic : m_result.numeric;
}

QString SessionPlayer::statusText() const {
  return m_status->text();
}

void SessionPlayer::showFrame() {
  if (!m_reader || frameCount() == 0) return;
  const sessions::FrameColumns& f = m_reader->frames();
  const auto i = static_cast<std::size_t>(m_frame);
  m_result.index = f.index[i];
  m_result.t_s = f.t_s[i];
  m_result.goals = f.goals[i];
  m_result.truth = i < f.truth.size() ? f.truth[i] : std::nullopt;
  m_result.analytic = f.analytic[i];
  m_result.numeric = f.numeric[i];
  QString tracks = "recorded postures";
  if (m_analysis) {
    // An analysis replaces the recorded postures with its first track of each solver kind.
    m_result.analytic = ik::Posture{};
    m_result.numeric = ik::Posture{};
    bool have[2] = {false, false};
    QStringList names;
    for (const auto& track : m_analysis->tracks) {
      const int k = static_cast<int>(track.solver);
      if (have[k] || i >= track.postures.size()) continue;
      (k == 0 ? m_result.analytic : m_result.numeric) = track.postures[i];
      have[k] = true;
      names << QString::fromStdString(track.name);
    }
    tracks = QString("analysis '%1' (%2)").arg(QString::fromStdString(m_analysis->name), names.join(", "));
  }

  const auto& calib = m_reader->metadata().calibration;
  cv::Mat left, right;
  m_has_images = false;
  try {
    m_has_images = m_reader->readImages(i, left, right);
  } catch (const std::exception& e) {
    m_error = QString("Frame %1 images: %2").arg(m_frame).arg(e.what());
  }
  if (!m_has_images) {
    // No stored images: a plain background of the calibrated size keeps the overlays readable.
    const cv::Size size = calib && calib->image_size.area() > 0 ? calib->image_size : cv::Size(640, 480);
    left = cv::Mat(size, CV_8UC3, cv::Scalar(38, 32, 30));
    right = left.clone();
  }
  const QString caption = QString("frame %1 · t = %2 s%3")
                              .arg(m_result.index)
                              .arg(m_result.t_s, 0, 'f', 2)
                              .arg(m_has_images ? "" : " · no images stored");
  ImageOverlay overlay;
  OverlayOptions options;
  options.truth = m_result.truth.has_value();
  StereoView* views[2] = {m_left, m_right};
  const cv::Mat* images[2] = {&left, &right};
  for (int s = 0; s < 2; ++s) {
    views[s]->setImage(*images[s]);
    buildOverlay(m_result, calib ? &*calib : nullptr, static_cast<StereoSide>(s), options, overlay);
    views[s]->setOverlay(overlay);
    views[s]->setCaption(caption);
    views[s]->render();
  }
  showPostures(i, caption + " · " + tracks);

  m_quiet = true;
  m_slider->setValue(m_frame);
  m_quiet = false;
  showStatus(tracks);
  emit frameShown(m_frame);
}

void SessionPlayer::showPostures(std::size_t i, const QString& caption) {
  const std::pair<SkeletonSlot, const ik::Posture*> shown_slots[] = {
      {SkeletonSlot::Analytic, &m_result.analytic}, {SkeletonSlot::Numeric, &m_result.numeric}};
  for (const auto& [slot, posture] : shown_slots) {
    m_scene->setSkeletonVisible(slot, posture->valid);
    if (posture->valid) m_scene->setSkeleton(slot, posture->p_W);
  }
  m_scene->setSkeletonVisible(SkeletonSlot::Truth, m_result.truth.has_value());
  if (m_result.truth) m_scene->setSkeleton(SkeletonSlot::Truth, m_result.truth->p_W);
  m_scene->setGoals(m_result.goals);
  updateCloud(i);
  m_scene->setCaption(
      caption + (reachColumn() ? QString(" · cloud: %1 wrist samples so far").arg(m_cloud.samples().size())
                               : QString(" · no reach samples recorded")));
  m_scene->render();
}

void SessionPlayer::showStatus(const QString& tracks) {
  const sessions::FrameColumns& f = m_reader->frames();
  const auto& rec = m_reader->recording();
  QString text = QString("<b>%1</b> · frame %2 / %3 · t = %4 s of %5 s · %6 · showing %7")
                     .arg(QString::fromStdString(m_reader->path()).toHtmlEscaped())
                     .arg(m_frame + 1)
                     .arg(frameCount())
                     .arg(m_result.t_s, 0, 'f', 2)
                     .arg(f.t_s.empty() ? 0.0 : f.t_s.back() - f.t_s.front(), 0, 'f', 2)
                     .arg(QString::fromStdString(rec.state).toHtmlEscaped())
                     .arg(tracks.toHtmlEscaped());
  if (rec.frames_dropped > 0) text += QString(" · %1 frames dropped while recording").arg(rec.frames_dropped);
  if (!m_scene_note.isEmpty())
    text += "<br><span style='color:#e0b050'>" + m_scene_note.toHtmlEscaped() + "</span>";
  for (const auto& w : m_reader->warnings())
    text += "<br><span style='color:#e0b050'>" + QString::fromStdString(w).toHtmlEscaped() + "</span>";
  for (const auto& note : m_analysis_notes)
    text += "<br><span style='color:#e0b050'>" + note.toHtmlEscaped() + "</span>";
  if (!m_error.isEmpty())
    text += "<br><span style='color:#ff7070'><b>" + m_error.toHtmlEscaped() + "</b></span>";
  m_status->setText(text);
}

}  // namespace reachlab::widgets
