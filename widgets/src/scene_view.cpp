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
#include <vtkMatrix4x4.h>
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

#include <QResizeEvent>
#include <QVBoxLayout>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "reachlab/widgets/palette.h"
#include "scene_view_access.h"
#include "scene_view_impl.h"
#include "vtk_embedding.h"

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
  if (frustum_count == 2) placeCameraLabels();  // used by this view's next render
  for (SceneView* view : linked) {
    if (view->m_impl->frustum_count == 2) view->m_impl->placeCameraLabels();
    view->m_impl->window->Render();
  }
}

void SceneView::Impl::placeCameraLabels() {
  // The two cameras sit a baseline apart, often a few pixels on screen: labels centred on each
  // overlapped. Each grows away from the other instead, the one on screen left to the left.
  vtkCamera* camera = renderer->GetActiveCamera();
  vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(aspect(), -1.0, 1.0);
  double screen_x[2];
  for (int i = 0; i < 2; ++i) {
    double in[4] = {0, 0, 0, 1}, out[4];
    camera_labels[i]->GetPosition(in);
    m->MultiplyPoint(in, out);
    screen_x[i] = out[3] != 0.0 ? out[0] / out[3] : 0.0;
  }
  const int leftmost = screen_x[0] <= screen_x[1] ? 0 : 1;
  for (int i = 0; i < 2; ++i) {
    vtkTextProperty* text = camera_labels[i]->GetTextProperty();
    text->SetVerticalJustificationToBottom();
    if (i == leftmost) {
      text->SetJustificationToRight();
      camera_labels[i]->SetDisplayOffset(-10, 8);
    } else {
      text->SetJustificationToLeft();
      camera_labels[i]->SetDisplayOffset(10, 8);
    }
  }
}

double SceneView::Impl::aspect() const {
  const int w = vtk_widget->width(), h = vtk_widget->height();
  return w > 0 && h > 0 ? static_cast<double>(w) / h : 4.0 / 3.0;
}

void SceneView::Impl::stopAutoFrame() {
  auto_frame = false;
  frame_pending = false;
  for (SceneView* view : linked) {
    view->m_impl->auto_frame = false;
    view->m_impl->frame_pending = false;
  }
}

void SceneView::Impl::frameBody(double view_aspect) {
  // From the front-left and above, as the default viewpoint always looked.
  const Eigen::Vector3d direction = Eigen::Vector3d(-1.7, -3.4, -1.3).normalized();
  // A sphere around the body's centre holding a standing subject (≈1.8 m), its reach and a
  // margin for the view's title.
  constexpr double kRadius = 1.2;
  constexpr double kViewAngleDeg = 35.0;
  const double half_v = kViewAngleDeg / 2.0 * 3.14159265358979323846 / 180.0;
  const double half_h = std::atan(std::tan(half_v) * view_aspect);
  // Far enough that the sphere fits the narrower of the two angles.
  const double distance = kRadius / std::sin(std::min(half_v, half_h));
  vtkCamera* camera = renderer->GetActiveCamera();
  const Eigen::Vector3d position = body_centre - distance * direction;
  camera->SetFocalPoint(body_centre.x(), body_centre.y(), body_centre.z());
  camera->SetPosition(position.x(), position.y(), position.z());
  camera->SetViewUp(0.0, 0.0, 1.0);
  camera->SetViewAngle(kViewAngleDeg);
  renderer->ResetCameraClippingRange();
  frame_pending = !have_body;
  for (SceneView* view : linked) view->m_impl->frame_pending = frame_pending;  // same camera
}

SceneView::SceneView(const QString& title, QWidget* parent)
    : QWidget(parent), m_impl(std::make_unique<Impl>()) {
  Impl& d = *m_impl;
  d.vtk_widget = embedRenderWindow(*this, d.window, QSize(240, 180));
  d.window->AddRenderer(d.renderer);
  d.renderer->SetBackground(colours::kBackground.rf(), colours::kBackground.gf(), colours::kBackground.bf());
  d.renderer->SetBackground2(0.08, 0.09, 0.11);
  d.renderer->GradientBackgroundOn();
  vtkNew<vtkInteractorStyleTrackballCamera> style;
  d.window->GetInteractor()->SetInteractorStyle(style);
  d.interaction_observer->SetClientData(&d);
  d.interaction_observer->SetCallback([](vtkObject*, unsigned long, void* client, void*) {
    Impl& impl = *static_cast<Impl*>(client);
    impl.stopAutoFrame();  // the user's viewpoint is kept from now on
    impl.renderLinked();
  });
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

  const Rgb elbow_colours[2] = {colours::kLeft, colours::kRight};
  for (int i = 0; i < 2; ++i) {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(0.03);
    sphere->SetThetaResolution(16);
    sphere->SetPhiResolution(12);
    sphere->Update();
    d.elbow_goals[i] = polyActor(sphere->GetOutput(), false);
    d.elbow_goals[i]->GetProperty()->SetColor(elbow_colours[i].rf(), elbow_colours[i].gf(),
                                              elbow_colours[i].bf());
    d.elbow_goals[i]->SetVisibility(false);
    d.renderer->AddActor(d.elbow_goals[i]);
    d.elbow_labels[i] = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    d.elbow_labels[i]->GetTextProperty()->SetFontSize(12);
    d.elbow_labels[i]->GetTextProperty()->SetColor(elbow_colours[i].rf(), elbow_colours[i].gf(),
                                                   elbow_colours[i].bf());
    d.elbow_labels[i]->SetDisplayOffset(12, 10);  // above-right, off the upper arm
    d.elbow_labels[i]->SetVisibility(false);
    d.renderer->AddActor(d.elbow_labels[i]);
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
  Impl& d = *m_impl;
  SkeletonActors& s = d.skeletons[static_cast<int>(slot)];
  s.update(p_W);
  s.setVisible(d.slot_enabled[static_cast<int>(slot)]);
  if (d.slot_enabled[static_cast<int>(slot)]) {
    // The centre of the joints' bounding box: where a framing aims (see frameBody).
    Eigen::Vector3d lo = p_W[0], hi = p_W[0];
    bool finite = true;
    for (const Eigen::Vector3d& p : p_W) {
      finite = finite && p.allFinite();
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    if (finite) {
      d.body_centre = (lo + hi) / 2.0;
      d.have_body = true;
      for (SceneView* view : d.linked) {
        view->m_impl->body_centre = d.body_centre;
        view->m_impl->have_body = true;
      }
    }
  }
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
  setGoalsElbows(goals);
}

void SceneView::setGoalsElbows(const ik::EffectorGoals& goals) {
  const std::optional<ik::ElbowGoal>* elbows[2] = {&goals.elbow_left, &goals.elbow_right};
  for (int i = 0; i < 2; ++i) {
    vtkActor* actor = m_impl->elbow_goals[i];
    vtkBillboardTextActor3D* label = m_impl->elbow_labels[i];
    const bool shown = m_impl->elbow_enabled && *elbows[i] && (*elbows[i])->p_W.allFinite();
    actor->SetVisibility(shown);
    label->SetVisibility(shown);
    if (!shown) continue;
    const ik::ElbowGoal& g = **elbows[i];
    const double c = std::clamp(g.confidence, 0.0, 1.0);
    actor->SetPosition(g.p_W.x(), g.p_W.y(), g.p_W.z());
    // Never fully transparent: a weak cue still shows where it is.
    actor->GetProperty()->SetOpacity(0.15 + 0.75 * c);
    label->SetPosition(g.p_W.x(), g.p_W.y(), g.p_W.z());
    char text[8];
    std::snprintf(text, sizeof text, "%.2f", c);
    label->SetInput(text);
  }
}

void SceneView::setElbowCueVisible(bool visible) {
  m_impl->elbow_enabled = visible;
  if (!visible)
    for (int i = 0; i < 2; ++i) {
      m_impl->elbow_goals[i]->SetVisibility(false);
      m_impl->elbow_labels[i]->SetVisibility(false);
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
  Impl& d = *m_impl;
  d.auto_frame = true;
  for (SceneView* view : d.linked) view->m_impl->auto_frame = true;
  d.frameBody(d.aspect());
}

void SceneView::resizeEvent(QResizeEvent* event) {
  QWidget::resizeEvent(event);
  // Only a visible view decides: a hidden one (the numeric half while overlaid) has no shape.
  // The repaint that follows a resize renders through the new framing.
  const QSize size = event->size();
  if (m_impl->auto_frame && isVisible() && size.width() > 0 && size.height() > 0)
    m_impl->frameBody(static_cast<double>(size.width()) / size.height());
}

void SceneView::render() {
  Impl& d = *m_impl;
  // Framed on the default body until the first skeleton arrives: once more on the real one.
  if (d.auto_frame && d.frame_pending && d.have_body && isVisible()) {
    d.frameBody(d.aspect());
    for (SceneView* view : d.linked)
      if (view->isVisible()) view->m_impl->window->Render();
  }
  if (d.frustum_count == 2) d.placeCameraLabels();
  d.renderer->ResetCameraClippingRange();
  d.window->Render();
}

Eigen::Vector2d SceneViewAccess::viewportPosition(const SceneView& view, const Eigen::Vector3d& p_W) {
  vtkCamera* camera = view.m_impl->renderer->GetActiveCamera();
  vtkMatrix4x4* m = camera->GetCompositeProjectionTransformMatrix(view.m_impl->aspect(), -1.0, 1.0);
  const double in[4] = {p_W.x(), p_W.y(), p_W.z(), 1.0};
  double out[4];
  m->MultiplyPoint(in, out);
  return {(out[0] / out[3] + 1.0) / 2.0, (out[1] / out[3] + 1.0) / 2.0};
}

bool SceneViewAccess::skeletonVisible(const SceneView& view, SkeletonSlot slot) {
  return view.m_impl->skeletons[static_cast<int>(slot)].visible();
}
int SceneViewAccess::highlightedBoneCount(const SceneView& view, SkeletonSlot slot) {
  return view.m_impl->skeletons[static_cast<int>(slot)].highlightedCount();
}
int SceneViewAccess::visibleGoalCount(const SceneView& view) {
  int n = 0;
  for (const auto& goal : view.m_impl->goals) n += goal->GetVisibility() ? 1 : 0;
  return n;
}
int SceneViewAccess::visibleElbowGoalCount(const SceneView& view) {
  int n = 0;
  for (const auto& goal : view.m_impl->elbow_goals) n += goal->GetVisibility() ? 1 : 0;
  return n;
}
double SceneViewAccess::elbowGoalOpacity(const SceneView& view, int side) {
  return view.m_impl->elbow_goals[side]->GetProperty()->GetOpacity();
}
int SceneViewAccess::cameraFrustumCount(const SceneView& view) {
  return view.m_impl->frustum_count;
}
int SceneViewAccess::visibleActorCount(const SceneView& view) {
  return view.m_impl->renderer->VisibleActorCount();
}

}  // namespace reachlab::widgets
