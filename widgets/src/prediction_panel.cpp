#include "reachlab/widgets/prediction_panel.h"

#include <QComboBox>
#include <QHBoxLayout>
#include <QHeaderView>
#include <QLabel>
#include <QPushButton>
#include <QTableWidget>
#include <QVBoxLayout>

#include "reachlab/pipeline/ergonomics/anthropometry.h"
#include "reachlab/widgets/envelope_controls.h"
#include "reachlab/widgets/job_progress.h"
#include "target_answers.h"

namespace reachlab::widgets {

PredictionPanel::PredictionPanel(QWidget* parent)
    : QWidget(parent),
      m_body(new QComboBox),
      m_predict(new QPushButton("Predict targets")),
      m_compute(new QPushButton("Compute envelope")),
      m_envelope(new EnvelopeControls(false, 16, true)),
      m_job(new JobProgress),
      m_table(new QTableWidget),
      m_summary(new QLabel) {
  setObjectName("PredictionPanel");
  auto* root = new QVBoxLayout(this);
  auto* body_row = new QHBoxLayout;
  body_row->addWidget(new QLabel("Body"));
  m_body->addItem("calibrated subject", "subject");
  for (const ik::ManikinSpec& m : pipeline::builtinAnthropometry().manikins)
    m_body->addItem(QString("%1 · %2 m").arg(QString::fromStdString(m.label)).arg(m.stature_m, 0, 'f', 3),
                    QString::fromStdString(m.id));
  m_body->setToolTip(
      "Whose reach is predicted: the calibrated subject, or the calibrated skeleton scaled to a "
      "population manikin (ANSUR II statures, Drillis & Contini proportions)");
  body_row->addWidget(m_body, 1);
  root->addLayout(body_row);
  auto* buttons = new QHBoxLayout;
  m_predict->setToolTip("Solve a reach to every product target for this body: balance, obstacles, the wrist");
  m_compute->setToolTip("The body's predicted reach envelope on the grid below, beside the measured cloud");
  buttons->addWidget(m_predict);
  buttons->addWidget(m_compute);
  root->addLayout(buttons);
  root->addWidget(m_envelope);
  root->addWidget(m_job);
  m_table->setColumnCount(2);
  m_table->setHorizontalHeaderLabels({"this session", "answer · RULA"});
  m_table->horizontalHeader()->setSectionResizeMode(0, QHeaderView::ResizeToContents);
  m_table->horizontalHeader()->setSectionResizeMode(1, QHeaderView::Stretch);
  m_table->setWordWrap(true);
  m_table->setTextElideMode(Qt::ElideNone);
  root->addWidget(m_table, 1);
  m_summary->setWordWrap(true);
  root->addWidget(m_summary);
  connect(m_predict, &QPushButton::clicked, this, &PredictionPanel::requestPrediction);
  connect(m_compute, &QPushButton::clicked, this, &PredictionPanel::requestEnvelope);
  connect(m_job, &JobProgress::cancelRequested, this, &PredictionPanel::cancelRequested);
  connect(m_body, qOverload<int>(&QComboBox::currentIndexChanged), this, [this] {
    // Answers and envelope were another body's.
    clearAnswers();
    clearEnvelope();
    emit bodyChanged();
  });
  connect(m_envelope, &EnvelopeControls::displayChanged, this, &PredictionPanel::envelopeDisplayChanged);
  connect(m_envelope, &EnvelopeControls::exportRequested, this, &PredictionPanel::exportEnvelopeRequested);
  clearAnswers();
}

std::string PredictionPanel::body() const {
  return m_body->currentData().toString().toStdString();
}

void PredictionPanel::setBody(const std::string& id) {
  m_body->setCurrentIndex(std::max(0, m_body->findData(QString::fromStdString(id))));
}

bool PredictionPanel::requestPrediction() {
  if (m_job->running()) return false;
  emit predictRequested();
  return true;
}

bool PredictionPanel::requestEnvelope() {
  if (m_job->running()) return false;
  emit envelopeRequested();
  return true;
}

void PredictionPanel::startJob(const QString& what) {
  m_job->start(what);
  m_predict->setEnabled(false);
  m_compute->setEnabled(false);
  m_body->setEnabled(false);
}

void PredictionPanel::setProgress(double fraction) {
  m_job->setProgress(fraction);
}

void PredictionPanel::finishJob(const QString& message, bool error) {
  m_job->finish(message, error);
  m_predict->setEnabled(true);
  m_compute->setEnabled(true);
  m_body->setEnabled(true);
}

void PredictionPanel::showAnswers(const std::string& body,
                                  const std::vector<sessions::TargetAnswer>& answers) {
  if (body != this->body()) return;  // the selector moved on while it ran
  m_table->setRowCount(static_cast<int>(answers.size()));
  QStringList rows;
  for (int r = 0; r < static_cast<int>(answers.size()); ++r) {
    const sessions::TargetAnswer& a = answers[static_cast<std::size_t>(r)];
    rows << QString::fromStdString(a.target);
    auto* live = new QTableWidgetItem(a.reached_in_session ? "reached" : "not reached");
    live->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
    live->setToolTip("Reached by a reachable wrist sample of either solver in this session's cloud");
    m_table->setItem(r, 0, live);
    m_table->setItem(r, 1, answerItem(a, true));
  }
  m_table->setVerticalHeaderLabels(rows);
  m_table->resizeRowsToContents();
}

void PredictionPanel::clearAnswers() {
  m_table->setRowCount(0);
  if (!m_grid) m_summary->setText("Predict the targets or compute the envelope for this body.");
}

void PredictionPanel::setEnvelope(const std::string& body, const ik::ReachGridResult& grid) {
  m_grid = grid;
  m_envelope->setExportEnabled(true);
  m_summary->setText(QString("Predicted envelope of %1: %2 of %3 grid points reachable, %4 L (%5 s)")
                         .arg(QString::fromStdString(body))
                         .arg(grid.reachable_count)
                         .arg(grid.cells.size())
                         .arg(grid.reachableVolumeLitres(), 0, 'f', 0)
                         .arg(grid.seconds, 0, 'f', 1));
  emit envelopeDisplayChanged();
}

void PredictionPanel::clearEnvelope() {
  m_grid.reset();
  m_envelope->setExportEnabled(false);
  m_summary->setText("Predict the targets or compute the envelope for this body.");
  emit envelopeDisplayChanged();
}

QString PredictionPanel::answer(int row) const {
  const QTableWidgetItem* item = m_table->item(row, 1);
  return item ? item->text() : QString();
}

QString PredictionPanel::summaryText() const {
  return m_summary->text();
}

}  // namespace reachlab::widgets
