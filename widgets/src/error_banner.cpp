#include "reachlab/widgets/error_banner.h"

#include <QHBoxLayout>
#include <QLabel>
#include <QPushButton>

namespace reachlab::widgets {

ErrorBanner::ErrorBanner(QWidget* parent) : QFrame(parent), m_label(new QLabel(this)) {
  setObjectName("ErrorBanner");
  setStyleSheet(
      "#ErrorBanner { background: #5c1f24; border: 1px solid #a33a43; border-radius: 3px; }"
      "#ErrorBanner QLabel { color: #ffd9dc; }");
  auto* layout = new QHBoxLayout(this);
  layout->setContentsMargins(10, 4, 6, 4);
  m_label->setWordWrap(true);
  m_label->setTextInteractionFlags(Qt::TextSelectableByMouse);
  layout->addWidget(m_label, 1);
  auto* dismiss = new QPushButton("Dismiss", this);
  dismiss->setFlat(true);
  connect(dismiss, &QPushButton::clicked, this, &QWidget::hide);
  layout->addWidget(dismiss);
  hide();
}

void ErrorBanner::showMessage(const QString& title, const QString& detail) {
  m_label->setText(QString("<b>%1</b> %2").arg(title.toHtmlEscaped(), detail.toHtmlEscaped()));
  show();
}

QString ErrorBanner::text() const {
  return m_label->text();
}

}  // namespace reachlab::widgets
