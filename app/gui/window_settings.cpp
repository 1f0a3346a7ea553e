#include "gui/window_settings.h"

#include <QSettings>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/enum_names.h"
#include "reachlab/ik/pik_solver.h"

namespace reachlab::app {
namespace {

QString text(std::string_view s) {
  return QString::fromUtf8(s.data(), static_cast<int>(s.size()));
}

// By name, as the CLI spells them; an unknown name keeps `fallback`.
template <typename Enum, std::size_t N>
Enum named(const QString& name, const std::array<const char*, N>& names, Enum fallback) {
  return ik::enumNamed<Enum>(name.toStdString(), names).value_or(fallback);
}

widgets::OverlayOptions readOverlay(QSettings& s, widgets::OverlayOptions o) {
  o.vision = s.value("view/overlay_vision", o.vision).toBool();
  o.goals = s.value("view/overlay_goals", o.goals).toBool();
  o.elbow_cue = s.value("view/overlay_elbow_cue", o.elbow_cue).toBool();
  o.analytic_skeleton = s.value("view/overlay_analytic", o.analytic_skeleton).toBool();
  o.numeric_skeleton = s.value("view/overlay_numeric", o.numeric_skeleton).toBool();
  o.truth = s.value("view/overlay_truth", o.truth).toBool();
  return o;
}

widgets::SolverTuning readTuning(QSettings& s, widgets::SolverTuning t) {
  t.pik_steps = s.value("solvers/pik_steps", t.pik_steps).toInt();
  t.pik_damping = s.value("solvers/pik_damping", t.pik_damping).toDouble();
  t.trunk_weight = s.value("solvers/trunk_weight", t.trunk_weight).toDouble();
  t.pik_hierarchy =
      named(s.value("solvers/pik_hierarchy").toString(), ik::kPikHierarchyNames, t.pik_hierarchy);
  t.pik_body = named(s.value("solvers/pik_body").toString(), ik::kBodyLayoutNames, t.pik_body);
  t.trunk_model =
      named(s.value("solvers/analytic_trunk").toString(), ik::kAnalyticTrunkModelNames, t.trunk_model);
  return t;
}

std::optional<widgets::SourceRequest> readSource(QSettings& s) {
  if (!s.contains("source/kind")) return std::nullopt;
  const int kind = s.value("source/kind").toInt();
  if (kind < static_cast<int>(widgets::SourceKind::Synthetic) ||
      kind > static_cast<int>(widgets::SourceKind::Cameras))
    return std::nullopt;
  widgets::SourceRequest r;
  r.kind = static_cast<widgets::SourceKind>(kind);
  r.motion = s.value("source/motion").toString().toStdString();
  r.path_a = s.value("source/path_a").toString().toStdString();
  r.path_b = s.value("source/path_b").toString().toStdString();
  r.camera_a = s.value("source/camera_a", r.camera_a).toInt();
  r.camera_b = s.value("source/camera_b", r.camera_b).toInt();
  r.calibration_path = s.value("source/calibration").toString().toStdString();
  r.real_time = s.value("source/real_time", r.real_time).toBool();
  r.loop = s.value("source/loop", r.loop).toBool();
  return r;
}

void writeSource(QSettings& s, const widgets::SourceRequest& r) {
  s.setValue("source/kind", static_cast<int>(r.kind));
  s.setValue("source/motion", QString::fromStdString(r.motion));
  s.setValue("source/path_a", QString::fromStdString(r.path_a));
  s.setValue("source/path_b", QString::fromStdString(r.path_b));
  s.setValue("source/camera_a", r.camera_a);
  s.setValue("source/camera_b", r.camera_b);
  s.setValue("source/calibration", QString::fromStdString(r.calibration_path));
  s.setValue("source/real_time", r.real_time);
  s.setValue("source/loop", r.loop);
}

}  // namespace

RememberedState readRememberedState(QSettings& s, const widgets::ViewOptions& view,
                                    const widgets::SolverTuning& tuning) {
  RememberedState state;
  state.geometry = s.value("window/geometry").toByteArray();
  state.dock_state = s.value("window/state").toByteArray();
  state.vertical_split = s.value("window/vertical").toByteArray();
  state.stereo_split = s.value("window/stereo").toByteArray();
  state.scene_directory = s.value("scene/directory").toString();
  state.view = view;
  state.view.side_by_side = s.value("view/side_by_side", view.side_by_side).toBool();
  state.view.truth_3d = s.value("view/truth_3d", view.truth_3d).toBool();
  state.view.overlay = readOverlay(s, view.overlay);
  state.tuning = readTuning(s, tuning);
  state.source = readSource(s);
  state.scene = s.value("scene/last").toString();
  state.session = s.value("session/last").toString();
  return state;
}

void writeRememberedState(QSettings& s, const RememberedState& state) {
  s.setValue("window/geometry", state.geometry);
  s.setValue("window/state", state.dock_state);
  s.setValue("window/vertical", state.vertical_split);
  s.setValue("window/stereo", state.stereo_split);
  s.setValue("scene/directory", state.scene_directory);
  const widgets::ViewOptions& v = state.view;
  s.setValue("view/side_by_side", v.side_by_side);
  s.setValue("view/truth_3d", v.truth_3d);
  s.setValue("view/overlay_vision", v.overlay.vision);
  s.setValue("view/overlay_goals", v.overlay.goals);
  s.setValue("view/overlay_elbow_cue", v.overlay.elbow_cue);
  s.setValue("view/overlay_analytic", v.overlay.analytic_skeleton);
  s.setValue("view/overlay_numeric", v.overlay.numeric_skeleton);
  s.setValue("view/overlay_truth", v.overlay.truth);
  const widgets::SolverTuning& t = state.tuning;
  s.setValue("solvers/pik_steps", t.pik_steps);
  s.setValue("solvers/pik_damping", t.pik_damping);
  s.setValue("solvers/trunk_weight", t.trunk_weight);
  s.setValue("solvers/pik_hierarchy", text(ik::hierarchyName(t.pik_hierarchy)));
  s.setValue("solvers/pik_body", text(ik::layoutName(t.pik_body)));
  s.setValue("solvers/analytic_trunk", ik::kAnalyticTrunkModelNames[static_cast<std::size_t>(t.trunk_model)]);
  if (state.source) writeSource(s, *state.source);
  s.setValue("scene/last", state.scene);
  s.setValue("session/last", state.session);
}

}  // namespace reachlab::app
