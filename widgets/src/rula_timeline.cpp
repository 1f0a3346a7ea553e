#include "rula_timeline.h"

#include <QMouseEvent>
#include <QPainter>
#include <QPainterPath>
#include <algorithm>
#include <cmath>
#include <limits>

#include "reachlab/widgets/palette.h"

namespace reachlab::widgets {
namespace {

QColor qcolor(const Rgb& c, int alpha = 255) {
  return QColor(c.r, c.g, c.b, alpha);
}

}  // namespace

RulaTimeline::RulaTimeline(QWidget* parent)
    : QWidget(parent), m_cursor(std::numeric_limits<double>::quiet_NaN()) {
  setObjectName("RulaTimeline");
  setToolTip("RULA grand score over the session (click: go to that time)");
}

void RulaTimeline::setSeries(const std::vector<double>& t_s, const std::vector<sessions::RulaFrame>& frames) {
  const std::size_t n = std::min(t_s.size(), frames.size());
  m_t.assign(t_s.begin(), t_s.begin() + static_cast<std::ptrdiff_t>(n));
  m_frames.assign(frames.begin(), frames.begin() + static_cast<std::ptrdiff_t>(n));
  update();
}

void RulaTimeline::clear() {
  m_t.clear();
  m_frames.clear();
  update();
}

void RulaTimeline::setCursorTime(double t_s) {
  m_cursor = t_s;
  update();
}

int RulaTimeline::validFrameCount() const {
  return static_cast<int>(
      std::count_if(m_frames.begin(), m_frames.end(), [](const sessions::RulaFrame& f) { return f.valid; }));
}

QRectF RulaTimeline::plotArea() const {
  return QRectF(36, 8, std::max(10, width() - 44), std::max(10, height() - 30));
}

double RulaTimeline::xOf(double t_s, const QRectF& a) const {
  if (m_t.size() < 2 || m_t.back() <= m_t.front()) return a.left();
  return a.left() + a.width() * (t_s - m_t.front()) / (m_t.back() - m_t.front());
}

double RulaTimeline::yOf(double score, const QRectF& a) const {
  // Scores 1..7 with half a step of room at each end.
  return a.bottom() - a.height() * (score - 0.5) / 7.0;
}

double RulaTimeline::timeAt(int x) const {
  const QRectF a = plotArea();
  if (m_t.size() < 2) return m_t.empty() ? 0.0 : m_t.front();
  const double f = std::clamp((x - a.left()) / a.width(), 0.0, 1.0);
  return m_t.front() + f * (m_t.back() - m_t.front());
}

void RulaTimeline::paintEvent(QPaintEvent*) {
  QPainter p(this);
  p.setRenderHint(QPainter::Antialiasing);
  p.fillRect(rect(), qcolor(colours::kBackground));
  const QRectF a = plotArea();
  // Action levels: 1–2, 3–4, 5–6, 7.
  const double edges[5] = {0.5, 2.5, 4.5, 6.5, 7.5};
  for (int level = 0; level < 4; ++level)
    p.fillRect(QRectF(a.left(), yOf(edges[level + 1], a), a.width(),
                      yOf(edges[level], a) - yOf(edges[level + 1], a)),
               qcolor(colours::kActionLevel[level], 45));
  p.setPen(QColor(170, 175, 185));
  for (int score = 1; score <= 7; ++score)
    p.drawText(QRectF(0, yOf(score, a) - 8, 30, 16), Qt::AlignRight | Qt::AlignVCenter,
               QString::number(score));
  if (m_t.size() >= 2) {
    p.drawText(QRectF(a.left(), a.bottom() + 4, 80, 16), Qt::AlignLeft,
               QString("%1 s").arg(m_t.front(), 0, 'f', 1));
    p.drawText(QRectF(a.right() - 80, a.bottom() + 4, 80, 16), Qt::AlignRight,
               QString("%1 s").arg(m_t.back(), 0, 'f', 1));
  }
  // The range band, then the two solvers' lines; a frame without a posture breaks them.
  for (std::size_t i = 0; i + 1 < m_frames.size(); ++i) {
    const auto& f = m_frames[i];
    if (!f.valid) continue;
    const double x0 = xOf(m_t[i], a), x1 = xOf(m_t[i + 1], a);
    p.fillRect(QRectF(x0, yOf(f.high + 0.25, a), std::max(1.0, x1 - x0),
                      yOf(f.low - 0.25, a) - yOf(f.high + 0.25, a)),
               QColor(200, 200, 230, 60));
  }
  const auto line = [&](auto score, const Rgb& colour, double offset) {
    QPainterPath path;
    bool open = false;
    for (std::size_t i = 0; i < m_frames.size(); ++i) {
      const int s = score(m_frames[i]);
      if (s <= 0) {
        open = false;
        continue;
      }
      const QPointF pt(xOf(m_t[i], a), yOf(s + offset, a));
      open ? path.lineTo(pt) : path.moveTo(pt);
      open = true;
    }
    p.setPen(QPen(qcolor(colour), 1.8));
    p.drawPath(path);
  };
  line([](const sessions::RulaFrame& f) { return f.analytic; }, colours::kAnalytic, 0.06);
  line([](const sessions::RulaFrame& f) { return f.numeric; }, colours::kNumeric, -0.06);
  if (std::isfinite(m_cursor) && m_t.size() >= 2) {
    p.setPen(QPen(QColor(255, 255, 255, 200), 1.0, Qt::DashLine));
    const double x = xOf(m_cursor, a);
    p.drawLine(QPointF(x, a.top()), QPointF(x, a.bottom()));
  }
  p.setPen(QColor(120, 125, 135));
  p.drawRect(a);
  if (m_frames.empty()) p.drawText(a, Qt::AlignCenter, "No RULA scores yet: evaluate the session.");
}

void RulaTimeline::mousePressEvent(QMouseEvent* event) {
  if (m_t.empty()) return;
  emit timeClicked(timeAt(event->pos().x()));
}

}  // namespace reachlab::widgets
