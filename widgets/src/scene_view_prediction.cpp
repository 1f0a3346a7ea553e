// SceneView's predicted reach envelope: the grid's reachable points as a surface (the
// occupancy contoured half way between reachable and not) or as cubes coloured by the RULA
// action level of the reaching posture.
#include <vtkCubeSource.h>
#include <vtkFlyingEdges3D.h>
#include <vtkGlyph3D.h>
#include <vtkImageData.h>
#include <vtkPointData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>

#include <algorithm>

#include "reachlab/ik/rula.h"
#include "reachlab/widgets/palette.h"
#include "scene_view_access.h"
#include "scene_view_impl.h"

namespace reachlab::widgets {
namespace {

vtkSmartPointer<vtkActor> actorOf(vtkPolyData* data, bool scalars) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(data);
  if (scalars) {
    mapper->SetColorModeToDirectScalars();
    mapper->ScalarVisibilityOn();
  } else {
    mapper->ScalarVisibilityOff();
  }
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->SetVisibility(false);
  return actor;
}

// Occupancy of the reachable cells on the grid's own lattice, padded by one empty layer so the
// contour closes at the grid's faces.
vtkSmartPointer<vtkPolyData> surfaceOf(const ik::ReachGridResult& r) {
  const auto& n = r.grid.counts;
  Eigen::Vector3d spacing;
  for (int a = 0; a < 3; ++a) spacing[a] = n[a] > 1 ? (r.grid.max_W[a] - r.grid.min_W[a]) / (n[a] - 1) : 0.05;
  vtkNew<vtkImageData> image;
  image->SetDimensions(n[0] + 2, n[1] + 2, n[2] + 2);
  image->SetSpacing(spacing.x(), spacing.y(), spacing.z());
  const Eigen::Vector3d origin = r.grid.min_W - spacing;
  image->SetOrigin(origin.x(), origin.y(), origin.z());
  image->AllocateScalars(VTK_FLOAT, 1);
  auto* values = static_cast<float*>(image->GetScalarPointer());
  std::fill(values, values + static_cast<std::size_t>(n[0] + 2) * (n[1] + 2) * (n[2] + 2), 0.0f);
  for (int k = 0; k < n[2]; ++k)
    for (int j = 0; j < n[1]; ++j)
      for (int i = 0; i < n[0]; ++i)
        if (r.cells[static_cast<std::size_t>((k * n[1] + j) * n[0] + i)].reachable)
          values[(static_cast<std::size_t>(k + 1) * (n[1] + 2) + (j + 1)) * (n[0] + 2) + (i + 1)] = 1.0f;
  image->Modified();
  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 0.5);
  contour->ComputeNormalsOn();
  contour->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(contour->GetOutput());
  return out;
}

vtkSmartPointer<vtkPolyData> cubesOf(const ik::ReachGridResult& r) {
  vtkNew<vtkPoints> points;
  vtkNew<vtkUnsignedCharArray> colours;
  colours->SetNumberOfComponents(3);
  colours->SetName("action_level");
  for (const ik::ReachGridCell& c : r.cells) {
    if (!c.reachable || c.rula_grand < 1) continue;
    points->InsertNextPoint(c.point_W.x(), c.point_W.y(), c.point_W.z());
    const Rgb rgb = colours::kActionLevel[ik::rulaActionLevel(c.rula_grand) - 1];
    colours->InsertNextTuple3(rgb.r, rgb.g, rgb.b);
  }
  vtkNew<vtkPolyData> centres;
  centres->SetPoints(points);
  centres->GetPointData()->SetScalars(colours);
  double side = 1.0;
  for (int a = 0; a < 3; ++a)
    if (r.grid.counts[a] > 1)
      side = std::min(side, (r.grid.max_W[a] - r.grid.min_W[a]) / (r.grid.counts[a] - 1));
  vtkNew<vtkCubeSource> cube;
  // Gaps between the cubes let the body inside show through.
  cube->SetXLength(0.55 * side);
  cube->SetYLength(0.55 * side);
  cube->SetZLength(0.55 * side);
  vtkNew<vtkGlyph3D> glyphs;
  glyphs->SetInputData(centres);
  glyphs->SetSourceConnection(cube->GetOutputPort());
  glyphs->ScalingOff();
  glyphs->OrientOff();
  glyphs->SetColorModeToColorByScalar();
  glyphs->Update();
  auto out = vtkSmartPointer<vtkPolyData>::New();
  out->DeepCopy(glyphs->GetOutput());
  return out;
}

}  // namespace

void SceneView::Impl::buildPredictionLayer(vtkRenderer& r) {
  predicted_surface = vtkSmartPointer<vtkPolyData>::New();
  predicted_cubes = vtkSmartPointer<vtkPolyData>::New();
  predicted_surface_actor = actorOf(predicted_surface, false);
  const Rgb c = colours::kPredicted;
  predicted_surface_actor->GetProperty()->SetColor(c.rf(), c.gf(), c.bf());
  predicted_surface_actor->GetProperty()->SetOpacity(0.16);
  predicted_cubes_actor = actorOf(predicted_cubes, true);
  predicted_cubes_actor->GetProperty()->SetOpacity(0.35);
  r.AddActor(predicted_surface_actor);
  r.AddActor(predicted_cubes_actor);
}

void SceneView::Impl::showPrediction() {
  const bool surface = predicted_style == EnvelopeStyle::Surface;
  predicted_surface_actor->SetVisibility(predicted_enabled && surface &&
                                         predicted_surface->GetNumberOfPolys() > 0);
  predicted_cubes_actor->SetVisibility(predicted_enabled && !surface &&
                                       predicted_cubes->GetNumberOfPolys() > 0);
}

void SceneView::setPredictedEnvelope(const ik::ReachGridResult& grid) {
  Impl& d = *m_impl;
  if (grid.cells.size() != grid.grid.size() || grid.reachable_count == 0) {
    clearPredictedEnvelope();
    return;
  }
  // The mappers keep their inputs: copy the new geometry into them.
  d.predicted_surface->DeepCopy(surfaceOf(grid));
  d.predicted_cubes->DeepCopy(cubesOf(grid));
  d.showPrediction();
}

void SceneView::clearPredictedEnvelope() {
  Impl& d = *m_impl;
  d.predicted_surface->Initialize();
  d.predicted_cubes->Initialize();
  d.showPrediction();
}

void SceneView::setPredictedEnvelopeStyle(EnvelopeStyle style) {
  m_impl->predicted_style = style;
  m_impl->showPrediction();
}

void SceneView::setPredictedEnvelopeVisible(bool visible) {
  m_impl->predicted_enabled = visible;
  m_impl->showPrediction();
}

EnvelopeStyle SceneView::predictedEnvelopeStyle() const {
  return m_impl->predicted_style;
}

int SceneViewAccess::predictedCubeCount(const SceneView& view) {
  // A cube glyph has 6 faces.
  return view.m_impl->predicted_cubes_actor->GetVisibility()
             ? static_cast<int>(view.m_impl->predicted_cubes->GetNumberOfPolys() / 6)
             : 0;
}

int SceneViewAccess::predictedSurfaceTriangleCount(const SceneView& view) {
  return view.m_impl->predicted_surface_actor->GetVisibility()
             ? static_cast<int>(view.m_impl->predicted_surface->GetNumberOfPolys())
             : 0;
}

}  // namespace reachlab::widgets
