// The page every vision calibration step shows (chroma key, skin, empty scene): its
// instructions above the two camera views on the left, a 400 px column of controls on the right.
#pragma once

#include <QString>
#include <array>

class QLabel;
class QVBoxLayout;
class QWidget;

namespace reachlab::widgets {

class StereoView;

struct StepPage {
  std::array<StereoView*, 2> views{};  // left, right camera
  QVBoxLayout* side = nullptr;         // the controls' column (no margins)
};

// Lays `step` out as such a page (the step owns every widget).
StepPage buildStepPage(QWidget& step, const QString& instructions, const QString& left_title,
                       const QString& right_title);

// A label that wraps its text (instructions, status lines).
QLabel* wrappedLabel(const QString& text);

}  // namespace reachlab::widgets
