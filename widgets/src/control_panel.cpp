#include "reachlab/widgets/control_panel.h"

#include <QButtonGroup>
#include <QCheckBox>
#include <QComboBox>
#include <QDoubleSpinBox>
#include <QFileDialog>
#include <QFormLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QLabel>
#include <QLineEdit>
#include <QPushButton>
#include <QRadioButton>
#include <QSlider>
#include <QSpinBox>
#include <QStackedWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>

#include "reachlab/pipeline/performer/bvh.h"

namespace reachlab::widgets {
namespace {

const char* kindLabel(SourceKind kind) {
  switch (kind) {
    case SourceKind::Synthetic:
      return "Synthetic performer";
    case SourceKind::Bvh:
      return "BVH motion file";
    case SourceKind::VideoPair:
      return "Video pair";
    case SourceKind::ImageFolders:
      return "Image folders";
    case SourceKind::Cameras:
      return "Cameras";
  }
  return "";
}

QWidget* pathRow(QLineEdit* field, QPushButton* button) {
  auto* row = new QWidget;
  auto* layout = new QHBoxLayout(row);
  layout->setContentsMargins(0, 0, 0, 0);
  layout->addWidget(field, 1);
  layout->addWidget(button);
  button->setFixedWidth(28);
  return row;
}

}  // namespace

ControlPanel::ControlPanel(QWidget* parent)
    : QWidget(parent),
      m_kind(new QComboBox),
      m_kind_pages(new QStackedWidget),
      m_motion(new QComboBox),
      m_bvh_path(new QLineEdit),
      m_skeleton_map(new QLineEdit),
      m_video_left(new QLineEdit),
      m_video_right(new QLineEdit),
      m_folder_left(new QLineEdit),
      m_folder_right(new QLineEdit),
      m_camera_a(new QSpinBox),
      m_camera_b(new QSpinBox),
      m_backdrop_row(nullptr),
      m_backdrop(new QComboBox),
      m_calibration_row(nullptr),
      m_calibration(new QLineEdit),
      m_real_time(new QCheckBox("Real-time pacing")),
      m_loop(new QCheckBox("Loop")),
      m_open(new QPushButton("Open source")),
      m_pik_steps(new QSpinBox),
      m_damping(new QDoubleSpinBox),
      m_trunk_weight(new QDoubleSpinBox),
      m_trunk_slider(new QSlider(Qt::Horizontal)),
      m_pik_hierarchy(new QComboBox),
      m_pik_body(new QComboBox),
      m_trunk_model(new QComboBox),
      m_overlaid(new QRadioButton("Overlaid")),
      m_side_by_side(new QRadioButton("Side by side")),
      m_truth_3d(new QCheckBox("Ground truth (grey)")),
      m_vision(new QCheckBox("Vision (silhouette, blobs, labels)")),
      m_goals(new QCheckBox("3D goals back-projected")),
      m_analytic(new QCheckBox("Analytic skeleton (orange)")),
      m_numeric(new QCheckBox("Numeric skeleton (cyan)")),
      m_elbow_cue(new QCheckBox("Elbow cue with confidence (also 3D)")),
      m_truth_2d(new QCheckBox("Ground-truth joints (grey)")) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);

  // Source
  auto* source_box = new QGroupBox("Source");
  auto* source_layout = new QVBoxLayout(source_box);
  source_layout->addWidget(m_kind);
  {
    auto* synthetic = new QWidget;
    auto* f = new QFormLayout(synthetic);
    f->setContentsMargins(0, 0, 0, 0);
    f->addRow("Motion", m_motion);
    m_kind_pages->addWidget(synthetic);
    auto* bvh = new QWidget;
    f = new QFormLayout(bvh);
    f->setContentsMargins(0, 0, 0, 0);
    auto* b = new QPushButton("…");
    connect(b, &QPushButton::clicked, this, [this] {
      browse(m_bvh_path, false, "BVH motion (*.bvh)");
      // A map saved beside the file (NAME.map, or skeleton.map for the folder) goes with it.
      const std::string beside = pipeline::skeletonMapBeside(m_bvh_path->text().toStdString());
      if (m_skeleton_map->text().isEmpty() && !beside.empty())
        m_skeleton_map->setText(QString::fromStdString(beside));
    });
    f->addRow("File", pathRow(m_bvh_path, b));
    auto* map_button = new QPushButton("…");
    connect(map_button, &QPushButton::clicked, this,
            [this] { browse(m_skeleton_map, false, "Skeleton map (*.map *.txt);;All files (*)"); });
    m_skeleton_map->setPlaceholderText("CMU joint names");
    m_skeleton_map->setToolTip(
        "Which BVH joint drives which body point, the file's axes, units and (optionally) the subject's "
        "height: needed for files with other joint names than CMU's (see README, skeleton maps)");
    f->addRow("Skeleton map", pathRow(m_skeleton_map, map_button));
    m_kind_pages->addWidget(bvh);
    auto* video = new QWidget;
    f = new QFormLayout(video);
    f->setContentsMargins(0, 0, 0, 0);
    auto* bl = new QPushButton("…");
    auto* br = new QPushButton("…");
    connect(bl, &QPushButton::clicked, this,
            [this] { browse(m_video_left, false, "Video (*.avi *.mp4 *.mkv *.mov)"); });
    connect(br, &QPushButton::clicked, this,
            [this] { browse(m_video_right, false, "Video (*.avi *.mp4 *.mkv *.mov)"); });
    f->addRow("Left", pathRow(m_video_left, bl));
    f->addRow("Right", pathRow(m_video_right, br));
    m_kind_pages->addWidget(video);
    auto* folders = new QWidget;
    f = new QFormLayout(folders);
    f->setContentsMargins(0, 0, 0, 0);
    auto* fl = new QPushButton("…");
    auto* fr = new QPushButton("…");
    connect(fl, &QPushButton::clicked, this, [this] { browse(m_folder_left, true, {}); });
    connect(fr, &QPushButton::clicked, this, [this] { browse(m_folder_right, true, {}); });
    f->addRow("Left", pathRow(m_folder_left, fl));
    f->addRow("Right", pathRow(m_folder_right, fr));
    m_kind_pages->addWidget(folders);
    auto* cameras = new QWidget;
    f = new QFormLayout(cameras);
    f->setContentsMargins(0, 0, 0, 0);
    m_camera_a->setRange(0, 16);
    m_camera_b->setRange(0, 16);
    m_camera_b->setValue(1);
    f->addRow("Left device", m_camera_a);
    f->addRow("Right device", m_camera_b);
    m_kind_pages->addWidget(cameras);
  }
  source_layout->addWidget(m_kind_pages);
  {
    auto* b = new QPushButton("…");
    connect(b, &QPushButton::clicked, this,
            [this] { browse(m_calibration, false, "Stereo calibration (*.yml *.yaml *.xml)"); });
    // The synthetic performer's backdrop: the studio, or an ordinary room segmented against
    // its empty start.
    m_backdrop_row = new QWidget;
    auto* backdrop = new QFormLayout(m_backdrop_row);
    backdrop->setContentsMargins(0, 0, 0, 0);
    m_backdrop->addItem("Green studio", -1);
    m_backdrop->addItem("Room: office", 0);
    m_backdrop->addItem("Room: workshop", 1);
    m_backdrop->addItem("Room: lab", 2);
    m_backdrop->setToolTip("A room starts with a second of the empty scene, captured for the segmentation");
    backdrop->addRow("Backdrop", m_backdrop);
    source_layout->addWidget(m_backdrop_row);
    m_calibration_row = new QWidget;
    auto* f = new QFormLayout(m_calibration_row);
    f->setContentsMargins(0, 0, 0, 0);
    f->addRow("Calibration", pathRow(m_calibration, b));
    m_calibration->setPlaceholderText("stereo calibration file (YAML)");
    source_layout->addWidget(m_calibration_row);
    m_calibration_row->hide();
  }
  auto* pacing = new QHBoxLayout;
  pacing->addWidget(m_real_time);
  pacing->addWidget(m_loop);
  source_layout->addLayout(pacing);
  m_real_time->setChecked(true);
  m_loop->setChecked(true);
  m_real_time->setToolTip("Off: frames are processed as fast as the pipeline can");
  source_layout->addWidget(m_open);
  layout->addWidget(source_box);
  connect(m_kind, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this](int i) {
    if (i < 0) return;
    const auto kind = static_cast<SourceKind>(m_kind->itemData(i).toInt());
    m_kind_pages->setCurrentIndex(static_cast<int>(kind));
    // The stack as tall as the page shown: sized to its tallest page (two path rows) it left
    // an empty band under the synthetic performer's single Motion row.
    for (int p = 0; p < m_kind_pages->count(); ++p)
      m_kind_pages->widget(p)->setSizePolicy(QSizePolicy::Preferred, p == m_kind_pages->currentIndex()
                                                                         ? QSizePolicy::Preferred
                                                                         : QSizePolicy::Ignored);
    m_kind_pages->adjustSize();
    // The synthetic performer brings its own rig; other sources need a calibration file.
    m_calibration_row->setVisible(kind != SourceKind::Synthetic && kind != SourceKind::Bvh);
    m_backdrop_row->setVisible(kind == SourceKind::Synthetic || kind == SourceKind::Bvh);
  });
  connect(m_open, &QPushButton::clicked, this, [this] { emit sourceRequested(sourceRequest()); });

  // Solvers, adjustable live
  auto* solver_box = new QGroupBox("Solvers (live)");
  auto* solver_form = new QFormLayout(solver_box);
  m_pik_steps->setRange(1, 500);
  m_pik_steps->setToolTip("Numeric prioritized IK: convergence steps per frame");
  m_damping->setRange(0.001, 0.5);
  m_damping->setDecimals(3);
  m_damping->setSingleStep(0.01);
  m_damping->setToolTip("Numeric prioritized IK: damping λ of the wrist tasks (metres)");
  m_trunk_weight->setRange(0.0, 1.0);
  m_trunk_weight->setDecimals(2);
  m_trunk_weight->setSingleStep(0.05);
  m_trunk_weight->setToolTip(
      "Analytic IK: weight of the hands in the trunk's transversal axis (0: keep the body's own lateral "
      "axis)");
  m_trunk_slider->setRange(0, 100);
  solver_form->addRow("PIK steps", m_pik_steps);
  solver_form->addRow("PIK damping", m_damping);
  auto* trunk_row = new QWidget;
  auto* trunk_layout = new QHBoxLayout(trunk_row);
  trunk_layout->setContentsMargins(0, 0, 0, 0);
  trunk_layout->addWidget(m_trunk_slider, 1);
  trunk_layout->addWidget(m_trunk_weight);
  solver_form->addRow("Trunk weight", trunk_row);
  // The model variants (CLI --pik-hierarchy, --analytic-trunk): the paper's, to reproduce its
  // tables, or ReachLab's defaults. Applied on the worker at the next frame boundary.
  m_pik_hierarchy->addItem("ReachLab (+ head, facing)", static_cast<int>(ik::PikHierarchy::ReachLab));
  m_pik_hierarchy->addItem("Paper (Table 1)", static_cast<int>(ik::PikHierarchy::Paper));
  m_pik_hierarchy->setToolTip(
      "Numeric IK task hierarchy. Paper: CoM > wrists > shoulders > rest (Table 1). ReachLab adds the "
      "vision head goal and the thorax facing two-handed work between the wrists and the shoulders.");
  m_pik_body->addItem("Rigid lower body (virtual foot)", static_cast<int>(ik::BodyLayout::VirtualFoot));
  m_pik_body->addItem("On legs (pelvis, knees)", static_cast<int>(ik::BodyLayout::Pelvis));
  m_pik_body->setToolTip(
      "Body of the ReachLab numeric IK. On legs (the default): a floating pelvis on two-bone legs standing "
      "on the feet vision sees, so knee bends, weight shifts, steps and bows from the hips are followed "
      "(balance toward the measured CoG; the head's height is the knee bend's evidence). Virtual foot: the "
      "paper's rigid lower body leaning about a point on the floor. The Paper hierarchy always uses the "
      "virtual foot.");
  m_trunk_model->addItem("Balanced (whole-body CoM)", static_cast<int>(ik::AnalyticTrunkModel::Balanced));
  m_trunk_model->addItem("Paper (rigid trunk, §5.1)", static_cast<int>(ik::AnalyticTrunkModel::Paper));
  m_trunk_model->setToolTip(
      "Analytic IK trunk. Paper: one rigid body along head − CoG. Balanced: the lower body tilts at the "
      "feet, back and thorax lean so the head meets its goal and the whole-body CoM the CoG.");
  solver_form->addRow("PIK hierarchy", m_pik_hierarchy);
  solver_form->addRow("PIK body", m_pik_body);
  solver_form->addRow("Analytic trunk", m_trunk_model);
  layout->addWidget(solver_box);
  for (QComboBox* box : {m_pik_hierarchy, m_pik_body, m_trunk_model})
    connect(box, QOverload<int>::of(&QComboBox::currentIndexChanged), this, [this] { emitTuning(); });
  connect(m_pik_steps, QOverload<int>::of(&QSpinBox::valueChanged), this, [this] { emitTuning(); });
  connect(m_damping, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this] { emitTuning(); });
  connect(m_trunk_weight, QOverload<double>::of(&QDoubleSpinBox::valueChanged), this, [this](double v) {
    const bool was = m_trunk_slider->blockSignals(true);
    m_trunk_slider->setValue(static_cast<int>(std::lround(v * 100)));
    m_trunk_slider->blockSignals(was);
    emitTuning();
  });
  connect(m_trunk_slider, &QSlider::valueChanged, this,
          [this](int v) { m_trunk_weight->setValue(v / 100.0); });

  // View
  auto* view_box = new QGroupBox("View");
  auto* view_layout = new QVBoxLayout(view_box);
  auto* mode_row = new QHBoxLayout;
  mode_row->addWidget(new QLabel("3D comparison"));
  mode_row->addWidget(m_overlaid);
  mode_row->addWidget(m_side_by_side);
  auto* group = new QButtonGroup(this);
  group->addButton(m_overlaid);
  group->addButton(m_side_by_side);
  m_overlaid->setChecked(true);
  view_layout->addLayout(mode_row);
  view_layout->addWidget(m_truth_3d);
  auto* overlays = new QLabel("Image overlays");
  overlays->setStyleSheet("color: #9fb4d0;");
  view_layout->addWidget(overlays);
  m_elbow_cue->setToolTip(
      "The silhouette elbow cue handed to the solvers: a ring at each observed elbow with its "
      "confidence (0–1) in the images, a sphere as opaque as it is confident in the 3D view");
  for (QCheckBox* box : {m_vision, m_goals, m_elbow_cue, m_analytic, m_numeric, m_truth_2d}) {
    view_layout->addWidget(box);
    connect(box, &QCheckBox::toggled, this, [this] { emitView(); });
  }
  connect(m_truth_3d, &QCheckBox::toggled, this, [this] { emitView(); });
  connect(m_side_by_side, &QRadioButton::toggled, this, [this] { emitView(); });
  layout->addWidget(view_box);
  layout->addStretch(1);

  setTuning(SolverTuning{});
  setViewOptions(ViewOptions{});
}

void ControlPanel::setSourceKinds(const std::vector<SourceKind>& kinds,
                                  const std::vector<std::string>& motions) {
  m_quiet = true;
  m_kind->clear();
  for (SourceKind kind : kinds) m_kind->addItem(kindLabel(kind), static_cast<int>(kind));
  m_motion->clear();
  for (const auto& motion : motions) m_motion->addItem(QString::fromStdString(motion));
  m_quiet = false;
}

void ControlPanel::setSourceRequest(const SourceRequest& r) {
  m_quiet = true;
  const int i = m_kind->findData(static_cast<int>(r.kind));
  if (i >= 0) m_kind->setCurrentIndex(i);
  const int m = m_motion->findText(QString::fromStdString(r.motion));
  if (m >= 0) m_motion->setCurrentIndex(m);
  if (r.kind == SourceKind::Bvh) {
    m_bvh_path->setText(QString::fromStdString(r.path_a));
    m_skeleton_map->setText(QString::fromStdString(r.skeleton_map));
  }
  m_operator = r.calibration;
  if (r.kind == SourceKind::VideoPair) {
    m_video_left->setText(QString::fromStdString(r.path_a));
    m_video_right->setText(QString::fromStdString(r.path_b));
  }
  if (r.kind == SourceKind::ImageFolders) {
    m_folder_left->setText(QString::fromStdString(r.path_a));
    m_folder_right->setText(QString::fromStdString(r.path_b));
  }
  m_calibration->setText(QString::fromStdString(r.calibration_path));
  m_camera_a->setValue(r.camera_a);
  m_camera_b->setValue(r.camera_b);
  m_real_time->setChecked(r.real_time);
  m_loop->setChecked(r.loop);
  m_backdrop->setCurrentIndex(std::max(0, m_backdrop->findData(r.room_style)));
  m_quiet = false;
}

SourceRequest ControlPanel::sourceRequest() const {
  SourceRequest r;
  r.kind = static_cast<SourceKind>(m_kind->currentData().toInt());
  r.motion = m_motion->currentText().toStdString();
  switch (r.kind) {
    case SourceKind::Bvh:
      r.path_a = m_bvh_path->text().toStdString();
      r.skeleton_map = m_skeleton_map->text().toStdString();
      break;
    case SourceKind::VideoPair:
      r.path_a = m_video_left->text().toStdString();
      r.path_b = m_video_right->text().toStdString();
      break;
    case SourceKind::ImageFolders:
      r.path_a = m_folder_left->text().toStdString();
      r.path_b = m_folder_right->text().toStdString();
      break;
    default:
      break;
  }
  if (r.kind != SourceKind::Synthetic && r.kind != SourceKind::Bvh)
    r.calibration_path = m_calibration->text().toStdString();
  r.camera_a = m_camera_a->value();
  r.camera_b = m_camera_b->value();
  r.real_time = m_real_time->isChecked();
  r.loop = m_loop->isChecked();
  if (r.kind == SourceKind::Synthetic || r.kind == SourceKind::Bvh)
    r.room_style = m_backdrop->currentData().toInt();
  r.calibration = m_operator;
  return r;
}

void ControlPanel::setTuning(const SolverTuning& t) {
  m_quiet = true;
  m_pik_steps->setValue(t.pik_steps);
  m_damping->setValue(t.pik_damping);
  m_trunk_weight->setValue(t.trunk_weight);
  m_pik_hierarchy->setCurrentIndex(m_pik_hierarchy->findData(static_cast<int>(t.pik_hierarchy)));
  m_trunk_model->setCurrentIndex(m_trunk_model->findData(static_cast<int>(t.trunk_model)));
  m_pik_body->setCurrentIndex(m_pik_body->findData(static_cast<int>(t.pik_body)));
  m_quiet = false;
}

SolverTuning ControlPanel::tuning() const {
  SolverTuning t;
  t.pik_steps = m_pik_steps->value();
  t.pik_damping = m_damping->value();
  t.trunk_weight = m_trunk_weight->value();
  t.pik_hierarchy = static_cast<ik::PikHierarchy>(m_pik_hierarchy->currentData().toInt());
  t.trunk_model = static_cast<ik::AnalyticTrunkModel>(m_trunk_model->currentData().toInt());
  t.pik_body = static_cast<ik::BodyLayout>(m_pik_body->currentData().toInt());
  return t;
}

void ControlPanel::setTuningEnabled(bool analytic, bool numeric) {
  m_pik_steps->setEnabled(numeric);
  m_damping->setEnabled(numeric);
  m_trunk_weight->setEnabled(analytic);
  m_trunk_slider->setEnabled(analytic);
  m_pik_hierarchy->setEnabled(numeric);
  m_pik_body->setEnabled(numeric);
  m_trunk_model->setEnabled(analytic);
}

void ControlPanel::setViewOptions(const ViewOptions& o) {
  m_quiet = true;
  m_vision->setChecked(o.overlay.vision);
  m_goals->setChecked(o.overlay.goals);
  m_elbow_cue->setChecked(o.overlay.elbow_cue);
  m_analytic->setChecked(o.overlay.analytic_skeleton);
  m_numeric->setChecked(o.overlay.numeric_skeleton);
  m_truth_2d->setChecked(o.overlay.truth);
  m_truth_3d->setChecked(o.truth_3d);
  (o.side_by_side ? m_side_by_side : m_overlaid)->setChecked(true);
  m_quiet = false;
}

ViewOptions ControlPanel::viewOptions() const {
  ViewOptions o;
  o.overlay.vision = m_vision->isChecked();
  o.overlay.goals = m_goals->isChecked();
  o.overlay.elbow_cue = m_elbow_cue->isChecked();
  o.overlay.analytic_skeleton = m_analytic->isChecked();
  o.overlay.numeric_skeleton = m_numeric->isChecked();
  o.overlay.truth = m_truth_2d->isChecked();
  o.truth_3d = m_truth_3d->isChecked();
  o.side_by_side = m_side_by_side->isChecked();
  return o;
}

void ControlPanel::emitTuning() {
  if (!m_quiet) emit tuningChanged(tuning());
}

void ControlPanel::emitView() {
  if (!m_quiet) emit viewOptionsChanged(viewOptions());
}

void ControlPanel::browse(QLineEdit* field, bool directory, const QString& filter) {
  const QString path = directory ? QFileDialog::getExistingDirectory(this, "Choose a folder", field->text())
                                 : QFileDialog::getOpenFileName(this, "Choose a file", field->text(), filter);
  if (!path.isEmpty()) field->setText(path);
}

}  // namespace reachlab::widgets
