// A session's evaluation in the window: Table 2 (wrist goal error per solver and PIK step
// count), errors against ground truth, Table 3 (per-stage time), the reach summary and the
// wrist error over time, with JSON / CSV / PNG export.
#pragma once

#include <QWidget>
#include <optional>

#include "reachlab/sessions/session_report.h"

class QLabel;
class QTableWidget;

namespace reachlab::widgets {

class RollingChart;

class SessionReportView : public QWidget {
  Q_OBJECT
 public:
  explicit SessionReportView(QWidget* parent = nullptr);
  ~SessionReportView() override;

  void setReport(const sessions::SessionReport& report);
  const std::optional<sessions::SessionReport>& report() const { return m_report; }

  // Exports (errors shown in the view and returned as false).
  bool exportJson(const QString& path);
  bool exportCsv(const QString& path);
  bool exportPlots(const QString& directory);

  // For tests: the tables as text, one row per line, cells separated by " | ".
  QString table2Text() const;
  QString table3Text() const;
  QString reachText() const;
  QString messageText() const;
  int chartSeriesCount() const;

 private:
  void showMessage(const QString& text, bool error);
  // The parts of setReport.
  void fillTrackTables(const sessions::SessionReport& report);
  void fillStageTable(const sessions::SessionReport& report);
  void rebuildWristErrorChart(const sessions::SessionReport& report);

  std::optional<sessions::SessionReport> m_report;
  QLabel* m_title;
  QTableWidget* m_table2;
  QTableWidget* m_truth;
  QTableWidget* m_table3;
  QLabel* m_reach;
  QLabel* m_message;
  QWidget* m_chart_holder;
  RollingChart* m_chart = nullptr;
};

}  // namespace reachlab::widgets
