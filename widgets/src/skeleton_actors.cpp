#include "skeleton_actors.h"

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkGlyph3D.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkSphereSource.h>
#include <vtkTubeFilter.h>
#include <vtkUnsignedCharArray.h>

namespace reachlab::widgets {

SkeletonActors::SkeletonActors(Rgb colour, double bone_radius, double joint_radius, double opacity)
    : m_colour(colour) {
  m_points->SetNumberOfPoints(ik::kJointCount);
  for (vtkIdType i = 0; i < static_cast<vtkIdType>(ik::kJointCount); ++i) m_points->SetPoint(i, 0, 0, 0);
  m_colours->SetNumberOfComponents(3);
  for (const Bone& bone : kBones) {
    const vtkIdType ids[2] = {static_cast<vtkIdType>(ik::index(bone.from)),
                              static_cast<vtkIdType>(ik::index(bone.to))};
    m_lines->InsertNextCell(2, ids);
    m_colours->InsertNextTuple3(colour.r, colour.g, colour.b);
  }
  m_data->SetPoints(m_points);
  m_data->SetLines(m_lines);
  m_data->GetCellData()->SetScalars(m_colours);

  m_tubes->SetInputData(m_data);
  m_tubes->SetRadius(bone_radius);
  m_tubes->SetNumberOfSides(12);
  m_tubes->CappingOn();
  m_bone_mapper->SetInputConnection(m_tubes->GetOutputPort());
  m_bone_mapper->SetScalarModeToUseCellData();
  m_bones->SetMapper(m_bone_mapper);
  m_bones->GetProperty()->SetOpacity(opacity);
  m_bones->GetProperty()->SetSpecular(0.3);

  m_sphere->SetRadius(joint_radius);
  m_sphere->SetThetaResolution(16);
  m_sphere->SetPhiResolution(12);
  m_glyphs->SetInputData(m_data);
  m_glyphs->SetSourceConnection(m_sphere->GetOutputPort());
  m_glyphs->ScalingOff();
  m_glyphs->OrientOff();
  m_joint_mapper->SetInputConnection(m_glyphs->GetOutputPort());
  m_joint_mapper->ScalarVisibilityOff();
  m_joints->SetMapper(m_joint_mapper);
  m_joints->GetProperty()->SetColor(0.5 + 0.5 * colour.rf(), 0.5 + 0.5 * colour.gf(),
                                    0.5 + 0.5 * colour.bf());
  m_joints->GetProperty()->SetOpacity(opacity);
  setVisible(false);
}

SkeletonActors::~SkeletonActors() = default;

void SkeletonActors::addTo(vtkRenderer& renderer) {
  renderer.AddActor(m_bones);
  renderer.AddActor(m_joints);
}

void SkeletonActors::removeFrom(vtkRenderer& renderer) {
  renderer.RemoveActor(m_bones);
  renderer.RemoveActor(m_joints);
}

void SkeletonActors::update(const std::array<Eigen::Vector3d, ik::kJointCount>& p_W) {
  for (std::size_t i = 0; i < ik::kJointCount; ++i)
    m_points->SetPoint(static_cast<vtkIdType>(i), p_W[i].x(), p_W[i].y(), p_W[i].z());
  m_points->Modified();
  m_data->Modified();
}

void SkeletonActors::setHighlighted(const std::array<bool, kBoneCount>& highlighted) {
  m_highlighted_count = 0;
  for (std::size_t i = 0; i < kBoneCount; ++i) {
    const Rgb c = highlighted[i] ? colours::kCollision : m_colour;
    m_highlighted_count += highlighted[i] ? 1 : 0;
    m_colours->SetTuple3(static_cast<vtkIdType>(i), c.r, c.g, c.b);
  }
  m_colours->Modified();
  m_data->Modified();
}

void SkeletonActors::setVisible(bool visible) {
  m_visible = visible;
  m_bones->SetVisibility(visible);
  m_joints->SetVisibility(visible);
}

}  // namespace reachlab::widgets
