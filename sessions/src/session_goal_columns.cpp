// Reading the IK goals of <path>/goals: head, wrists and CoG, the observed elbows and the feet.
#include <cmath>

#include "reachlab/sessions/errors.h"
#include "session_schema.h"

namespace reachlab::sessions::detail {

namespace {

// The foot goals of <goals_path> into `out` (absent when the file predates the foot cue).
void readFootGoals(const H5::Group& goals, const std::string& goals_path, std::size_t rows,
                   std::vector<ik::EffectorGoals>& out) {
  for (std::size_t s = 0; s < 2; ++s) {
    const bool has_p = goals.nameExists(kFootGoalNames[s]);
    const bool has_c = goals.nameExists(kFootPlantedNames[s]);
    if (!has_p && !has_c) continue;  // written before the foot cue: absent
    if (has_p != has_c)
      throw FormatError(goals_path + " has " + (has_p ? kFootGoalNames[s] : kFootPlantedNames[s]) +
                        " without " + (has_p ? kFootPlantedNames[s] : kFootGoalNames[s]));
    const auto p = readDoubles(goals, kFootGoalNames[s], goals_path, rows, {3});
    const auto planted = readDoubles(goals, kFootPlantedNames[s], goals_path, rows, {});
    // Written before the heel lift: the heels flat.
    const std::vector<double> heel_lift =
        goals.nameExists(kFootHeelLiftNames[s])
            ? readDoubles(goals, kFootHeelLiftNames[s], goals_path, rows, {})
            : std::vector<double>(rows, 0.0);
    for (std::size_t i = 0; i < rows; ++i) {
      const Eigen::Vector3d v(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
      if (std::isnan(planted[i]) && v.array().isNaN().all()) continue;  // absent
      if (!v.allFinite() || v.cwiseAbs().maxCoeff() > 1000.0 || !(planted[i] == 0.0 || planted[i] == 1.0))
        throw FormatError(join(goals_path, kFootGoalNames[s]) + " row " + std::to_string(i) +
                          " is not a valid foot goal (ankle " + (v.allFinite() ? "finite" : "not finite") +
                          ", planted " + std::to_string(planted[i]) + ", expected 0 or 1)");
      if (!(heel_lift[i] >= 0.0 && heel_lift[i] <= ik::kMaxHeelLift))
        throw FormatError(join(goals_path, kFootHeelLiftNames[s]) + " row " + std::to_string(i) + " is " +
                          std::to_string(heel_lift[i]) + ", expected radians in [0, " +
                          std::to_string(ik::kMaxHeelLift) + "] for a present foot goal");
      (s == 0 ? out[i].foot_left : out[i].foot_right) =
          ik::FootGoal{v, planted[i] == 1.0, std::nullopt, heel_lift[i]};
    }
  }
}

}  // namespace

std::vector<ik::EffectorGoals> readGoalColumns(const H5::Group& frames, std::size_t rows,
                                               const std::string& path) {
  if (!frames.nameExists("goals")) throw FormatError("missing group " + path + "/goals");
  const H5::Group goals = frames.openGroup("goals");
  std::array<std::vector<double>, kGoalNames.size()> values;
  for (std::size_t k = 0; k < kGoalNames.size(); ++k)
    values[k] = readDoubles(goals, kGoalNames[k], path + "/goals", rows, {3});
  // Row i of a position dataset `name` ([N,3], `v`): absent when NaN in all three.
  const auto position = [&](const std::vector<double>& v, const char* name,
                            std::size_t i) -> std::optional<Eigen::Vector3d> {
    const Eigen::Vector3d p(v[3 * i], v[3 * i + 1], v[3 * i + 2]);
    if (p.array().isNaN().all()) return std::nullopt;  // absent: NaN in all three
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 1000.0)
      throw FormatError(path + "/goals/" + name + " row " + std::to_string(i) +
                        " is not a position (an absent goal is NaN in all three components)");
    return p;
  };
  const auto at = [&](std::size_t k, std::size_t i) { return position(values[k], kGoalNames[k], i); };
  std::vector<ik::EffectorGoals> out(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    out[i].head_W = at(0, i);
    out[i].wrist_left_W = at(1, i);
    out[i].wrist_right_W = at(2, i);
    out[i].cog_W = at(3, i);
  }
  if (goals.nameExists(kPelvisGoalName)) {  // written before the hip band: absent
    const auto p = readDoubles(goals, kPelvisGoalName, path + "/goals", rows, {3});
    for (std::size_t i = 0; i < rows; ++i) out[i].pelvis_W = position(p, kPelvisGoalName, i);
  }
  const std::string goals_path = path + "/goals";
  for (std::size_t s = 0; s < 2; ++s) {
    const bool has_p = goals.nameExists(kElbowGoalNames[s]);
    const bool has_c = goals.nameExists(kElbowConfidenceNames[s]);
    if (!has_p && !has_c) continue;  // written before the elbow cue: absent
    if (has_p != has_c)
      throw FormatError(goals_path + " has " + (has_p ? kElbowGoalNames[s] : kElbowConfidenceNames[s]) +
                        " without " + (has_p ? kElbowConfidenceNames[s] : kElbowGoalNames[s]));
    const auto p = readDoubles(goals, kElbowGoalNames[s], goals_path, rows, {3});
    const auto c = readDoubles(goals, kElbowConfidenceNames[s], goals_path, rows, {});
    for (std::size_t i = 0; i < rows; ++i) {
      const Eigen::Vector3d v(p[3 * i], p[3 * i + 1], p[3 * i + 2]);
      // Absent: confidence 0 or NaN (the writer stores 0 with a NaN position).
      if (!(c[i] > 0.0)) continue;
      if (!v.allFinite() || c[i] > 1.0)
        throw FormatError(join(goals_path, c[i] > 1.0 ? kElbowConfidenceNames[s] : kElbowGoalNames[s]) +
                          " row " + std::to_string(i) + " is not a valid elbow goal (position " +
                          (v.allFinite() ? "finite" : "not finite") + ", confidence " + std::to_string(c[i]) +
                          ", expected (0, 1])");
      (s == 0 ? out[i].elbow_left : out[i].elbow_right) = ik::ElbowGoal{v, c[i]};
    }
  }
  readFootGoals(goals, goals_path, rows, out);
  return out;
}

}  // namespace reachlab::sessions::detail
