// How a target's three answers read in the GUI's tables (the live prediction panel and the
// session's ergonomics tab): the verdict with the predicted posture's RULA, its colour, and a
// tooltip with the details.
#pragma once

#include <QColor>
#include <QString>

#include "reachlab/sessions/ergonomic_report.h"

class QTableWidgetItem;

namespace reachlab::widgets {

// "reached in the session · RULA 3", "reachable by prediction · RULA 7", "neither (wrist 74 cm short)";
// `compact` (a narrow dock): "reached · RULA 3", "predicted · RULA 7", "neither · 74 cm short".
QString answerText(const sessions::TargetAnswer& answer, bool compact = false);
// Green for a reach in an acceptable posture (action level 1–2), amber for a reach that needs a
// change (3–4), red for neither.
QColor answerColour(const sessions::TargetAnswer& answer);
QString answerDetails(const sessions::TargetAnswer& answer);
// A table cell showing the answer.
QTableWidgetItem* answerItem(const sessions::TargetAnswer& answer, bool compact = false);

}  // namespace reachlab::widgets
