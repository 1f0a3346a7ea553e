#include "target_answers.h"

#include <QTableWidgetItem>
#include <cmath>

namespace reachlab::widgets {

QString answerText(const sessions::TargetAnswer& a, bool compact) {
  const ik::ReachPrediction& p = a.predicted;
  if (compact) {
    if (a.verdict == "neither")
      return p.collision_free ? QString("neither · %1 cm short").arg(p.residual * 100.0, 0, 'f', 0)
                              : QString("neither · collision");
    return QString("%1 · RULA %2").arg(a.reached_in_session ? "reached" : "predicted").arg(p.rula.grand);
  }
  if (a.verdict == "neither")
    return p.collision_free || !p.balanced ? QString("neither (wrist %1 cm short%2)")
                                                 .arg(p.residual * 100.0, 0, 'f', 0)
                                                 .arg(p.balanced ? "" : ", off balance")
                                           : QString("neither (only in collision)");
  return QString("%1 · RULA %2").arg(QString::fromStdString(a.verdict)).arg(p.rula.grand);
}

QColor answerColour(const sessions::TargetAnswer& a) {
  if (a.verdict == "neither") return QColor(120, 40, 40);
  return a.predicted.rula.action_level <= 1 ? QColor(40, 110, 55) : QColor(125, 95, 25);
}

QString answerDetails(const sessions::TargetAnswer& a) {
  const ik::ReachPrediction& p = a.predicted;
  QString s = QString("<b>%1</b><br>").arg(QString::fromStdString(a.target).toHtmlEscaped());
  s += a.reached_in_session                 ? QString("Reached in the session.<br>")
       : std::isfinite(a.session_closest_m) ? QString("Not reached in the session (closest wrist %1 cm).<br>")
                                                  .arg(a.session_closest_m * 100.0, 0, 'f', 1)
                                            : QString("No recorded wrist sample near it.<br>");
  s += QString("Prediction: %1, %2 hand, wrist %3 cm off%4%5.<br>")
           .arg(p.reachable ? "reachable" : "unreachable")
           .arg(p.hand == ik::Side::Left ? "left" : "right")
           .arg(p.residual * 100.0, 0, 'f', 1)
           .arg(p.collision_free ? "" : ", touching an obstacle")
           .arg(p.balanced ? "" : ", off balance");
  if (p.rula.valid)
    s += QString(
             "Predicted posture: RULA %1 (action level %2); ISO 11226 trunk %3, upper arms %4 / %5, neck %6.")
             .arg(p.rula.grand)
             .arg(p.rula.action_level)
             .arg(QString::fromStdString(std::string(ik::isoZoneName(p.iso[ik::IsoBodyPart::Trunk].zone))))
             .arg(QString::fromStdString(
                 std::string(ik::isoZoneName(p.iso[ik::IsoBodyPart::UpperArmLeft].zone))))
             .arg(QString::fromStdString(
                 std::string(ik::isoZoneName(p.iso[ik::IsoBodyPart::UpperArmRight].zone))))
             .arg(QString::fromStdString(std::string(ik::isoZoneName(p.iso[ik::IsoBodyPart::Neck].zone))));
  return s;
}

QTableWidgetItem* answerItem(const sessions::TargetAnswer& a, bool compact) {
  auto* item = new QTableWidgetItem(answerText(a, compact));
  item->setBackground(answerColour(a));
  item->setToolTip(answerDetails(a));
  item->setFlags(Qt::ItemIsSelectable | Qt::ItemIsEnabled);
  return item;
}

}  // namespace reachlab::widgets
