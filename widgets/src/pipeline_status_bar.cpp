#include "reachlab/widgets/pipeline_status_bar.h"

#include <QLabel>

namespace reachlab::widgets {
namespace {
QString ms(double us) {
  return QString::number(us / 1000.0, 'f', us < 10000.0 ? 2 : 1);
}
}  // namespace

PipelineStatusBar::PipelineStatusBar(QWidget* parent)
    : QStatusBar(parent),
      m_state(new QLabel(this)),
      m_rate(new QLabel(this)),
      m_latency(new QLabel(this)),
      m_dropped(new QLabel(this)),
      m_error(new QLabel(this)) {
  m_error->setStyleSheet("color: #ff6b6b; font-weight: bold;");
  m_latency->setToolTip("Per-stage latency of the frame on screen, milliseconds");
  m_dropped->setToolTip("Results the display skipped because a newer one was ready (the worker never waits)");
  addWidget(m_state);
  addWidget(m_error, 1);
  addPermanentWidget(m_latency);
  addPermanentWidget(m_rate);
  addPermanentWidget(m_dropped);
  m_state->setText("idle");
}

void PipelineStatusBar::showStatus(const PipelineStatus& s) {
  m_state->setText(s.source.isEmpty() ? s.state : s.state + " · " + s.source);
  m_rate->setText(QString("pipeline %1 fps · display %2 fps")
                      .arg(s.pipeline_fps, 0, 'f', 1)
                      .arg(s.display_fps, 0, 'f', 1));
  const auto& t = s.timings;
  m_latency->setText(
      QString("src %1 · vision %2 · analytic %3 · numeric %4 · collision %5 · reach %6 · total %7 ms")
          .arg(ms(t.source_us), ms(t.vision_us), ms(t.analytic_us), ms(t.numeric_us), ms(t.collision_us),
               ms(t.reach_us), ms(t.total_us)));
  m_dropped->setText(QString("frame %1 · dropped %2").arg(s.frames_processed).arg(s.frames_dropped));
}

void PipelineStatusBar::showError(const QString& message) {
  m_error->setText(message);
  m_error->setToolTip(message);
}

void PipelineStatusBar::clearError() {
  m_error->clear();
}

QString PipelineStatusBar::errorText() const {
  return m_error->text();
}

QString PipelineStatusBar::rateText() const {
  return m_rate->text();
}

}  // namespace reachlab::widgets
