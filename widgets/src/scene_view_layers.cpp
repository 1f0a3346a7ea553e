// SceneView's scene layers: obstacles (with the box widget that edits them), product
// targets, the reach cloud and the voxel envelope surface.
#include <vtkActor.h>
#include <vtkBillboardTextActor3D.h>
#include <vtkBoxRepresentation.h>
#include <vtkBoxWidget2.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCubeSource.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkMatrix4x4.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderWindowInteractor.h>
#include <vtkSphereSource.h>
#include <vtkTextProperty.h>
#include <vtkTransform.h>
#include <vtkUnsignedCharArray.h>

#include <algorithm>
#include <cmath>

#include "reachlab/widgets/palette.h"
#include "scene_view_access.h"
#include "scene_view_impl.h"

namespace reachlab::widgets {
namespace {

vtkSmartPointer<vtkMatrix4x4> matrixOf(const Eigen::Isometry3d& X) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, X.matrix()(r, c));
  return m;
}

Eigen::Isometry3d poseOf(const ik::Obstacle& o) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = o.orientation_W.normalized().toRotationMatrix();
  X.translation() = o.position_W;
  return X;
}

vtkSmartPointer<vtkPolyData> meshPolyData(const ik::TriangleMesh& mesh) {
  auto data = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPoints> points;
  for (const auto& v : mesh.vertices) points->InsertNextPoint(v.x(), v.y(), v.z());
  vtkNew<vtkCellArray> triangles;
  for (const auto& t : mesh.triangles) {
    const vtkIdType ids[3] = {t[0], t[1], t[2]};
    triangles->InsertNextCell(3, ids);
  }
  data->SetPoints(points);
  data->SetPolys(triangles);
  return data;
}

void colourObstacle(vtkActor& actor, bool colliding) {
  const Rgb c = colliding ? colours::kCollision : colours::kObstacle;
  actor.GetProperty()->SetColor(c.rf(), c.gf(), c.bf());
  actor.GetProperty()->SetOpacity(colliding ? 0.8 : 0.5);
  actor.GetProperty()->SetEdgeColor(colliding ? 1.0 : 0.75, colliding ? 0.6 : 0.78, colliding ? 0.6 : 0.85);
}

Rgb tagColour(ik::ReachTag tag) {
  switch (tag) {
    case ik::ReachTag::Reachable:
      return colours::kReachable;
    case ik::ReachTag::Unreachable:
      return colours::kUnreachable;
    case ik::ReachTag::Collision:
      return colours::kReachCollision;
  }
  return colours::kUnlabelled;
}

}  // namespace

void SceneView::Impl::buildLayers(vtkRenderer& r) {
  cloud_colours->SetNumberOfComponents(3);
  cloud->SetPoints(cloud_points);
  cloud->SetVerts(cloud_vertices);
  cloud->GetPointData()->SetScalars(cloud_colours);
  auto cloud_mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  cloud_mapper->SetInputData(cloud);
  cloud_actor = vtkSmartPointer<vtkActor>::New();
  cloud_actor->SetMapper(cloud_mapper);
  cloud_actor->GetProperty()->SetPointSize(4.0f);
  cloud_actor->GetProperty()->SetRenderPointsAsSpheres(true);
  r.AddActor(cloud_actor);

  envelope = vtkSmartPointer<vtkPolyData>::New();
  auto envelope_mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  envelope_mapper->SetInputData(envelope);
  envelope_mapper->ScalarVisibilityOff();
  envelope_actor = vtkSmartPointer<vtkActor>::New();
  envelope_actor->SetMapper(envelope_mapper);
  envelope_actor->GetProperty()->SetColor(colours::kReachable.rf(), colours::kReachable.gf(),
                                          colours::kReachable.bf());
  envelope_actor->GetProperty()->SetOpacity(0.22);
  envelope_actor->SetVisibility(false);
  r.AddActor(envelope_actor);
  buildPredictionLayer(r);

  box_representation->SetPlaceFactor(1.0);
  box_representation->HandlesOn();
  box_representation->GetOutlineProperty()->SetColor(1.0, 0.85, 0.3);
  box_widget->SetRepresentation(box_representation);
  box_observer->SetClientData(this);
  box_observer->SetCallback(
      [](vtkObject*, unsigned long, void* client, void*) { static_cast<Impl*>(client)->onBoxWidgetMoved(); });
  box_widget->AddObserver(vtkCommand::InteractionEvent, box_observer);
  box_widget->AddObserver(vtkCommand::EndInteractionEvent, box_observer);
}

void SceneView::Impl::placeBoxWidget() {
  if (edited_obstacle < 0 || edited_obstacle >= static_cast<int>(obstacles.size())) {
    box_widget->Off();
    return;
  }
  const ik::Obstacle& o = obstacles[static_cast<std::size_t>(edited_obstacle)];
  const bool box = o.shape == ik::ObstacleShape::Box;
  double bounds[6] = {-0.5, 0.5, -0.5, 0.5, -0.5, 0.5};
  if (!box && o.mesh && !o.mesh->vertices.empty()) {
    Eigen::Vector3d lo = o.mesh->vertices.front(), hi = lo;
    for (const auto& v : o.mesh->vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
    // Centred on the frame origin, so the widget's transform is the obstacle's pose.
    const Eigen::Vector3d half = lo.cwiseAbs().cwiseMax(hi.cwiseAbs());
    for (int i = 0; i < 3; ++i) {
      bounds[2 * i] = -half[i];
      bounds[2 * i + 1] = half[i];
    }
  }
  box_representation->PlaceWidget(bounds);
  Eigen::Isometry3d X = poseOf(o);
  vtkNew<vtkTransform> t;
  t->SetMatrix(matrixOf(X));
  if (box) t->Scale(o.size.x(), o.size.y(), o.size.z());
  box_representation->SetTransform(t);
  box_widget->SetMoveFacesEnabled(box);
  box_widget->SetScalingEnabled(box);
  box_widget->On();
}

void SceneView::Impl::onBoxWidgetMoved() {
  if (edited_obstacle < 0 || edited_obstacle >= static_cast<int>(obstacles.size())) return;
  vtkNew<vtkTransform> t;
  box_representation->GetTransform(t);
  vtkMatrix4x4* m = t->GetMatrix();
  Eigen::Matrix3d L;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) L(r, c) = m->GetElement(r, c);
  const Eigen::Vector3d scale(L.col(0).norm(), L.col(1).norm(), L.col(2).norm());
  if (scale.minCoeff() < 1e-9) return;
  Eigen::Matrix3d R = L * scale.cwiseInverse().asDiagonal();
  // Re-orthonormalise: the widget's numbers drift a little.
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  R = svd.matrixU() * svd.matrixV().transpose();
  ik::Obstacle& o = obstacles[static_cast<std::size_t>(edited_obstacle)];
  o.position_W = Eigen::Vector3d(m->GetElement(0, 3), m->GetElement(1, 3), m->GetElement(2, 3));
  o.orientation_W = Eigen::Quaterniond(R).normalized();
  if (o.shape == ik::ObstacleShape::Box) o.size = scale;
  vtkActor* actor = obstacle_actors[static_cast<std::size_t>(edited_obstacle)];
  Eigen::Isometry3d X = poseOf(o);
  vtkNew<vtkTransform> pose;
  pose->SetMatrix(matrixOf(X));
  if (o.shape == ik::ObstacleShape::Box) pose->Scale(o.size.x(), o.size.y(), o.size.z());
  actor->SetUserMatrix(pose->GetMatrix());
  emit owner->obstacleEdited(edited_obstacle, o);
}

void SceneView::setObstacles(const std::vector<ik::Obstacle>& obstacles) {
  Impl& d = *m_impl;
  for (auto& actor : d.obstacle_actors) d.renderer->RemoveActor(actor);
  d.obstacle_actors.clear();
  d.obstacles = obstacles;
  d.obstacle_colliding.assign(obstacles.size(), false);
  for (const ik::Obstacle& o : obstacles) {
    vtkSmartPointer<vtkPolyData> data;
    if (o.shape == ik::ObstacleShape::Box) {
      vtkNew<vtkCubeSource> cube;  // unit cube, scaled by the user matrix
      cube->Update();
      data = cube->GetOutput();
    } else {
      data = o.mesh ? meshPolyData(*o.mesh) : vtkSmartPointer<vtkPolyData>::New();
    }
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(data);
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    vtkNew<vtkTransform> pose;
    pose->SetMatrix(matrixOf(poseOf(o)));
    if (o.shape == ik::ObstacleShape::Box) pose->Scale(o.size.x(), o.size.y(), o.size.z());
    actor->SetUserMatrix(pose->GetMatrix());
    actor->GetProperty()->SetEdgeVisibility(o.shape == ik::ObstacleShape::Box);
    actor->GetProperty()->SetLineWidth(1.5f);
    colourObstacle(*actor, false);
    d.renderer->AddActor(actor);
    d.obstacle_actors.push_back(actor);
  }
  if (d.edited_obstacle >= static_cast<int>(obstacles.size())) d.edited_obstacle = -1;
  d.placeBoxWidget();
}

void SceneView::setObstaclesColliding(const std::vector<bool>& colliding) {
  Impl& d = *m_impl;
  for (std::size_t i = 0; i < d.obstacle_actors.size(); ++i) {
    const bool hit = i < colliding.size() && colliding[i];
    if (d.obstacle_colliding[i] == hit) continue;
    d.obstacle_colliding[i] = hit;
    colourObstacle(*d.obstacle_actors[i], hit);
  }
}

void SceneView::setEditedObstacle(int index) {
  m_impl->edited_obstacle = index;
  m_impl->placeBoxWidget();
}

int SceneView::editedObstacle() const {
  return m_impl->edited_obstacle;
}

void SceneViewAccess::simulateWidgetEdit(SceneView& view, const Eigen::Isometry3d& X_WB,
                                         const Eigen::Vector3d& size) {
  SceneView::Impl& d = *view.m_impl;
  if (d.edited_obstacle < 0) return;
  vtkNew<vtkTransform> t;
  t->SetMatrix(matrixOf(X_WB));
  t->Scale(size.x(), size.y(), size.z());
  d.box_representation->SetTransform(t);
  d.onBoxWidgetMoved();
}

void SceneView::setTargets(const std::vector<ik::ProductTarget>& targets) {
  Impl& d = *m_impl;
  for (auto& actor : d.target_actors) d.renderer->RemoveActor(actor);
  for (auto& label : d.target_labels) d.renderer->RemoveActor(label);
  d.target_actors.clear();
  d.target_labels.clear();
  for (const ik::ProductTarget& target : targets) {
    vtkNew<vtkSphereSource> sphere;
    sphere->SetRadius(std::max(target.radius, 0.02));
    sphere->SetThetaResolution(20);
    sphere->SetPhiResolution(14);
    sphere->SetCenter(target.position_W.x(), target.position_W.y(), target.position_W.z());
    sphere->Update();
    auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
    mapper->SetInputData(sphere->GetOutput());
    auto actor = vtkSmartPointer<vtkActor>::New();
    actor->SetMapper(mapper);
    actor->GetProperty()->SetColor(colours::kUnreachable.rf(), colours::kUnreachable.gf(),
                                   colours::kUnreachable.bf());
    actor->GetProperty()->SetOpacity(0.7);
    d.renderer->AddActor(actor);
    d.target_actors.push_back(actor);
    auto label = vtkSmartPointer<vtkBillboardTextActor3D>::New();
    label->SetInput(target.name.c_str());
    label->SetPosition(target.position_W.x(), target.position_W.y(), target.position_W.z() + 0.05);
    label->GetTextProperty()->SetFontSize(12);
    label->GetTextProperty()->SetColor(0.9, 0.9, 0.9);
    d.renderer->AddActor(label);
    d.target_labels.push_back(label);
  }
}

void SceneView::setTargetsReached(const std::vector<bool>& reached) {
  Impl& d = *m_impl;
  for (std::size_t i = 0; i < d.target_actors.size(); ++i) {
    const Rgb c = i < reached.size() && reached[i] ? colours::kReachable : colours::kUnreachable;
    d.target_actors[i]->GetProperty()->SetColor(c.rf(), c.gf(), c.bf());
  }
}

void SceneView::addReachSamples(const std::vector<ik::ReachSample>& samples) {
  Impl& d = *m_impl;
  for (const ik::ReachSample& s : samples) {
    if (!s.valid) continue;
    const vtkIdType id =
        d.cloud_points->InsertNextPoint(s.position_W.x(), s.position_W.y(), s.position_W.z());
    d.cloud_vertices->InsertNextCell(1, &id);
    const Rgb c = tagColour(s.tag);
    d.cloud_colours->InsertNextTuple3(c.r, c.g, c.b);
  }
  d.cloud_points->Modified();
  d.cloud_vertices->Modified();
  d.cloud_colours->Modified();
  d.cloud->Modified();
}

void SceneView::clearReachCloud() {
  Impl& d = *m_impl;
  d.cloud_points->Reset();
  d.cloud_vertices->Reset();
  d.cloud_colours->Reset();
  d.cloud_points->Modified();
  d.cloud->Modified();
  d.envelope->Initialize();
  d.envelope_actor->SetVisibility(false);
}

void SceneView::setReachCloudVisible(bool visible) {
  m_impl->cloud_actor->SetVisibility(visible);
}

void SceneView::setEnvelope(const ik::VoxelEnvelope& envelope, ik::ReachTag tag) {
  Impl& d = *m_impl;
  const std::vector<ik::VoxelEnvelope::Voxel> voxels = envelope.voxels();
  std::array<int, 3> lo{INT32_MAX, INT32_MAX, INT32_MAX}, hi{INT32_MIN, INT32_MIN, INT32_MIN};
  int used = 0;
  for (const auto& v : voxels) {
    if (v.counts[tag] == 0) continue;
    ++used;
    for (int i = 0; i < 3; ++i) {
      lo[i] = std::min(lo[i], v.index[i]);
      hi[i] = std::max(hi[i], v.index[i]);
    }
  }
  if (used == 0) {
    d.envelope->Initialize();
    d.envelope_actor->SetVisibility(false);
    return;
  }
  // Occupancy on the voxel centres with one empty voxel of padding, contoured at 0.5.
  const double h = envelope.voxelSize();
  vtkNew<vtkImageData> grid;
  const int nx = hi[0] - lo[0] + 3, ny = hi[1] - lo[1] + 3, nz = hi[2] - lo[2] + 3;
  grid->SetDimensions(nx, ny, nz);
  grid->SetSpacing(h, h, h);
  grid->SetOrigin((lo[0] - 1 + 0.5) * h, (lo[1] - 1 + 0.5) * h, (lo[2] - 1 + 0.5) * h);
  grid->AllocateScalars(VTK_FLOAT, 1);
  auto* values = static_cast<float*>(grid->GetScalarPointer());
  std::fill(values, values + static_cast<std::size_t>(nx) * ny * nz, 0.0f);
  for (const auto& v : voxels) {
    if (v.counts[tag] == 0) continue;
    const int x = v.index[0] - lo[0] + 1, y = v.index[1] - lo[1] + 1, z = v.index[2] - lo[2] + 1;
    values[(static_cast<std::size_t>(z) * ny + y) * nx + x] = 1.0f;
  }
  grid->Modified();
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(grid);
  contour->SetValue(0, 0.5);
  contour->ComputeNormalsOn();
  contour->Update();
  d.envelope->DeepCopy(contour->GetOutput());
  d.envelope_actor->SetVisibility(d.envelope_enabled);
}

void SceneView::setEnvelopeVisible(bool visible) {
  m_impl->envelope_enabled = visible;
  m_impl->envelope_actor->SetVisibility(visible && m_impl->envelope->GetNumberOfCells() > 0);
}

int SceneViewAccess::obstacleActorCount(const SceneView& view) {
  return static_cast<int>(view.m_impl->obstacle_actors.size());
}
int SceneViewAccess::collidingObstacleCount(const SceneView& view) {
  return static_cast<int>(
      std::count(view.m_impl->obstacle_colliding.begin(), view.m_impl->obstacle_colliding.end(), true));
}
int SceneViewAccess::reachPointCount(const SceneView& view) {
  return static_cast<int>(view.m_impl->cloud_points->GetNumberOfPoints());
}
int SceneViewAccess::envelopeTriangleCount(const SceneView& view) {
  return static_cast<int>(view.m_impl->envelope->GetNumberOfPolys());
}

}  // namespace reachlab::widgets
