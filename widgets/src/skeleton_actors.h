// VTK actors drawing one skeleton (bones as tubes, joints as spheres) in the 3D view; the
// scene adapter for a posture. Updated in place from joint centres every GUI tick.
#pragma once

#include <vtkNew.h>

#include <Eigen/Core>
#include <array>

#include "reachlab/ik/joints.h"
#include "reachlab/widgets/palette.h"
#include "reachlab/widgets/skeleton_bones.h"

class vtkActor;
class vtkCellArray;
class vtkGlyph3D;
class vtkPoints;
class vtkPolyData;
class vtkPolyDataMapper;
class vtkRenderer;
class vtkSphereSource;
class vtkTubeFilter;
class vtkUnsignedCharArray;

namespace reachlab::widgets {

class SkeletonActors {
 public:
  SkeletonActors(Rgb colour, double bone_radius, double joint_radius, double opacity = 1.0);
  ~SkeletonActors();
  void addTo(vtkRenderer& renderer);
  void removeFrom(vtkRenderer& renderer);
  // World frame, metres, ik::Joint order.
  void update(const std::array<Eigen::Vector3d, ik::kJointCount>& p_W);
  // Bones flagged true are drawn in the collision colour.
  void setHighlighted(const std::array<bool, kBoneCount>& highlighted);
  void setVisible(bool visible);
  bool visible() const { return m_visible; }
  int highlightedCount() const { return m_highlighted_count; }

 private:
  Rgb m_colour;
  bool m_visible = false;
  int m_highlighted_count = 0;
  vtkNew<vtkPoints> m_points;
  vtkNew<vtkCellArray> m_lines;
  vtkNew<vtkUnsignedCharArray> m_colours;
  vtkNew<vtkPolyData> m_data;
  vtkNew<vtkTubeFilter> m_tubes;
  vtkNew<vtkPolyDataMapper> m_bone_mapper;
  vtkNew<vtkActor> m_bones;
  vtkNew<vtkSphereSource> m_sphere;
  vtkNew<vtkGlyph3D> m_glyphs;
  vtkNew<vtkPolyDataMapper> m_joint_mapper;
  vtkNew<vtkActor> m_joints;
};

}  // namespace reachlab::widgets
