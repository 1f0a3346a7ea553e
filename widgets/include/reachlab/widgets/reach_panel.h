// The reach panel: how many wrist samples of the session are reachable / unreachable /
// colliding, the reachable volume of the voxel envelope, each product target's status, and
// the buttons that clear the cloud, choose what the 3D view shows and export it.
#pragma once

#include <QWidget>

#include "reachlab/ik/reach.h"

class QCheckBox;
class QComboBox;
class QLabel;
class QTableWidget;

namespace reachlab::widgets {

class ReachPanel : public QWidget {
  Q_OBJECT
 public:
  explicit ReachPanel(QWidget* parent = nullptr);
  void showSummary(const ik::ReachSummary& summary);
  ik::SolverKind shownSolver() const;
  bool cloudVisible() const;
  bool envelopeVisible() const;
  QString countsText() const;
  QString targetStatus(int row) const;  // "reached", "not reached" (tests)

 signals:
  void clearRequested();
  void exportRequested(const QString& path);  // .csv, .ply or .vtp
  void displayChanged();                      // solver, cloud or envelope toggles

 private:
  QComboBox* m_solver;
  QCheckBox* m_cloud;
  QCheckBox* m_envelope;
  QLabel* m_counts;
  QTableWidget* m_targets;
};

}  // namespace reachlab::widgets
