// RULA over a session's time: the analytic↔numeric range as a band, each solver's grand score
// as a line, the action levels as background, and a cursor at the time the player shows.
// Clicking a time asks for it (timeClicked), so the player can go there.
#pragma once

#include <QWidget>
#include <vector>

#include "reachlab/sessions/ergonomic_report.h"

namespace reachlab::widgets {

class RulaTimeline : public QWidget {
  Q_OBJECT
 public:
  explicit RulaTimeline(QWidget* parent = nullptr);

  // Times (seconds) and one RulaFrame per time; frames without a posture leave gaps.
  void setSeries(const std::vector<double>& t_s, const std::vector<sessions::RulaFrame>& frames);
  void clear();
  void setCursorTime(double t_s);  // NaN hides the cursor
  int validFrameCount() const;
  // The time a click at x (widget pixels) means, for tests.
  double timeAt(int x) const;

  QSize sizeHint() const override { return {640, 170}; }
  QSize minimumSizeHint() const override { return {240, 110}; }

 signals:
  void timeClicked(double t_s);

 protected:
  void paintEvent(QPaintEvent* event) override;
  void mousePressEvent(QMouseEvent* event) override;

 private:
  QRectF plotArea() const;
  double xOf(double t_s, const QRectF& area) const;
  double yOf(double score, const QRectF& area) const;

  std::vector<double> m_t;
  std::vector<sessions::RulaFrame> m_frames;
  double m_cursor;
};

}  // namespace reachlab::widgets
