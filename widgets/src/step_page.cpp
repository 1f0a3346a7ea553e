#include "step_page.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QVBoxLayout>
#include <QWidget>

#include "reachlab/widgets/stereo_view.h"

namespace reachlab::widgets {

QLabel* wrappedLabel(const QString& text) {
  auto* label = new QLabel(text);
  label->setWordWrap(true);
  return label;
}

StepPage buildStepPage(QWidget& step, const QString& instructions, const QString& left_title,
                       const QString& right_title) {
  StepPage page;
  auto* root = new QHBoxLayout(&step);
  auto* column = new QVBoxLayout;
  column->addWidget(wrappedLabel(instructions));
  auto* views = new QHBoxLayout;
  page.views = {new StereoView(left_title), new StereoView(right_title)};
  views->addWidget(page.views[0]);
  views->addWidget(page.views[1]);
  column->addLayout(views, 1);
  root->addLayout(column, 1);
  auto* side_panel = new QWidget;
  side_panel->setFixedWidth(400);
  page.side = new QVBoxLayout(side_panel);
  page.side->setContentsMargins(0, 0, 0, 0);
  root->addWidget(side_panel);
  return page;
}

}  // namespace reachlab::widgets
