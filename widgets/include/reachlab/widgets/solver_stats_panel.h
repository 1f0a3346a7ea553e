// The comparison panel: each solver's statistics for the frame on screen (status,
// iterations, residual per priority level, clamped joints, observer, swivel, time) and the
// two solvers' disagreement (elbows, swivel, trunk axes).
#pragma once

#include <QWidget>

#include "reachlab/ik/posture.h"
#include "reachlab/widgets/posture_comparison.h"

class QLabel;

namespace reachlab::widgets {

class SolverStatsPanel : public QWidget {
  Q_OBJECT
 public:
  explicit SolverStatsPanel(QWidget* parent = nullptr);
  void showPostures(const ik::Posture& analytic, const ik::Posture& numeric,
                    const std::optional<double>& analytic_wrist_error_m,
                    const std::optional<double>& numeric_wrist_error_m);
  // For tests: the text shown in a cell (row names as on screen, column 0 analytic, 1 numeric).
  QString cellText(const QString& row, int column) const;

 private:
  struct Row {
    QString name;
    QLabel* cells[2];
  };
  QLabel* cell(const QString& row, int column) const;
  std::vector<Row> m_rows;
  std::vector<Row> m_disagreement;
};

}  // namespace reachlab::widgets
