// Playback of a recorded session: a timeline (play, pause, step, seek) over the recording,
// the stereo views showing the stored frame with the overlays and the 3D view the postures at
// that time, for the recording itself or any stored reanalysis, in the recorded scene: its
// obstacles, its targets (green once reached up to this frame) and the reach cloud of both
// solvers' wrist samples up to this frame.
#pragma once

#include <QWidget>
#include <memory>
#include <optional>
#include <string>

#include "reachlab/ik/posture.h"
#include "reachlab/ik/reach.h"
#include "reachlab/ik/scene.h"
#include "reachlab/pipeline/frame/frame_result.h"
#include "reachlab/sessions/session_reader.h"

class QComboBox;
class QLabel;
class QPushButton;
class QSlider;
class QTimer;

namespace reachlab::widgets {

class SceneView;
class StereoView;

class SessionPlayer : public QWidget {
  Q_OBJECT
 public:
  explicit SessionPlayer(QWidget* parent = nullptr);
  ~SessionPlayer() override;

  // Opens and validates the file (SessionReader); false with the reader's message shown.
  bool open(const QString& path);
  void close();
  bool isOpen() const { return m_reader != nullptr; }
  const sessions::SessionReader* reader() const { return m_reader.get(); }

  int frameCount() const;
  int currentFrame() const { return m_frame; }
  void seek(int frame);  // clamped to the recording
  void step(int delta);
  void play();
  void pause();
  bool playing() const;

  // "recorded" or the name of a stored analysis; false when the name is unknown.
  bool showAnalysis(const QString& name);
  QString analysisShown() const;
  QStringList analyses() const;  // "recorded" first, then the stored analyses
  // Closes the file but remembers it, the frame and the analysis shown (HDF5 cannot write an
  // analysis into a file this program has open); reloadAnalyses() reopens it.
  void releaseFile();
  // Reopens the file (after releaseFile or a reanalysis) to see analyses written since,
  // keeping the frame and analysis shown.
  void reloadAnalyses();

  // What the views show now (for tests): the postures drawn and the frame's time.
  const ik::Posture& shownPosture(ik::SolverKind kind) const;
  double shownTime() const { return m_result.t_s; }
  bool shownImages() const { return m_has_images; }
  // The recorded scene (empty when the session has none) and the cloud up to the frame shown.
  const ik::Scene& scene() const { return m_scene_recorded; }
  std::size_t cloudSampleCount() const { return m_cloud.samples().size(); }
  // The 3D view, for layers others add (the predicted reach envelope).
  SceneView& sceneView() { return *m_scene; }
  QString statusText() const;
  QString errorText() const { return m_error; }  // why the last open or read failed (plain text)
  // What the open session's status line warns about (plain text): the reader's warnings (a
  // recording cut short), stored analyses that cannot be read, a recorded scene not shown.
  QStringList warnings() const;

 signals:
  void frameShown(int frame);
  void opened(const QString& path);

 private:
  void showFrame();
  void showPostures(std::size_t frame, const QString& caption);  // the 3D view
  void showStatus(const QString& tracks);                        // the line under the timeline
  void refreshAnalysisList();
  void showRecordedScene();
  void noteDamagedAnalyses();
  void updateCloud(std::size_t frame);  // samples of frames [0, frame]; targets reached so far
  const std::vector<ik::FrameReach>* reachColumn() const;

  std::unique_ptr<sessions::SessionReader> m_reader;
  QString m_path;  // the file open (or released)
  QString m_released_analysis;
  std::optional<sessions::Analysis> m_analysis;  // empty: the recording's postures
  int m_frame = 0;
  pipeline::FrameResult m_result;  // the frame on screen, rebuilt from the session's columns
  bool m_has_images = false;
  QString m_error;
  QString m_scene_note;          // why the recorded scene is not shown, when it is not
  QStringList m_analysis_notes;  // the stored analyses that cannot be read, and why
  ik::Scene m_scene_recorded;
  ik::ReachCloud m_cloud{ik::ReachSettings{}, 1 << 12};
  std::size_t m_cloud_frames = 0;  // frames [0, m_cloud_frames) are in the cloud

  StereoView* m_left;
  StereoView* m_right;
  SceneView* m_scene;
  QSlider* m_slider;
  QPushButton* m_play;
  QComboBox* m_analysis_box;
  QLabel* m_status;
  QTimer* m_timer;
  bool m_quiet = false;
};

}  // namespace reachlab::widgets
