#include "gui/rendering.h"

#include <vtkOpenGLRenderWindow.h>

#include <QOffscreenSurface>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>

namespace reachlab::app {

std::string openGlRenderer() {
  QOffscreenSurface surface;
  surface.setFormat(QSurfaceFormat::defaultFormat());
  surface.create();
  QOpenGLContext context;
  context.setFormat(QSurfaceFormat::defaultFormat());
  if (!context.create() || !context.makeCurrent(&surface)) return {};
  const auto* name = reinterpret_cast<const char*>(context.functions()->glGetString(GL_RENDERER));
  std::string renderer = name ? name : "";
  context.doneCurrent();
  return renderer;
}

bool isSoftwareRenderer(const std::string& renderer) {
  for (const char* soft : {"llvmpipe", "softpipe", "swrast", "Software Rasterizer"})
    if (renderer.find(soft) != std::string::npos) return true;
  return false;
}

bool configureRenderingForThisMachine() {
  static const bool software = isSoftwareRenderer(openGlRenderer());
  if (software) vtkOpenGLRenderWindow::SetGlobalMaximumNumberOfMultiSamples(0);
  return software;
}

}  // namespace reachlab::app
