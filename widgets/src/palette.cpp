#include "reachlab/widgets/palette.h"

#include <QApplication>
#include <QPalette>
#include <QStyleFactory>

namespace reachlab::widgets {

void applyDarkTheme(QApplication& app) {
  app.setStyle(QStyleFactory::create("Fusion"));
  QPalette p;
  const QColor window(37, 39, 45), base(27, 29, 34), text(220, 222, 228), disabled(120, 122, 128);
  const QColor accent(60, 150, 230);
  p.setColor(QPalette::Window, window);
  p.setColor(QPalette::WindowText, text);
  p.setColor(QPalette::Base, base);
  p.setColor(QPalette::AlternateBase, window);
  p.setColor(QPalette::ToolTipBase, base);
  p.setColor(QPalette::ToolTipText, text);
  p.setColor(QPalette::Text, text);
  p.setColor(QPalette::Button, QColor(48, 51, 58));
  p.setColor(QPalette::ButtonText, text);
  p.setColor(QPalette::BrightText, Qt::red);
  p.setColor(QPalette::Link, accent);
  p.setColor(QPalette::Highlight, accent);
  p.setColor(QPalette::HighlightedText, Qt::white);
  p.setColor(QPalette::Disabled, QPalette::Text, disabled);
  p.setColor(QPalette::Disabled, QPalette::ButtonText, disabled);
  p.setColor(QPalette::Disabled, QPalette::WindowText, disabled);
  app.setPalette(p);
  app.setStyleSheet(
      "QGroupBox { border: 1px solid #3a3d45; border-radius: 4px; margin-top: 1.2em; padding-top: 4px; }"
      "QGroupBox::title { subcontrol-origin: margin; left: 8px; padding: 0 4px; color: #9fb4d0; }"
      "QStatusBar { background: #1f2126; color: #c8cad0; }"
      "QStatusBar QLabel { padding: 0 6px; }"
      "QToolTip { border: 1px solid #3a3d45; }");
}

}  // namespace reachlab::widgets
