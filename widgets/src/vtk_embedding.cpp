#include "vtk_embedding.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <QVBoxLayout>

namespace reachlab::widgets {

QVTKOpenGLNativeWidget* embedRenderWindow(QWidget& owner, vtkGenericOpenGLRenderWindow* window,
                                          QSize minimum) {
  auto* layout = new QVBoxLayout(&owner);
  layout->setContentsMargins(0, 0, 0, 0);
  auto* widget = new QVTKOpenGLNativeWidget(&owner);
  widget->setRenderWindow(window);
  widget->setMinimumSize(minimum);
  layout->addWidget(widget);
  return widget;
}

}  // namespace reachlab::widgets
