// A red banner across the top of the main window for errors the user must see (a camera
// lost, a file that cannot be read): stays until dismissed or replaced.
#pragma once

#include <QFrame>

class QLabel;

namespace reachlab::widgets {

class ErrorBanner : public QFrame {
  Q_OBJECT
 public:
  explicit ErrorBanner(QWidget* parent = nullptr);
  void showMessage(const QString& title, const QString& detail);
  QString text() const;

 private:
  QLabel* m_label;
};

}  // namespace reachlab::widgets
