#include "reachlab/widgets/ergonomics_report_view.h"

#include <QComboBox>
#include <QGridLayout>
#include <QHeaderView>
#include <QImage>
#include <QLabel>
#include <QListWidget>
#include <QPixmap>
#include <QTableWidget>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>

#include "reachlab/sessions/ergonomic_pictures.h"
#include "rula_timeline.h"
#include "target_answers.h"

namespace reachlab::widgets {
namespace {

QTableWidgetItem* readOnly(const QString& text) {
  auto* item = new QTableWidgetItem(text);
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  return item;
}

QPixmap pixmapOf(const cv::Mat& bgr) {
  cv::Mat rgb;
  cv::cvtColor(bgr, rgb, cv::COLOR_BGR2RGB);
  return QPixmap::fromImage(
      QImage(rgb.data, rgb.cols, rgb.rows, static_cast<int>(rgb.step), QImage::Format_RGB888).copy());
}

QLabel* heading(const QString& text) {
  auto* label = new QLabel("<b>" + text + "</b>");
  label->setContentsMargins(0, 6, 0, 0);
  return label;
}

}  // namespace

ErgonomicsReportView::ErgonomicsReportView(QWidget* parent)
    : QWidget(parent),
      m_targets(new QTableWidget),
      m_body(new QComboBox),
      m_summary(new QLabel),
      m_inputs(new QLabel),
      m_timeline(new RulaTimeline),
      m_iso(new QTableWidget),
      m_worst(new QListWidget),
      m_picture(new QLabel) {
  auto* grid = new QGridLayout(this);
  grid->setContentsMargins(0, 0, 0, 0);
  auto* left = new QVBoxLayout;
  left->addWidget(
      heading("Per target: reached in the session, reachable by prediction, or neither (RULA of the "
              "predicted reach)"));
  m_targets->setObjectName("ErgonomicsTargets");
  m_targets->setMinimumHeight(120);
  m_targets->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  left->addWidget(m_targets, 2);
  auto* body_row = new QHBoxLayout;
  body_row->addWidget(new QLabel("<b>Body</b>"));
  body_row->addWidget(m_body);
  body_row->addWidget(m_summary, 1);
  m_summary->setWordWrap(true);
  left->addLayout(body_row);
  left->addWidget(heading("RULA over time (orange analytic, cyan numeric, band: their range)"));
  m_inputs->setObjectName("ErgonomicsScoreInputs");
  m_inputs->setWordWrap(true);
  left->addWidget(m_inputs);
  left->addWidget(m_timeline, 2);
  left->addWidget(heading("Seconds per ISO 11226 zone (per solver, never summed)"));
  m_iso->setObjectName("ErgonomicsIso");
  m_iso->setColumnCount(8);
  // Two-line headers: the solver above the zone, so that eight columns fit the tab's width.
  for (int s = 0; s < 2; ++s) {
    const QString solver = s == 0 ? "analytic" : "numeric";
    const char* zones[4][2] = {
        {"acceptable", "acceptable zone"},
        {"conditional", "conditional zone (allowed for a limited holding time)"},
        {"not recomm.", "not recommended zone"},
        {"over limit", "conditional time held beyond the zone's maximum holding time"}};
    for (int z = 0; z < 4; ++z) {
      auto* header = new QTableWidgetItem(solver + "\n" + zones[z][0]);
      header->setToolTip(solver + " solver: " + zones[z][1]);
      m_iso->setHorizontalHeaderItem(s * 4 + z, header);
    }
  }
  m_iso->horizontalHeader()->setSectionResizeMode(QHeaderView::Stretch);
  m_iso->setMinimumHeight(170);
  left->addWidget(m_iso, 1);
  auto* right = new QVBoxLayout;
  right->addWidget(heading("Worst frames (highest RULA; click: show, double-click: go there)"));
  m_worst->setObjectName("ErgonomicsWorstFrames");
  m_worst->setMaximumHeight(90);
  right->addWidget(m_worst);
  m_picture->setAlignment(Qt::AlignTop | Qt::AlignHCenter);
  m_picture->setMinimumWidth(420);
  right->addWidget(m_picture, 1);
  grid->addLayout(left, 0, 0);
  grid->addLayout(right, 0, 1);
  grid->setColumnStretch(0, 3);
  grid->setColumnStretch(1, 2);

  connect(m_body, qOverload<int>(&QComboBox::currentIndexChanged), this, [this](int body) {
    showBody(body);
    emit shownBodyChanged(body);
  });
  connect(m_worst, &QListWidget::currentRowChanged, this, &ErgonomicsReportView::showWorstPicture);
  connect(m_worst, &QListWidget::itemDoubleClicked, this,
          [this](QListWidgetItem* item) { emit frameRequested(item->data(Qt::UserRole).toInt()); });
  // A target's answer clicked: the posture the predictor found for that body (as in the HTML page).
  connect(m_targets, &QTableWidget::cellClicked, this, &ErgonomicsReportView::showPredictedPicture);
  connect(m_timeline, &RulaTimeline::timeClicked, this, [this](double t) {
    if (!m_report || m_report->t_s.empty()) return;
    const auto it = std::lower_bound(m_report->t_s.begin(), m_report->t_s.end(), t);
    emit frameRequested(static_cast<int>(std::min<std::ptrdiff_t>(
        it - m_report->t_s.begin(), static_cast<std::ptrdiff_t>(m_report->frames) - 1)));
  });
  clear();
}

void ErgonomicsReportView::clear() {
  m_report.reset();
  m_targets->clear();
  m_targets->setRowCount(0);
  m_targets->setColumnCount(0);
  m_body->blockSignals(true);
  m_body->clear();
  m_body->blockSignals(false);
  m_summary->setText("Evaluate the session to see the report.");
  m_inputs->clear();
  m_timeline->clear();
  m_iso->setRowCount(0);
  m_worst->clear();
  m_picture->clear();
}

void ErgonomicsReportView::showReport(std::shared_ptr<const sessions::ErgonomicReport> report) {
  const QString previous = m_body->currentText();
  clear();
  m_report = std::move(report);
  if (!m_report) return;
  fillTargets();
  // What the scores stand on (issue 18: every input measured, inferred or unknown), as the HTML
  // report says it.
  const auto join = [](const std::vector<std::string>& items) {
    QStringList list;
    for (const std::string& item : items) list << QString::fromStdString(item);
    return list.join("; ");
  };
  m_inputs->setText(
      QString("Score inputs — inferred (the solvers' guess): %1. Unknown (scored as neutral): %2. "
              "Every other input follows from the vision goals.")
          .arg(join(m_report->inferred_inputs), join(m_report->unknown_inputs)));
  m_body->blockSignals(true);
  for (const auto& b : m_report->bodies)
    m_body->addItem(QString("%1 (%2 m)").arg(QString::fromStdString(b.label)).arg(b.stature_m, 0, 'f', 3));
  m_body->setCurrentIndex(std::max(0, m_body->findText(previous)));
  m_body->blockSignals(false);
  showBody(m_body->currentIndex());
  emit shownBodyChanged(m_body->currentIndex());
}

QString ErgonomicsReportView::inputsText() const {
  return m_inputs->text();
}

void ErgonomicsReportView::fillTargets() {
  const auto& r = *m_report;
  m_targets->setRowCount(static_cast<int>(r.scene.targets.size()));
  m_targets->setColumnCount(static_cast<int>(r.bodies.size()));
  QStringList columns, rows;
  for (const auto& b : r.bodies) columns << QString::fromStdString(b.id);
  for (const auto& t : r.scene.targets) rows << QString::fromStdString(t.name);
  m_targets->setHorizontalHeaderLabels(columns);
  m_targets->setVerticalHeaderLabels(rows);
  for (int c = 0; c < static_cast<int>(r.bodies.size()); ++c)
    for (int row = 0; row < static_cast<int>(r.bodies[static_cast<std::size_t>(c)].targets.size()); ++row)
      m_targets->setItem(
          row, c, answerItem(r.bodies[static_cast<std::size_t>(c)].targets[static_cast<std::size_t>(row)]));
}

int ErgonomicsReportView::shownBody() const {
  return m_report && !m_report->bodies.empty() ? m_body->currentIndex() : -1;
}

void ErgonomicsReportView::setShownBody(int body) {
  m_body->setCurrentIndex(body);
}

void ErgonomicsReportView::setCursorTime(double t_s) {
  m_timeline->setCursorTime(t_s);
}

QString ErgonomicsReportView::bodySummary() const {
  return m_summary->text();
}

void ErgonomicsReportView::showBody(int index) {
  if (!m_report || index < 0 || index >= static_cast<int>(m_report->bodies.size())) return;
  const sessions::BodyReport& b = m_report->bodies[static_cast<std::size_t>(index)];
  int highest = 0;
  for (const auto& f : b.rula) highest = std::max(highest, f.high);
  QString text =
      QString("%1 recorded wrist goals: %2 beyond this body's reach, %3 only in collision · highest RULA %4")
          .arg(b.wrist_goals)
          .arg(b.wrist_goals_beyond_reach)
          .arg(b.wrist_goals_in_collision)
          .arg(highest);
  if (!b.envelope.cells.empty())
    text += QString(" · predicted envelope %1 L (%2 of %3 grid points)")
                .arg(b.envelope.reachableVolumeLitres(), 0, 'f', 0)
                .arg(b.envelope.reachable_count)
                .arg(b.envelope.cells.size());
  m_summary->setText(text);
  m_timeline->setSeries(m_report->t_s, b.rula);
  fillIso(b);
  fillWorst(b);
}

void ErgonomicsReportView::fillIso(const sessions::BodyReport& b) {
  m_iso->setRowCount(static_cast<int>(ik::kIsoBodyPartCount));
  QStringList parts;
  for (std::size_t p = 0; p < ik::kIsoBodyPartCount; ++p) {
    parts << QString::fromStdString(std::string(ik::isoBodyPartName(static_cast<ik::IsoBodyPart>(p))));
    for (std::size_t s = 0; s < 2; ++s) {
      const sessions::ZoneTime& z = b.iso_time[s][p];
      const int c = static_cast<int>(s) * 4;
      for (int zone = 0; zone < 3; ++zone)
        m_iso->setItem(static_cast<int>(p), c + zone,
                       readOnly(QString("%1 s").arg(z.seconds[static_cast<std::size_t>(zone)], 0, 'f', 1)));
      m_iso->setItem(static_cast<int>(p), c + 3, readOnly(QString("%1 s").arg(z.held_too_long_s, 0, 'f', 1)));
    }
  }
  m_iso->setVerticalHeaderLabels(parts);
}

void ErgonomicsReportView::fillWorst(const sessions::BodyReport& b) {
  m_worst->blockSignals(true);
  m_worst->clear();
  for (std::size_t i : b.worst_frames) {
    const auto& f = b.rula[i];
    auto* item = new QListWidgetItem(
        QString("frame %1 · t = %2 s · RULA %3 (analytic %4, numeric %5)")
            .arg(i)
            .arg(m_report->t_s[i], 0, 'f', 2)
            .arg(f.low == f.high ? QString::number(f.high) : QString("%1–%2").arg(f.low).arg(f.high))
            .arg(f.analytic)
            .arg(f.numeric));
    item->setData(Qt::UserRole, static_cast<int>(i));
    m_worst->addItem(item);
  }
  m_worst->blockSignals(false);
  if (m_worst->count() > 0) {
    m_worst->setCurrentRow(0);
    showWorstPicture(0);
  } else {
    m_picture->setText("No frame with a posture.");
  }
}

void ErgonomicsReportView::showWorstPicture(int row) {
  const int body = shownBody();
  if (!m_report || body < 0 || row < 0 || row >= m_worst->count()) return;
  const sessions::BodyReport& b = m_report->bodies[static_cast<std::size_t>(body)];
  const auto i = static_cast<std::size_t>(m_worst->item(row)->data(Qt::UserRole).toInt());
  if (i >= b.analytic.size() || i >= b.numeric.size()) return;
  const std::string caption = b.id + " at " + QString::number(m_report->t_s[i], 'f', 2).toStdString() +
                              " s: RULA analytic " + std::to_string(b.rula[i].analytic) + ", numeric " +
                              std::to_string(b.rula[i].numeric);
  m_picture->setPixmap(
      pixmapOf(sessions::posturePicture(*m_report, b, b.analytic[i], b.numeric[i], caption, 520)));
}

void ErgonomicsReportView::showPredictedPicture(int row, int column) {
  if (!m_report || column < 0 || static_cast<std::size_t>(column) >= m_report->bodies.size()) return;
  const sessions::BodyReport& b = m_report->bodies[static_cast<std::size_t>(column)];
  if (row < 0 || static_cast<std::size_t>(row) >= b.targets.size()) return;
  const sessions::TargetAnswer& a = b.targets[static_cast<std::size_t>(row)];
  const std::string caption =
      b.id + " " + a.target + ": predicted, RULA " + std::to_string(a.predicted.rula.grand);
  m_picture->setPixmap(
      pixmapOf(sessions::posturePicture(*m_report, b, ik::Posture{}, a.predicted.posture, caption, 520)));
}

}  // namespace reachlab::widgets
