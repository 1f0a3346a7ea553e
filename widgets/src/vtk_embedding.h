// A VTK render window inside a Qt widget: the one way SceneView and StereoView put theirs on
// screen (a margin-less vertical layout holding a QVTKOpenGLNativeWidget of a minimum size).
#pragma once

#include <QSize>

class QVTKOpenGLNativeWidget;
class QWidget;
class vtkGenericOpenGLRenderWindow;

namespace reachlab::widgets {

// Gives `owner` a layout with the render window's widget in it; the widget is owned by `owner`.
QVTKOpenGLNativeWidget* embedRenderWindow(QWidget& owner, vtkGenericOpenGLRenderWindow* window,
                                          QSize minimum);

}  // namespace reachlab::widgets
