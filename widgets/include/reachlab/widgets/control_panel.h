// The side panel's source and settings controls: which frame source to open, the solver
// parameters adjustable live (PIK step count, damping and task hierarchy, analytic trunk
// weight and trunk model) and what the views show. It only emits values; the app turns them into Runner
// commands.
#pragma once

#include <QWidget>
#include <string>
#include <vector>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/performer/simulated_operator.h"
#include "reachlab/widgets/overlay_builder.h"

class QCheckBox;
class QComboBox;
class QDoubleSpinBox;
class QLineEdit;
class QPushButton;
class QRadioButton;
class QSlider;
class QSpinBox;
class QStackedWidget;

namespace reachlab::widgets {

enum class SourceKind : int { Synthetic = 0, Bvh, VideoPair, ImageFolders, Cameras };

struct SourceRequest {
  SourceKind kind = SourceKind::Synthetic;
  std::string motion;          // Synthetic: built-in motion name
  int room_style = -1;         // Synthetic, Bvh: a textured room of this style (-1: the green studio)
  std::string path_a, path_b;  // Bvh: path_a; VideoPair / ImageFolders: left, right
  int camera_a = 0, camera_b = 1;
  std::string calibration_path;  // stereo calibration file for video, image and camera sources
  bool real_time = true;         // pace to the source's timestamps
  bool loop = true;              // restart at the end
  std::string skeleton_map;      // Bvh: the BVH joint mapping file (empty: CMU joint names)
  // Synthetic / Bvh: the solvers' skeleton as an operator clicks it on a frame of the clip.
  pipeline::OperatorOptions calibration;
};

// Defaults are the solvers' own (ik::PikSettings, ik::AnalyticSettings).
struct SolverTuning {
  int pik_steps = 5;          // numeric IK convergence steps per frame
  double pik_damping = 0.01;  // damping of the wrist tasks' damped least squares, metres
  double trunk_weight = 0.5;  // analytic IK: weight of the hands in the trunk's transversal axis, [0, 1]
  // The model variants the CLI selects with --pik-hierarchy and --analytic-trunk.
  ik::PikHierarchy pik_hierarchy = ik::PikSettings{}.hierarchy;
  ik::AnalyticTrunkModel trunk_model = ik::AnalyticSettings{}.trunk_model;
  // The ReachLab PIK's body (--pik-body): the rigid lower body on the virtual foot, or on legs.
  ik::BodyLayout pik_body = ik::PikSettings{}.body.layout;
  bool operator==(const SolverTuning& o) const {
    return pik_steps == o.pik_steps && pik_damping == o.pik_damping && trunk_weight == o.trunk_weight &&
           pik_hierarchy == o.pik_hierarchy && trunk_model == o.trunk_model && pik_body == o.pik_body;
  }
};

struct ViewOptions {
  OverlayOptions overlay;
  bool side_by_side = false;  // comparison: two synchronised 3D views instead of one overlaid
  bool truth_3d = false;      // ground-truth skeleton in the 3D view
};

class ControlPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ControlPanel(QWidget* parent = nullptr);

  // Which kinds the build supports, with the built-in motion names (first is the default).
  void setSourceKinds(const std::vector<SourceKind>& kinds, const std::vector<std::string>& motions);
  void setSourceRequest(const SourceRequest& request);  // shows it without emitting
  SourceRequest sourceRequest() const;
  void setTuning(const SolverTuning& tuning);  // shows it without emitting
  SolverTuning tuning() const;
  void setTuningEnabled(bool analytic, bool numeric);
  void setViewOptions(const ViewOptions& options);  // shows it without emitting
  ViewOptions viewOptions() const;

  // For tests and shortcuts: the controls themselves.
  QSpinBox* pikStepsBox() const { return m_pik_steps; }
  QDoubleSpinBox* dampingBox() const { return m_damping; }
  QDoubleSpinBox* trunkWeightBox() const { return m_trunk_weight; }
  QComboBox* pikHierarchyBox() const { return m_pik_hierarchy; }
  QComboBox* pikBodyBox() const { return m_pik_body; }
  QComboBox* trunkModelBox() const { return m_trunk_model; }
  QCheckBox* elbowCueBox() const { return m_elbow_cue; }
  QComboBox* backdropBox() const { return m_backdrop; }
  QRadioButton* sideBySideButton() const { return m_side_by_side; }

 signals:
  void sourceRequested(const reachlab::widgets::SourceRequest& request);
  void tuningChanged(const reachlab::widgets::SolverTuning& tuning);
  void viewOptionsChanged(const reachlab::widgets::ViewOptions& options);

 private:
  void emitTuning();
  void emitView();
  void browse(QLineEdit* field, bool directory, const QString& filter);

  QComboBox* m_kind;
  QStackedWidget* m_kind_pages;
  QComboBox* m_motion;
  QLineEdit* m_bvh_path;
  QLineEdit* m_skeleton_map;
  pipeline::OperatorOptions m_operator;  // the synthetic sources' calibration clicks, kept as given
  QLineEdit* m_video_left;
  QLineEdit* m_video_right;
  QLineEdit* m_folder_left;
  QLineEdit* m_folder_right;
  QSpinBox* m_camera_a;
  QSpinBox* m_camera_b;
  QWidget* m_backdrop_row;
  QComboBox* m_backdrop;
  QWidget* m_calibration_row;
  QLineEdit* m_calibration;
  QCheckBox* m_real_time;
  QCheckBox* m_loop;
  QPushButton* m_open;

  QSpinBox* m_pik_steps;
  QDoubleSpinBox* m_damping;
  QDoubleSpinBox* m_trunk_weight;
  QSlider* m_trunk_slider;
  QComboBox* m_pik_hierarchy;
  QComboBox* m_pik_body;
  QComboBox* m_trunk_model;

  QRadioButton* m_overlaid;
  QRadioButton* m_side_by_side;
  QCheckBox* m_truth_3d;
  QCheckBox* m_vision;
  QCheckBox* m_goals;
  QCheckBox* m_analytic;
  QCheckBox* m_numeric;
  QCheckBox* m_elbow_cue;
  QCheckBox* m_truth_2d;
  bool m_quiet = false;  // set while showing values programmatically
};

}  // namespace reachlab::widgets
