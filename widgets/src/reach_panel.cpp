#include "reachlab/widgets/reach_panel.h"

#include <QCheckBox>
#include <QComboBox>
#include <QFileDialog>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "reachlab/widgets/palette.h"

namespace reachlab::widgets {

ReachPanel::ReachPanel(QWidget* parent)
    : QWidget(parent),
      m_solver(new QComboBox),
      m_cloud(new QCheckBox("Cloud")),
      m_envelope(new QCheckBox("Envelope")),
      m_counts(new QLabel("no samples yet")),
      m_targets(new QTableWidget(0, 3)) {
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(6, 6, 6, 6);
  auto* box = new QGroupBox("Reach cloud");
  auto* v = new QVBoxLayout(box);
  auto* row = new QHBoxLayout;
  m_solver->addItem("Analytic", static_cast<int>(ik::SolverKind::Analytic));
  m_solver->addItem("Numeric", static_cast<int>(ik::SolverKind::Numeric));
  m_solver->setCurrentIndex(1);
  m_cloud->setChecked(true);
  m_envelope->setChecked(true);
  row->addWidget(m_solver);
  row->addWidget(m_cloud);
  row->addWidget(m_envelope);
  v->addLayout(row);
  m_counts->setWordWrap(true);
  m_counts->setTextFormat(Qt::RichText);
  v->addWidget(m_counts);
  m_targets->setHorizontalHeaderLabels({"Target", "Status", "Best"});
  m_targets->horizontalHeader()->setStretchLastSection(true);
  m_targets->verticalHeader()->hide();
  m_targets->setEditTriggers(QAbstractItemView::NoEditTriggers);
  m_targets->setMinimumHeight(90);
  v->addWidget(m_targets);
  auto* buttons = new QHBoxLayout;
  auto* clear = new QPushButton("Clear");
  auto* save = new QPushButton("Export…");
  save->setToolTip("Write the shown solver's reach cloud as CSV, PLY or VTK PolyData (.vtp)");
  buttons->addWidget(clear);
  buttons->addWidget(save);
  v->addLayout(buttons);
  layout->addWidget(box);
  layout->addStretch(1);
  connect(clear, &QPushButton::clicked, this, &ReachPanel::clearRequested);
  connect(save, &QPushButton::clicked, this, [this] {
    const QString path = QFileDialog::getSaveFileName(this, "Export reach cloud", "reach_cloud.ply",
                                                      "PLY (*.ply);;CSV (*.csv);;VTK PolyData (*.vtp)");
    if (!path.isEmpty()) emit exportRequested(path);
  });
  connect(m_solver, QOverload<int>::of(&QComboBox::currentIndexChanged), this, &ReachPanel::displayChanged);
  connect(m_cloud, &QCheckBox::toggled, this, &ReachPanel::displayChanged);
  connect(m_envelope, &QCheckBox::toggled, this, &ReachPanel::displayChanged);
}

void ReachPanel::showSummary(const ik::ReachSummary& s) {
  auto swatch = [](Rgb c, const QString& text) {
    return QString("<span style='color: rgb(%1,%2,%3)'>●</span> %4").arg(c.r).arg(c.g).arg(c.b).arg(text);
  };
  m_counts->setText(
      QString("%1 &nbsp; %2 &nbsp; %3<br>%4 voxels of %5 cm · reachable volume %6 L")
          .arg(swatch(colours::kReachable, QString::number(s.sample_counts[ik::ReachTag::Reachable])))
          .arg(swatch(colours::kUnreachable, QString::number(s.sample_counts[ik::ReachTag::Unreachable])))
          .arg(swatch(colours::kReachCollision, QString::number(s.sample_counts[ik::ReachTag::Collision])))
          .arg(s.voxel_count)
          .arg(s.voxel_size * 100.0, 0, 'f', 0)
          .arg(s.reachable_volume_m3 * 1000.0, 0, 'f', 2));
  m_targets->setRowCount(static_cast<int>(s.targets.size()));
  for (int i = 0; i < static_cast<int>(s.targets.size()); ++i) {
    const ik::TargetReach& t = s.targets[static_cast<std::size_t>(i)];
    auto* name = new QTableWidgetItem(QString::fromStdString(t.name));
    auto* status = new QTableWidgetItem(t.reached ? "reached" : "not reached");
    const Rgb c = t.reached ? colours::kReachable : colours::kUnreachable;
    status->setForeground(QColor(c.r, c.g, c.b));
    QString best = "–";
    if (t.samples_in_zone > 0)
      best = QString("%1 hand · %2 mm%3")
                 .arg(t.hand == ik::Side::Left ? "left" : "right")
                 .arg(t.best_residual * 1000.0, 0, 'f', 1)
                 .arg(t.collision_free ? "" : " · collision");
    else if (std::isfinite(t.closest_distance))
      best = QString("closest %1 mm").arg(t.closest_distance * 1000.0, 0, 'f', 0);
    m_targets->setItem(i, 0, name);
    m_targets->setItem(i, 1, status);
    m_targets->setItem(i, 2, new QTableWidgetItem(best));
  }
}

ik::SolverKind ReachPanel::shownSolver() const {
  return static_cast<ik::SolverKind>(m_solver->currentData().toInt());
}
bool ReachPanel::cloudVisible() const {
  return m_cloud->isChecked();
}
bool ReachPanel::envelopeVisible() const {
  return m_envelope->isChecked();
}
QString ReachPanel::countsText() const {
  return m_counts->text();
}
QString ReachPanel::targetStatus(int row) const {
  const QTableWidgetItem* item = m_targets->item(row, 1);
  return item ? item->text() : QString();
}

}  // namespace reachlab::widgets
