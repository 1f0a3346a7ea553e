#include "reachlab/widgets/scene_view.h"

#include <QVTKOpenGLNativeWidget.h>
#include <vtkActor.h>
#include <vtkActorCollection.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkPlaneSource.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTextActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>

#include <QVBoxLayout>
#include <vector>

#include "reachlab/widgets/palette.h"
#include "scene_view_impl.h"

namespace reachlab::widgets {
namespace {

vtkSmartPointer<vtkActor> polyActor(vtkPolyData* data, bool cell_colours) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(data);
  if (cell_colours)
    mapper->SetScalarModeToUseCellData();
  else
    mapper->ScalarVisibilityOff();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  return actor;
}

// Floor grid, 4 m × 4 m at 0.25 m, with the world axes at the origin (x red, y green, z blue).
vtkSmartPointer<vtkPolyData> floorGrid() {
  auto data = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  auto segment = [&](double x0, double y0, double z0, double x1, double y1, double z1, Rgb c) {
    const vtkIdType ids[2] = {points->InsertNextPoint(x0, y0, z0), points->InsertNextPoint(x1, y1, z1)};
    lines->InsertNextCell(2, ids);
    colours->InsertNextTuple3(c.r, c.g, c.b);
  };
  constexpr double kHalf = 2.0, kStep = 0.25;
  for (int i = 0; i <= static_cast<int>(2 * kHalf / kStep); ++i) {
    const double s = -kHalf + i * kStep;
    const Rgb c = (i % 4 == 0) ? Rgb{78, 84, 96} : Rgb{56, 60, 70};
    segment(s, -kHalf, 0.001, s, kHalf, 0.001, c);
    segment(-kHalf, s, 0.001, kHalf, s, 0.001, c);
  }
  segment(0, 0, 0.003, 0.3, 0, 0.003, {230, 70, 70});
  segment(0, 0, 0.003, 0, 0.3, 0.003, {70, 220, 90});
  segment(0, 0, 0.003, 0, 0, 0.3, {80, 130, 255});
  data->SetPoints(points);
  data->SetLines(lines);
  data->GetCellData()->SetScalars(colours);
  return data;
}

// A camera as a pyramid from its centre to the image corners at `depth` metres.
void addFrustum(const cv::Matx33d& K, const cv::Size& size, const Eigen::Isometry3d& X_WC, double depth,
                vtkPoints& points, vtkCellArray& lines) {
  const double w = size.width > 0 ? size.width : 640, h = size.height > 0 ? size.height : 480;
  const double corners[4][2] = {{0, 0}, {w, 0}, {w, h}, {0, h}};
  const Eigen::Vector3d c_W = X_WC.translation();
  const vtkIdType centre = points.InsertNextPoint(c_W.data());
  vtkIdType ids[4];
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector3d p_C((corners[i][0] - K(0, 2)) / K(0, 0) * depth,
                              (corners[i][1] - K(1, 2)) / K(1, 1) * depth, depth);
    const Eigen::Vector3d p_W = X_WC * p_C;
    ids[i] = points.InsertNextPoint(p_W.data());
    const vtkIdType ray[2] = {centre, ids[i]};
    lines.InsertNextCell(2, ray);
  }
  for (int i = 0; i < 4; ++i) {
    const vtkIdType edge[2] = {ids[i], ids[(i + 1) % 4]};
    lines.InsertNextCell(2, edge);
  }
  // The image's "up" edge gets a small tick so the camera's roll is visible.
  const Eigen::Vector3d top_W = X_WC * Eigen::Vector3d((w / 2 - K(0, 2)) / K(0, 0) * depth,
                                                       (-0.15 * h - K(1, 2)) / K(1, 1) * depth, depth);
  const vtkIdType tick[3] = {ids[0], points.InsertNextPoint(top_W.data()), ids[1]};
  lines.InsertNextCell(3, tick);
}

}  // namespace

SceneView::Impl::Impl()
    : skeletons{SkeletonActors(colours::kAnalytic, 0.022, 0.032),
                SkeletonActors(colours::kNumeric, 0.022, 0.032),
                SkeletonActors(colours::kTruth, 0.008, 0.014, 0.6)} {}

void SceneView::Impl::renderLinked() {
  for (SceneView* view : linked) view->m_impl->window->Render();
}

SceneView::SceneView(const QString& title, QWidget* parent)
    : QWidget(parent), m_impl(std::make_unique<Impl>()) {
  Impl& d = *m_impl;
  auto* layout = new QVBoxLayout(this);
  layout->setContentsMargins(0, 0, 0, 0);
  d.vtk_widget = new QVTKOpenGLNativeWidget(this);
  d.vtk_widget->setRenderWindow(d.window);
  d.vtk_widget->setMinimumSize(240, 180);
  layout->addWidget(d.vtk_widget);
  d.window->AddRenderer(d.renderer);
  d.renderer->SetBackground(colours::kBackground.rf(), colours::kBackground.gf(), colours::kBackground.bf());
  d.renderer->SetBackground2(0.08, 0.09, 0.11);
  d.renderer->GradientBackgroundOn();
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  d.window->GetInteractor()->SetInteractorStyle(style);
  d.interaction_observer->SetClientData(&d);
  d.interaction_observer->SetCallback(
      [](vtkObject*, unsigned long, void* client, void*) { static_cast<Impl*>(client)->renderLinked(); });
  d.window->GetInteractor()->AddObserver(vtkCommand::InteractionEvent, d.interaction_observer);
  d.window->GetInteractor()->AddObserver(vtkCommand::MouseWheelForwardEvent, d.interaction_observer, -1.0f);
  d.window->GetInteractor()->AddObserver(vtkCommand::MouseWheelBackwardEvent, d.interaction_observer, -1.0f);

  d.floor = floorGrid();
  d.floor_actor = polyActor(d.floor, true);
  d.floor_actor->GetProperty()->SetLighting(false);
  d.renderer->AddActor(d.floor_actor);
  vtkNew<vtkPlaneSource> plane;
  plane->SetOrigin(-2, -2, 0);
  plane->SetPoint1(2, -2, 0);
  plane->SetPoint2(-2, 2, 0);
  plane->Update();
  d.floor_plane = polyActor(plane->GetOutput(), false);
  d.floor_plane->GetProperty()->SetColor(0.16, 0.17, 0.2);
  d.floor_plane->GetProperty()->SetOpacity(0.8);
  d.renderer->AddActor(d.floor_plane);

  d.frusta_data->SetPoints(d.frusta_points);
  d.frusta_data->SetLines(d.frusta_lines);
  d.frusta_actor = polyActor(d.frusta_data, false);
  d.frusta_actor->GetProperty()->SetColor(0.85, 0.85, 0.5);
  d.frusta_actor->GetProperty()->SetLineWidth(1.5);
  d.frusta_actor->GetProperty()->SetLighting(false);
  d.renderer->AddActor(d.frusta_actor);
  for (int i = 0; i < 2; ++i) {
    d.camera_labels[i] = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    d.camera_labels[i]->SetInput(i == 0 ? "left camera" : "right camera");
    d.camera_labels[i]->GetTextProperty()->SetFontSize(13);
    d.camera_labels[i]->GetTextProperty()->SetColor(0.85, 0.85, 0.5);
    d.camera_labels[i]->SetVisibility(false);
    d.renderer->AddActor(d.camera_labels[i]);
  }

  for (auto& skeleton : d.skeletons) skeleton.addTo(*d.renderer);

  const Rgb goal_colours[4] = {colours::kHead, colours::kLeft, colours::kRight, colours::kCog};
  for (int i = 0; i < 4; ++i) {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(i == 3 ? 0.025 : 0.04);
    sphere->SetThetaResolution(20);
    sphere->SetPhiResolution(14);
    sphere->Update();
    d.goals[i] = polyActor(sphere->GetOutput(), false);
    d.goals[i]->GetProperty()->SetColor(goal_colours[i].rf(), goal_colours[i].gf(), goal_colours[i].bf());
    d.goals[i]->GetProperty()->SetOpacity(0.45);
    d.goals[i]->SetVisibility(false);
    d.renderer->AddActor(d.goals[i]);
  }

  d.owner = this;
  d.buildLayers(*d.renderer);
  d.box_widget->SetInteractor(d.window->GetInteractor());

  d.title_text = title;
  d.title->SetInput(title.toUtf8().constData());
  d.title->GetTextProperty()->SetFontSize(14);
  d.title->GetTextProperty()->SetColor(0.8, 0.85, 0.92);
  d.title->SetPosition(8, 8);
  d.renderer->AddViewProp(d.title);
  resetCamera();
}

SceneView::~SceneView() {
  // Views sharing our camera must not call back into a destroyed view.
  for (SceneView* view : m_impl->linked) {
    auto& other = view->m_impl->linked;
    other.erase(std::remove(other.begin(), other.end(), this), other.end());
  }
}

void SceneView::setCalibration(const pipeline::StereoCalibration& calib) {
  Impl& d = *m_impl;
  d.frusta_points->Reset();
  d.frusta_lines->Reset();
  addFrustum(calib.M1, calib.image_size, calib.X_WCl, 0.25, *d.frusta_points, *d.frusta_lines);
  addFrustum(calib.M2, calib.image_size, calib.X_WCr(), 0.25, *d.frusta_points, *d.frusta_lines);
  d.frusta_points->Modified();
  d.frusta_lines->Modified();
  d.frusta_data->Modified();
  const Eigen::Isometry3d poses[2] = {calib.X_WCl, calib.X_WCr()};
  for (int i = 0; i < 2; ++i) {
    const Eigen::Vector3d p = poses[i].translation() + Eigen::Vector3d(0, 0, 0.08);
    d.camera_labels[i]->SetPosition(p.x(), p.y(), p.z());
    d.camera_labels[i]->SetVisibility(true);
  }
  d.frustum_count = 2;
}

void SceneView::setSkeleton(SkeletonSlot slot, const std::array<Eigen::Vector3d, ik::kJointCount>& p_W) {
  SkeletonActors& s = m_impl->skeletons[static_cast<int>(slot)];
  s.update(p_W);
  s.setVisible(m_impl->slot_enabled[static_cast<int>(slot)]);
}

void SceneView::setSkeletonVisible(SkeletonSlot slot, bool visible) {
  m_impl->slot_enabled[static_cast<int>(slot)] = visible;
  if (!visible) m_impl->skeletons[static_cast<int>(slot)].setVisible(false);
}

void SceneView::setSkeletonHighlight(SkeletonSlot slot, const std::array<bool, kBoneCount>& highlighted) {
  m_impl->skeletons[static_cast<int>(slot)].setHighlighted(highlighted);
}

void SceneView::setGoals(const ik::EffectorGoals& goals) {
  const std::optional<Eigen::Vector3d>* all[4] = {&goals.head_W, &goals.wrist_left_W, &goals.wrist_right_W,
                                                  &goals.cog_W};
  for (int i = 0; i < 4; ++i) {
    vtkActor* actor = m_impl->goals[i];
    if (*all[i]) {
      const Eigen::Vector3d& p = **all[i];
      actor->SetPosition(p.x(), p.y(), p.z());
      actor->SetVisibility(true);
    } else {
      actor->SetVisibility(false);
    }
  }
}

void SceneView::setCaption(const QString& text) {
  m_impl->caption_text = text;
  const QString full = text.isEmpty() ? m_impl->title_text : m_impl->title_text + "  ·  " + text;
  m_impl->title->SetInput(full.toUtf8().constData());
}

void SceneView::setTitle(const QString& title) {
  m_impl->title_text = title;
  setCaption(m_impl->caption_text);
}

void SceneView::shareCameraWith(SceneView& other) {
  m_impl->renderer->SetActiveCamera(other.m_impl->renderer->GetActiveCamera());
  m_impl->linked.push_back(&other);
  other.m_impl->linked.push_back(this);
}

void SceneView::resetCamera() {
  vtkCamera* camera = m_impl->renderer->GetActiveCamera();
  camera->SetPosition(2.6, 3.4, 2.1);
  camera->SetFocalPoint(0.9, 0.0, 0.8);
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(35.0);
  m_impl->renderer->ResetCameraClippingRange();
}

void SceneView::render() {
  m_impl->renderer->ResetCameraClippingRange();
  m_impl->window->Render();
}

bool SceneView::skeletonVisible(SkeletonSlot slot) const {
  return m_impl->skeletons[static_cast<int>(slot)].visible();
}
int SceneView::highlightedBoneCount(SkeletonSlot slot) const {
  return m_impl->skeletons[static_cast<int>(slot)].highlightedCount();
}
int SceneView::visibleGoalCount() const {
  int n = 0;
  for (const auto& goal : m_impl->goals) n += goal->GetVisibility() ? 1 : 0;
  return n;
}
int SceneView::cameraFrustumCount() const {
  return m_impl->frustum_count;
}
int SceneView::visibleActorCount() const {
  return m_impl->renderer->VisibleActorCount();
}

}  // namespace reachlab::widgets
