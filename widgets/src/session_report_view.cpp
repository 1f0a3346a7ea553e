#include "session_report_view.h"

#include <QDir>
#include <QFile>
#include <QFileDialog>
#include <QGridLayout>
#include <QGroupBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>
#include <cmath>

#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/rolling_chart.h"

namespace reachlab::widgets {
namespace {

QString mm(double metres) {
  return QString::number(metres * 1e3, 'f', 1);
}

QTableWidgetItem* cell(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  return item;
}

QTableWidget* table(const QStringList& headers) {
  auto* t = new QTableWidget(0, headers.size());
  t->setHorizontalHeaderLabels(headers);
  t->verticalHeader()->setVisible(false);
  t->setEditTriggers(QAbstractItemView::NoEditTriggers);
  t->horizontalHeader()->setSectionResizeMode(QHeaderView::ResizeToContents);
  t->horizontalHeader()->setStretchLastSection(true);
  return t;
}

QString tableText(const QTableWidget& t) {
  QString out;
  for (int r = 0; r < t.rowCount(); ++r) {
    QStringList row;
    for (int c = 0; c < t.columnCount(); ++c) row << (t.item(r, c) ? t.item(r, c)->text() : QString());
    out += row.join(" | ") + "\n";
  }
  return out;
}

// Distinct colours per track for the chart (left wrist full, right wrist lighter).
constexpr Rgb kTrackColours[] = {colours::kAnalytic, colours::kNumeric, {170, 120, 255},
                                 {120, 230, 120},    {255, 110, 110},   {230, 230, 90}};

Rgb lighter(Rgb c) {
  return {static_cast<std::uint8_t>((c.r + 255) / 2), static_cast<std::uint8_t>((c.g + 255) / 2),
          static_cast<std::uint8_t>((c.b + 255) / 2)};
}

// The reach summary as rich text: sample counts, the reachable volume and each target.
QString reachSummaryHtml(const sessions::SessionReport& report) {
  QString reach_text;
  if (report.reach) {
    const ik::ReachSummary& s = *report.reach;
    reach_text =
        QString(
            "Samples: %1 reachable, %2 unreachable, %3 in collision<br>%4 voxels of %5 cm, reachable "
            "volume %6 L")
            .arg(s.sample_counts[ik::ReachTag::Reachable])
            .arg(s.sample_counts[ik::ReachTag::Unreachable])
            .arg(s.sample_counts[ik::ReachTag::Collision])
            .arg(s.voxel_count)
            .arg(s.voxel_size * 100.0, 0, 'f', 1)
            .arg(s.reachable_volume_m3 * 1000.0, 0, 'f', 2);
    for (const auto& t : s.targets)
      reach_text += QString("<br>target <b>%1</b>: %2")
                        .arg(QString::fromStdString(t.name).toHtmlEscaped())
                        .arg(t.reached ? "<span style='color:#60d080'>reached</span>"
                                       : "<span style='color:#f0a030'>not reached</span>");
  } else {
    reach_text = "No reach data in this session.";
  }
  return reach_text;
}

}  // namespace

SessionReportView::SessionReportView(QWidget* parent) : QWidget(parent) {
  auto* root = new QVBoxLayout(this);
  auto* top = new QHBoxLayout;
  m_title = new QLabel("No report.");
  m_title->setWordWrap(true);
  top->addWidget(m_title, 1);
  auto* json = new QPushButton("Export JSON…");
  auto* csv = new QPushButton("Export CSV…");
  auto* plots = new QPushButton("Export error plots…");
  top->addWidget(json);
  top->addWidget(csv);
  top->addWidget(plots);
  root->addLayout(top);

  auto* grid = new QGridLayout;
  auto* t2 = new QGroupBox("Table 2 — wrist goal error (mm): mean ‖IK wrist − vision goal‖, RMSE, max");
  auto* t2l = new QVBoxLayout(t2);
  m_table2 = table({"track", "PIK steps", "frames", "left mean", "left RMSE", "left max", "right mean",
                    "right RMSE", "right max", "converged", "max steps", "unreachable"});
  t2l->addWidget(m_table2);
  grid->addWidget(t2, 0, 0, 1, 2);
  auto* truth = new QGroupBox("Error against ground truth (mm, mean / max)");
  auto* tl = new QVBoxLayout(truth);
  QStringList truth_headers{"track"};
  for (std::size_t p = 0; p < ik::kComparedPointCount; ++p)
    truth_headers << QString::fromUtf8(
        ik::comparedPointName(static_cast<ik::ComparedPoint>(p)).data(),
        static_cast<int>(ik::comparedPointName(static_cast<ik::ComparedPoint>(p)).size()));
  m_truth = table(truth_headers);
  tl->addWidget(m_truth);
  grid->addWidget(truth, 1, 0, 1, 2);
  auto* t3 = new QGroupBox("Table 3 — time per stage (µs)");
  auto* t3l = new QVBoxLayout(t3);
  m_table3 = table({"stage", "frames", "median", "p95"});
  t3l->addWidget(m_table3);
  grid->addWidget(t3, 2, 0);
  auto* reach = new QGroupBox("Reach summary");
  auto* rl = new QVBoxLayout(reach);
  m_reach = new QLabel;
  m_reach->setWordWrap(true);
  m_reach->setAlignment(Qt::AlignTop | Qt::AlignLeft);
  rl->addWidget(m_reach);
  grid->addWidget(reach, 2, 1);
  root->addLayout(grid);

  m_chart_holder = new QWidget;
  m_chart_holder->setMinimumHeight(270);  // the legend lists two rows per track
  new QVBoxLayout(m_chart_holder);
  m_chart_holder->layout()->setContentsMargins(0, 0, 0, 0);
  root->addWidget(m_chart_holder, 1);
  m_message = new QLabel;
  m_message->setWordWrap(true);
  root->addWidget(m_message);

  connect(json, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, "Export report", "report.json", "JSON (*.json)");
    if (!p.isEmpty()) exportJson(p);
  });
  connect(csv, &QPushButton::clicked, this, [this] {
    const QString p = QFileDialog::getSaveFileName(this, "Export report", "report.csv", "CSV (*.csv)");
    if (!p.isEmpty()) exportCsv(p);
  });
  connect(plots, &QPushButton::clicked, this, [this] {
    const QString d = QFileDialog::getExistingDirectory(this, "Export error plots into");
    if (!d.isEmpty()) exportPlots(d);
  });
}

SessionReportView::~SessionReportView() = default;

void SessionReportView::setReport(const sessions::SessionReport& report) {
  m_report = report;
  m_title->setText(QString("<b>%1</b> · %2 frames · %3 s · recording %4")
                       .arg(QString::fromStdString(report.path).toHtmlEscaped())
                       .arg(report.frames)
                       .arg(report.duration_s, 0, 'f', 2)
                       .arg(QString::fromStdString(report.recording.state).toHtmlEscaped()));
  fillTrackTables(report);
  fillStageTable(report);
  m_reach->setText(reachSummaryHtml(report));
  rebuildWristErrorChart(report);
  showMessage("", false);
}

// Table 2 (one row per track) and the ground-truth table (one row per track with truth).
void SessionReportView::fillTrackTables(const sessions::SessionReport& report) {
  m_table2->setRowCount(static_cast<int>(report.tracks.size()));
  m_truth->setRowCount(0);
  for (int r = 0; r < static_cast<int>(report.tracks.size()); ++r) {
    const sessions::TrackReport& t = report.tracks[r];
    const QString name = QString::fromStdString(t.name);
    QStringList row{name, t.solver == ik::SolverKind::Numeric ? QString::number(t.pik_steps) : QString("—"),
                    QString::number(t.valid_frames)};
    for (int s = 0; s < 2; ++s)
      row << mm(t.wrist_goal[s].mean) << mm(t.wrist_goal[s].rmse) << mm(t.wrist_goal[s].max);
    row << QString::number(t.status_counts[static_cast<int>(ik::SolveStatus::Converged)])
        << QString::number(t.status_counts[static_cast<int>(ik::SolveStatus::MaxSteps)])
        << QString::number(t.status_counts[static_cast<int>(ik::SolveStatus::Unreachable)]);
    for (int c = 0; c < row.size(); ++c) m_table2->setItem(r, c, cell(row[c]));
    if (t.truth) {
      const int tr = m_truth->rowCount();
      m_truth->insertRow(tr);
      m_truth->setItem(tr, 0, cell(name));
      for (std::size_t p = 0; p < ik::kComparedPointCount; ++p)
        m_truth->setItem(tr, static_cast<int>(p) + 1,
                         cell(mm((*t.truth)[p].mean) + " / " + mm((*t.truth)[p].max)));
    }
  }
}

// Table 3: one row per pipeline stage.
void SessionReportView::fillStageTable(const sessions::SessionReport& report) {
  m_table3->setRowCount(static_cast<int>(report.stages.size()));
  for (int r = 0; r < static_cast<int>(report.stages.size()); ++r) {
    const sessions::StageTiming& s = report.stages[r];
    const QStringList row{QString::fromStdString(s.stage), QString::number(s.frames),
                          QString::number(s.median_us, 'f', 0), QString::number(s.p95_us, 'f', 0)};
    for (int c = 0; c < row.size(); ++c) m_table3->setItem(r, c, cell(row[c]));
  }
}

// The wrist error over time of every track, both wrists.
void SessionReportView::rebuildWristErrorChart(const sessions::SessionReport& report) {
  std::vector<ChartSeries> series;
  for (std::size_t t = 0; t < report.tracks.size(); ++t) {
    const Rgb c = kTrackColours[t % (sizeof kTrackColours / sizeof kTrackColours[0])];
    series.push_back({report.tracks[t].name + " L", c});
    series.push_back({report.tracks[t].name + " R", lighter(c)});
  }
  delete m_chart;
  m_chart = new RollingChart("Wrist goal error over time", "t (s)", "error (mm)", series,
                             std::max<int>(1, static_cast<int>(report.t_s.size())));
  m_chart_holder->layout()->addWidget(m_chart);
  std::vector<double> values(series.size());
  for (std::size_t i = 0; i < report.t_s.size(); ++i) {
    for (std::size_t t = 0; t < report.tracks.size(); ++t) {
      const auto& s = report.tracks[t].wrist_error_series;
      for (int side = 0; side < 2; ++side)
        values[2 * t + side] = i < s.size() && std::isfinite(s[i][side]) ? s[i][side] * 1e3 : std::nan("");
    }
    m_chart->append(report.t_s[i], values);
  }
  m_chart->render();
}

bool SessionReportView::exportJson(const QString& path) {
  if (!m_report) return false;
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    showMessage(QString("Cannot write %1: %2").arg(path, f.errorString()), true);
    return false;
  }
  f.write(QByteArray::fromStdString(sessions::reportJson(*m_report)));
  showMessage("Exported " + path, false);
  return true;
}

bool SessionReportView::exportCsv(const QString& path) {
  if (!m_report) return false;
  QFile f(path);
  if (!f.open(QIODevice::WriteOnly | QIODevice::Truncate)) {
    showMessage(QString("Cannot write %1: %2").arg(path, f.errorString()), true);
    return false;
  }
  f.write(QByteArray::fromStdString(sessions::reportCsv(*m_report)));
  showMessage("Exported " + path, false);
  return true;
}

bool SessionReportView::exportPlots(const QString& directory) {
  if (!m_report) return false;
  try {
    const auto files = sessions::writeErrorPlots(*m_report, directory.toStdString());
    showMessage(QString("Wrote %1 plot(s) into %2").arg(files.size()).arg(directory), false);
    return true;
  } catch (const std::exception& e) {
    showMessage(QString("Plots not written: %1").arg(e.what()), true);
    return false;
  }
}

QString SessionReportView::table2Text() const {
  return tableText(*m_table2);
}
QString SessionReportView::table3Text() const {
  return tableText(*m_table3);
}
QString SessionReportView::reachText() const {
  return m_reach->text();
}
QString SessionReportView::messageText() const {
  return m_message->text();
}
int SessionReportView::chartSeriesCount() const {
  return m_chart ? m_chart->seriesCount() : 0;
}

void SessionReportView::showMessage(const QString& text, bool error) {
  m_message->setText(text);
  m_message->setStyleSheet(error ? "color: #ff7070; font-weight: bold;" : "color: #8fe0a0;");
}

}  // namespace reachlab::widgets
