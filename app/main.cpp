// reachlab: the workstation. Until the full main window lands this shows the default
// skeleton in a 3D view and says plainly which parts are still coming.
#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkCamera.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkLineSource.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <QApplication>
#include <QLabel>
#include <QMainWindow>
#include <QSurfaceFormat>
#include <QTimer>
#include <QVBoxLayout>

#include <CLI/CLI.hpp>
#include <iostream>

#include "reachlab/ik/skeleton.h"

namespace {

void addActor(vtkRenderer& renderer, vtkAlgorithm& source, double r, double g, double b) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputConnection(source.GetOutputPort());
  vtkNew<vtkActor> actor;
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(r, g, b);
  renderer.AddActor(actor);
}

void addSkeleton(vtkRenderer& renderer, const reachlab::ik::Skeleton& skeleton) {
  using reachlab::ik::Joint;
  const std::pair<Joint, Joint> bones[] = {{Joint::Foot, Joint::Back},
                                           {Joint::Back, Joint::Thorax},
                                           {Joint::Thorax, Joint::Neck},
                                           {Joint::Neck, Joint::Head},
                                           {Joint::ShoulderLeft, Joint::ShoulderRight},
                                           {Joint::ShoulderLeft, Joint::ElbowLeft},
                                           {Joint::ElbowLeft, Joint::WristLeft},
                                           {Joint::ShoulderRight, Joint::ElbowRight},
                                           {Joint::ElbowRight, Joint::WristRight}};
  for (const auto& [a, b] : bones) {
    vtkNew<vtkLineSource> line;
    line->SetPoint1(skeleton.rest(a).data());
    line->SetPoint2(skeleton.rest(b).data());
    addActor(renderer, *line, 0.9, 0.9, 0.9);
  }
  for (const auto& p : skeleton.rest_W) {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetCenter(p.data());
    sphere->SetRadius(0.025);
    addActor(renderer, *sphere, 0.95, 0.6, 0.2);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"ReachLab workstation"};
  std::string screenshot;
  int quit_after_ms = 0;
  cli.set_version_flag("--version", std::string("reachlab ") + REACHLAB_VERSION);
  cli.add_option("--screenshot", screenshot, "Write a PNG of the main window, then quit");
  cli.add_option("--quit-after-ms", quit_after_ms, "Quit after this many milliseconds (0: stay open)");
  CLI11_PARSE(cli, argc, argv);

  QSurfaceFormat::setDefaultFormat(QVTKOpenGLNativeWidget::defaultFormat());
  QApplication app(argc, argv);
  QMainWindow window;
  window.setWindowTitle("ReachLab");
  auto* central = new QWidget;
  auto* layout = new QVBoxLayout(central);
  auto* banner = new QLabel(
      "ReachLab foundation build: this view shows the default calibration skeleton only.\n"
      "Coming next: synthetic performer, stereo views with overlays, analytic and numeric IK side by side.");
  layout->addWidget(banner);
  auto* view = new QVTKOpenGLNativeWidget;
  vtkNew<vtkGenericOpenGLRenderWindow> render_window;
  view->setRenderWindow(render_window);
  vtkNew<vtkRenderer> renderer;
  renderer->SetBackground(0.12, 0.13, 0.16);
  render_window->AddRenderer(renderer);
  vtkNew<vtkPlaneSource> floor;
  floor->SetOrigin(-1, -1, 0);
  floor->SetPoint1(1, -1, 0);
  floor->SetPoint2(-1, 1, 0);
  addActor(*renderer, *floor, 0.3, 0.32, 0.35);
  addSkeleton(*renderer, reachlab::ik::defaultSkeleton());
  // Look at the subject from the front-left, z up, as an engineer stands beside the cameras.
  renderer->GetActiveCamera()->SetPosition(3.2, 1.8, 1.6);
  renderer->GetActiveCamera()->SetFocalPoint(0.0, 0.0, 0.9);
  renderer->GetActiveCamera()->SetViewUp(0.0, 0.0, 1.0);
  renderer->ResetCameraClippingRange();
  layout->addWidget(view, 1);
  window.setCentralWidget(central);
  window.resize(1200, 800);
  window.show();

  if (!screenshot.empty()) {
    QTimer::singleShot(500, [&] {
      const bool ok = window.grab().save(QString::fromStdString(screenshot));
      std::cerr << (ok ? "wrote " : "could not write ") << screenshot << '\n';
      app.exit(ok ? 0 : 1);
    });
  } else if (quit_after_ms > 0) {
    QTimer::singleShot(quit_after_ms, &app, &QApplication::quit);
  }
  return app.exec();
}
