#include "session_schema.h"

#include <cmath>
#include <limits>

#include "h5_structure.h"
#include "reachlab/ik/legs.h"
#include "reachlab/sessions/errors.h"

namespace reachlab::sessions::detail {
namespace {

constexpr hsize_t kJoints = ik::kJointCount;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

void putVector(double* out, const Eigen::Vector3d& v) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

void putGoal(Column& column, const std::optional<Eigen::Vector3d>& goal) {
  auto* row = static_cast<double*>(column.appendRow());
  if (goal)
    putVector(row, *goal);
  else
    row[0] = row[1] = row[2] = kNaN;
}

void putElbowGoal(Column& position, Column& confidence, const std::optional<ik::ElbowGoal>& goal) {
  putGoal(position, goal ? std::optional<Eigen::Vector3d>(goal->p_W) : std::nullopt);
  *static_cast<double*>(confidence.appendRow()) = goal ? goal->confidence : 0.0;
}

void putFootGoal(Column& ankle, Column& planted, Column& heel_lift, const std::optional<ik::FootGoal>& goal) {
  putGoal(ankle, goal ? std::optional<Eigen::Vector3d>(goal->ankle_W) : std::nullopt);
  const double absent = std::numeric_limits<double>::quiet_NaN();
  *static_cast<double*>(planted.appendRow()) = goal ? (goal->planted ? 1.0 : 0.0) : absent;
  *static_cast<double*>(heel_lift.appendRow()) = goal ? goal->heel_lift : absent;
}

}  // namespace

PostureColumnsWriter::PostureColumnsWriter(H5::Group& group, hsize_t chunk, int deflate)
    : m_valid(group, "valid", Element::U8, {}, chunk, deflate),
      m_p(group, "p_W", Element::F64, {kJoints, 3}, chunk, deflate),
      m_q(group, "R_W", Element::F64, {kJoints, 4}, chunk, deflate),
      m_com(group, "com_W", Element::F64, {3}, chunk, deflate),
      m_status(group, "status", Element::I8, {}, chunk, deflate),
      m_iterations(group, "iterations", Element::I32, {}, chunk, deflate),
      m_residual(group, "level_residual", Element::F64, {ik::kMaxPriorityLevels}, chunk, deflate),
      m_level_count(group, "level_count", Element::I32, {}, chunk, deflate),
      m_clamped(group, "clamped_joints", Element::I32, {}, chunk, deflate),
      m_observer(group, "observer_fired", Element::U8, {2}, chunk, deflate),
      m_swivel(group, "swivel_angle", Element::F64, {2}, chunk, deflate),
      m_time(group, "solve_time_us", Element::F64, {}, chunk, deflate) {
  writeStringAttribute(m_q.dataset(), "order", kQuaternionOrder);
  std::string names;
  for (int s = 0; s <= static_cast<int>(ik::SolveStatus::NotRun); ++s) {
    if (s) names += ",";
    names += std::string(ik::statusName(static_cast<ik::SolveStatus>(s)));
  }
  writeStringAttribute(m_status.dataset(), "values", names);
}

void PostureColumnsWriter::append(const ik::Posture& posture) {
  *static_cast<std::uint8_t*>(m_valid.appendRow()) = posture.valid ? 1 : 0;
  auto* p = static_cast<double*>(m_p.appendRow());
  auto* q = static_cast<double*>(m_q.appendRow());
  for (std::size_t j = 0; j < kJoints; ++j) {
    putVector(p + 3 * j, posture.p_W[j]);
    const Eigen::Quaterniond& r = posture.R_W[j];
    q[4 * j + 0] = r.w();
    q[4 * j + 1] = r.x();
    q[4 * j + 2] = r.y();
    q[4 * j + 3] = r.z();
  }
  putVector(static_cast<double*>(m_com.appendRow()), posture.com_W);
  const ik::SolverStats& s = posture.stats;
  *static_cast<std::int8_t*>(m_status.appendRow()) = static_cast<std::int8_t>(s.status);
  *static_cast<std::int32_t*>(m_iterations.appendRow()) = s.iterations;
  auto* residual = static_cast<double*>(m_residual.appendRow());
  for (int l = 0; l < ik::kMaxPriorityLevels; ++l) residual[l] = s.level_residual[l];
  *static_cast<std::int32_t*>(m_level_count.appendRow()) = s.level_count;
  *static_cast<std::int32_t*>(m_clamped.appendRow()) = s.clamped_joints;
  auto* observer = static_cast<std::uint8_t*>(m_observer.appendRow());
  observer[0] = s.observer_fired[0];
  observer[1] = s.observer_fired[1];
  auto* swivel = static_cast<double*>(m_swivel.appendRow());
  swivel[0] = s.swivel_angle[0];
  swivel[1] = s.swivel_angle[1];
  *static_cast<double*>(m_time.appendRow()) = s.solve_time_us;
}

void PostureColumnsWriter::write() {
  for (Column* c : {&m_valid, &m_p, &m_q, &m_com, &m_status, &m_iterations, &m_residual, &m_level_count,
                    &m_clamped, &m_observer, &m_swivel, &m_time})
    c->write();
}

FrameColumnsWriter::FrameColumnsWriter(H5::Group& frames, bool with_truth, hsize_t chunk, int deflate,
                                       bool with_postures)
    : m_index(frames, "index", Element::I64, {}, chunk, deflate),
      m_t(frames, "t_s", Element::F64, {}, chunk, deflate),
      m_loop(frames, "loop", Element::I32, {}, chunk, deflate),
      m_with_truth(with_truth) {
  H5::Group timings = detail::createGroup(frames, "timings");
  for (std::size_t i = 0; i < kStageNames.size(); ++i)
    m_timings[i] = Column(timings, std::string(kStageNames[i]) + "_us", Element::F64, {}, chunk, deflate);
  H5::Group goals = detail::createGroup(frames, "goals");
  for (std::size_t i = 0; i < kGoalNames.size(); ++i)
    m_goals[i] = Column(goals, kGoalNames[i], Element::F64, {3}, chunk, deflate);
  for (std::size_t s = 0; s < 2; ++s) {
    m_elbow_goals[s] = Column(goals, kElbowGoalNames[s], Element::F64, {3}, chunk, deflate);
    m_elbow_confidence[s] = Column(goals, kElbowConfidenceNames[s], Element::F64, {}, chunk, deflate);
    writeStringAttribute(m_elbow_confidence[s].dataset(), "absent", "0 (and NaN position)");
    m_foot_goals[s] = Column(goals, kFootGoalNames[s], Element::F64, {3}, chunk, deflate);
    m_foot_planted[s] = Column(goals, kFootPlantedNames[s], Element::F64, {}, chunk, deflate);
    writeStringAttribute(m_foot_planted[s].dataset(), "absent", "NaN (and NaN ankle); 1 planted, 0 lifted");
    m_foot_heel_lift[s] = Column(goals, kFootHeelLiftNames[s], Element::F64, {}, chunk, deflate);
    writeStringAttribute(m_foot_heel_lift[s].dataset(), "units",
                         "radians about the ball of the foot, 0 flat");
    writeStringAttribute(m_foot_heel_lift[s].dataset(), "absent", "NaN (and NaN ankle)");
  }
  m_pelvis_goal = Column(goals, kPelvisGoalName, Element::F64, {3}, chunk, deflate);
  if (with_postures) {
    H5::Group postures = detail::createGroup(frames, "postures");
    H5::Group analytic = detail::createGroup(postures, "analytic");
    H5::Group numeric = detail::createGroup(postures, "numeric");
    m_analytic.emplace(analytic, chunk, deflate);
    m_numeric.emplace(numeric, chunk, deflate);
  }
  H5::Group vision = detail::createGroup(frames, "vision");
  m_vision_valid = Column(vision, "valid", Element::U8, {}, chunk, deflate);
  m_track_state = Column(vision, "track_state", Element::I8, {3}, chunk, deflate);
  writeStringAttribute(m_track_state.dataset(), "values", "tracked,occluded,predicted,lost");
  writeStringAttribute(m_track_state.dataset(), "effectors", "head,hand_left,hand_right");
  m_track_confidence = Column(vision, "track_confidence", Element::F64, {3}, chunk, deflate);
  m_track_p = Column(vision, "track_p_W", Element::F64, {3, 3}, chunk, deflate);
  m_track_px = Column(vision, "track_px", Element::F64, {3, 2, 2}, chunk, deflate);
  m_wrist_found = Column(vision, "wrist_found", Element::U8, {2, 2}, chunk, deflate);
  m_wrist_px = Column(vision, "wrist_px", Element::F64, {2, 2, 2}, chunk, deflate);
  m_cog_found = Column(vision, "cog_found", Element::U8, {2}, chunk, deflate);
  m_cog_px = Column(vision, "cog_px", Element::F64, {2, 2}, chunk, deflate);
  H5::Group collision = detail::createGroup(frames, "collision");
  const char* collision_names[3] = {"analytic", "numeric", "truth"};
  for (std::size_t k = 0; k < 3; ++k) {
    H5::Group g = detail::createGroup(collision, collision_names[k]);
    m_collision[k][0] = Column(g, "evaluated", Element::U8, {}, chunk, deflate);
    m_collision[k][1] = Column(g, "contact_count", Element::I32, {}, chunk, deflate);
    m_collision[k][2] = Column(g, "min_distance", Element::F64, {}, chunk, deflate);
    m_collision[k][3] = Column(g, "nearest_obstacle", Element::I32, {}, chunk, deflate);
  }
  H5::Group reach = detail::createGroup(frames, "reach");
  writeStringAttribute(reach, "axes", "frame, solver (analytic, numeric), hand (left, right)");
  m_reach_valid = Column(reach, "valid", Element::U8, {2, 2}, chunk, deflate);
  m_reach_tag = Column(reach, "tag", Element::I8, {2, 2}, chunk, deflate);
  writeStringAttribute(m_reach_tag.dataset(), "values", "reachable,unreachable,collision");
  m_reach_position = Column(reach, "position_W", Element::F64, {2, 2, 3}, chunk, deflate);
  m_reach_achieved = Column(reach, "achieved_W", Element::F64, {2, 2, 3}, chunk, deflate);
  m_reach_residual = Column(reach, "residual", Element::F64, {2, 2}, chunk, deflate);
  m_reach_free = Column(reach, "collision_free", Element::U8, {2, 2}, chunk, deflate);
  if (with_truth) {
    H5::Group truth = detail::createGroup(frames, "truth");
    m_truth_present = Column(truth, "present", Element::U8, {}, chunk, deflate);
    m_truth_p = Column(truth, "p_W", Element::F64, {kJoints, 3}, chunk, deflate);
    m_truth_com = Column(truth, "com_W", Element::F64, {3}, chunk, deflate);
    m_truth_left_px = Column(truth, "left_px", Element::F64, {kJoints, 2}, chunk, deflate);
    m_truth_right_px = Column(truth, "right_px", Element::F64, {kJoints, 2}, chunk, deflate);
    m_truth_visible = Column(truth, "effector_visible", Element::U8, {3, 2}, chunk, deflate);
  }
}

void FrameColumnsWriter::append(const pipeline::FrameResult& r) {
  *static_cast<std::int64_t*>(m_index.appendRow()) = r.index;
  *static_cast<double*>(m_t.appendRow()) = r.t_s;
  *static_cast<std::int32_t*>(m_loop.appendRow()) = r.loop;
  for (std::size_t i = 0; i < kStageNames.size(); ++i)
    *static_cast<double*>(m_timings[i].appendRow()) = r.timings.*kStageFields[i];
  putGoal(m_goals[0], r.goals.head_W);
  putGoal(m_goals[1], r.goals.wrist_left_W);
  putGoal(m_goals[2], r.goals.wrist_right_W);
  putGoal(m_goals[3], r.goals.cog_W);
  putElbowGoal(m_elbow_goals[0], m_elbow_confidence[0], r.goals.elbow_left);
  putElbowGoal(m_elbow_goals[1], m_elbow_confidence[1], r.goals.elbow_right);
  putFootGoal(m_foot_goals[0], m_foot_planted[0], m_foot_heel_lift[0], r.goals.foot_left);
  putFootGoal(m_foot_goals[1], m_foot_planted[1], m_foot_heel_lift[1], r.goals.foot_right);
  putGoal(m_pelvis_goal, r.goals.pelvis_W);
  if (m_analytic) m_analytic->append(r.analytic);
  if (m_numeric) m_numeric->append(r.numeric);
  appendVisionAndContacts(r);
  if (m_with_truth) appendTruth(r.truth);
}

// /frames/vision, /frames/collision and /frames/reach of one frame.
void FrameColumnsWriter::appendVisionAndContacts(const pipeline::FrameResult& r) {
  const pipeline::VisionResult& v = r.vision;
  *static_cast<std::uint8_t*>(m_vision_valid.appendRow()) = v.valid ? 1 : 0;
  auto* state = static_cast<std::int8_t*>(m_track_state.appendRow());
  auto* confidence = static_cast<double*>(m_track_confidence.appendRow());
  auto* p = static_cast<double*>(m_track_p.appendRow());
  auto* px = static_cast<double*>(m_track_px.appendRow());
  for (std::size_t e = 0; e < 3; ++e) {
    state[e] = static_cast<std::int8_t>(v.effectors[e].state);
    confidence[e] = v.effectors[e].confidence;
    putVector(p + 3 * e, v.effectors[e].p_W);
    for (std::size_t view = 0; view < 2; ++view) {
      px[e * 4 + view * 2] = v.effectors[e].px[view].x;
      px[e * 4 + view * 2 + 1] = v.effectors[e].px[view].y;
    }
  }
  auto* wrist_found = static_cast<std::uint8_t*>(m_wrist_found.appendRow());
  auto* wrist_px = static_cast<double*>(m_wrist_px.appendRow());
  auto* cog_found = static_cast<std::uint8_t*>(m_cog_found.appendRow());
  auto* cog_px = static_cast<double*>(m_cog_px.appendRow());
  for (std::size_t view = 0; view < 2; ++view) {
    const pipeline::ViewOverlay& o = v.views[view];
    for (std::size_t side = 0; side < 2; ++side) {
      wrist_found[view * 2 + side] = o.wrist_found[side] ? 1 : 0;
      wrist_px[view * 4 + side * 2] = o.wrist_px[side].x;
      wrist_px[view * 4 + side * 2 + 1] = o.wrist_px[side].y;
    }
    cog_found[view] = o.cog_found ? 1 : 0;
    cog_px[view * 2] = o.cog_px.x;
    cog_px[view * 2 + 1] = o.cog_px.y;
  }
  const ik::CollisionReport* reports[3] = {&r.collision_analytic, &r.collision_numeric, &r.collision_truth};
  for (std::size_t k = 0; k < 3; ++k) {
    *static_cast<std::uint8_t*>(m_collision[k][0].appendRow()) = reports[k]->evaluated ? 1 : 0;
    *static_cast<std::int32_t*>(m_collision[k][1].appendRow()) =
        reports[k]->contact_count + reports[k]->contacts_dropped;
    *static_cast<double*>(m_collision[k][2].appendRow()) = reports[k]->min_distance;
    *static_cast<std::int32_t*>(m_collision[k][3].appendRow()) = reports[k]->nearest_obstacle;
  }
  auto* valid = static_cast<std::uint8_t*>(m_reach_valid.appendRow());
  auto* tag = static_cast<std::int8_t*>(m_reach_tag.appendRow());
  auto* position = static_cast<double*>(m_reach_position.appendRow());
  auto* achieved = static_cast<double*>(m_reach_achieved.appendRow());
  auto* residual = static_cast<double*>(m_reach_residual.appendRow());
  auto* free = static_cast<std::uint8_t*>(m_reach_free.appendRow());
  const std::array<ik::ReachSample, 2>* solvers[2] = {&r.reach.analytic, &r.reach.numeric};
  for (std::size_t sv = 0; sv < 2; ++sv)
    for (std::size_t h = 0; h < 2; ++h) {
      const ik::ReachSample& sample = (*solvers[sv])[h];
      const std::size_t k = sv * 2 + h;
      valid[k] = sample.valid ? 1 : 0;
      tag[k] = static_cast<std::int8_t>(sample.tag);
      putVector(position + 3 * k, sample.position_W);
      putVector(achieved + 3 * k, sample.achieved_W);
      residual[k] = sample.residual;
      free[k] = sample.collision_free ? 1 : 0;
    }
}

// /frames/truth of one frame (NaN rows when the frame has none).
void FrameColumnsWriter::appendTruth(const std::optional<pipeline::GroundTruth>& truth) {
  *static_cast<std::uint8_t*>(m_truth_present.appendRow()) = truth ? 1 : 0;
  auto* p = static_cast<double*>(m_truth_p.appendRow());
  auto* com = static_cast<double*>(m_truth_com.appendRow());
  auto* lpx = static_cast<double*>(m_truth_left_px.appendRow());
  auto* rpx = static_cast<double*>(m_truth_right_px.appendRow());
  auto* vis = static_cast<std::uint8_t*>(m_truth_visible.appendRow());
  if (truth) {
    const pipeline::GroundTruth& g = *truth;
    for (std::size_t j = 0; j < kJoints; ++j) {
      putVector(p + 3 * j, g.p_W[j]);
      lpx[2 * j] = g.left_px[j].x;
      lpx[2 * j + 1] = g.left_px[j].y;
      rpx[2 * j] = g.right_px[j].x;
      rpx[2 * j + 1] = g.right_px[j].y;
    }
    putVector(com, g.com_W);
    for (int e = 0; e < 3; ++e)
      for (int v = 0; v < 2; ++v) vis[2 * e + v] = g.effector_visible[e][v] ? 1 : 0;
  } else {
    for (std::size_t k = 0; k < 3 * kJoints; ++k) p[k] = kNaN;
    for (std::size_t k = 0; k < 2 * kJoints; ++k) lpx[k] = rpx[k] = kNaN;
    com[0] = com[1] = com[2] = kNaN;
  }
}

void FrameColumnsWriter::write() {
  m_index.write();
  m_t.write();
  m_loop.write();
  for (Column& c : m_timings) c.write();
  for (Column& c : m_goals) c.write();
  for (Column& c : m_elbow_goals) c.write();
  for (Column& c : m_elbow_confidence) c.write();
  for (Column& c : m_foot_goals) c.write();
  for (Column& c : m_foot_planted) c.write();
  for (Column& c : m_foot_heel_lift) c.write();
  m_pelvis_goal.write();
  if (m_analytic) m_analytic->write();
  if (m_numeric) m_numeric->write();
  for (Column* c : {&m_vision_valid, &m_track_state, &m_track_confidence, &m_track_p, &m_track_px,
                    &m_wrist_found, &m_wrist_px, &m_cog_found, &m_cog_px, &m_reach_valid, &m_reach_tag,
                    &m_reach_position, &m_reach_achieved, &m_reach_residual, &m_reach_free})
    c->write();
  for (auto& columns : m_collision)
    for (Column& c : columns) c.write();
  if (m_with_truth)
    for (Column* c :
         {&m_truth_present, &m_truth_p, &m_truth_com, &m_truth_left_px, &m_truth_right_px, &m_truth_visible})
      c->write();
}

// ---- reading ---------------------------------------------------------------------------

std::string join(const std::string& path, const std::string& name) {
  return path.empty() || path.back() == '/' ? path + name : path + "/" + name;
}

namespace {

std::string shapeText(const std::vector<hsize_t>& dims) {
  std::string s = "[";
  for (std::size_t i = 0; i < dims.size(); ++i) s += (i ? "," : "") + std::to_string(dims[i]);
  return s + "]";
}

H5::DataSet openDataset(const H5::Group& group, const std::string& name, const std::string& path) {
  const std::string full = join(path, name);
  if (!group.nameExists(name)) throw FormatError("missing dataset " + full);
  if (group.childObjType(name) != H5O_TYPE_DATASET) throw FormatError(full + " is not a dataset");
  return group.openDataSet(name);
}

// Checks [rows, row_dims...] and the type class; returns the dataset.
H5::DataSet openShaped(const H5::Group& group, const std::string& name, const std::string& path,
                       std::size_t rows, const std::vector<hsize_t>& row_dims, bool floating) {
  const std::string full = join(path, name);
  H5::DataSet ds = openDataset(group, name, path);
  const H5T_class_t type_class = ds.getTypeClass();
  if (floating ? (type_class != H5T_FLOAT && type_class != H5T_INTEGER) : type_class != H5T_INTEGER)
    throw FormatError(full + " has the wrong element type (expected " +
                      (floating ? "floating point" : "integer") + ")");
  H5::DataSpace space = ds.getSpace();
  const int rank = space.getSimpleExtentNdims();
  std::vector<hsize_t> expected{rows};
  expected.insert(expected.end(), row_dims.begin(), row_dims.end());
  if (rank != static_cast<int>(expected.size()))
    throw FormatError(full + " has rank " + std::to_string(rank) + ", expected shape " + shapeText(expected));
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  space.getSimpleExtentDims(dims.data());
  for (int i = 1; i < rank; ++i)
    if (dims[static_cast<std::size_t>(i)] != expected[static_cast<std::size_t>(i)])
      throw FormatError(full + " has shape " + shapeText(dims) + ", expected " + shapeText(expected));
  checkClaimedSize(ds, full, rows);  // before the caller allocates for the rows
  if (dims[0] < rows)
    throw FormatError(full + " is truncated: " + std::to_string(dims[0]) + " rows, expected " +
                      std::to_string(rows));
  return ds;
}

template <typename T>
std::vector<T> readRows(H5::DataSet& ds, std::size_t rows, const std::vector<hsize_t>& row_dims,
                        const H5::PredType& mem) {
  std::size_t per_row = 1;
  for (hsize_t d : row_dims) per_row *= d;
  std::vector<T> out(rows * per_row);
  if (rows == 0) return out;
  std::vector<hsize_t> offset(row_dims.size() + 1, 0), count{rows};
  count.insert(count.end(), row_dims.begin(), row_dims.end());
  H5::DataSpace file_space = ds.getSpace();
  file_space.selectHyperslab(H5S_SELECT_SET, count.data(), offset.data());
  H5::DataSpace mem_space(static_cast<int>(count.size()), count.data());
  ds.read(out.data(), mem, mem_space, file_space);
  return out;
}

Eigen::Vector3d vec(const double* v) {
  return {v[0], v[1], v[2]};
}

}  // namespace

std::size_t rowCount(const H5::Group& group, const std::string& name, const std::string& path) {
  H5::DataSet ds = openDataset(group, name, path);
  H5::DataSpace space = ds.getSpace();
  const int rank = space.getSimpleExtentNdims();
  if (rank < 1) throw FormatError(join(path, name) + " is a scalar, expected a per-frame dataset");
  std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
  space.getSimpleExtentDims(dims.data());
  return dims[0];
}

std::vector<double> readDoubles(const H5::Group& group, const std::string& name, const std::string& path,
                                std::size_t rows, const std::vector<hsize_t>& row_dims) {
  H5::DataSet ds = openShaped(group, name, path, rows, row_dims, true);
  return readRows<double>(ds, rows, row_dims, H5::PredType::NATIVE_DOUBLE);
}

std::vector<std::int64_t> readInts(const H5::Group& group, const std::string& name, const std::string& path,
                                   std::size_t rows, const std::vector<hsize_t>& row_dims) {
  H5::DataSet ds = openShaped(group, name, path, rows, row_dims, false);
  return readRows<std::int64_t>(ds, rows, row_dims, H5::PredType::NATIVE_INT64);
}

std::size_t jointColumns(const H5::Group& group, const std::string& name, const std::string& path) {
  H5::DataSpace space = openDataset(group, name, path).getSpace();
  if (space.getSimpleExtentNdims() < 2) return ik::kJointCount;
  std::vector<hsize_t> dims(static_cast<std::size_t>(space.getSimpleExtentNdims()));
  space.getSimpleExtentDims(dims.data());
  return dims[1] == ik::kUpperJointCount ? ik::kUpperJointCount : ik::kJointCount;
}

std::vector<ik::Posture> readPostureColumns(const H5::Group& group, const std::string& path, std::size_t rows,
                                            ik::SolverKind solver, const ik::Skeleton& skeleton) {
  const auto valid = readInts(group, "valid", path, rows, {});
  const std::size_t joints = jointColumns(group, "p_W", path);
  const auto p = readDoubles(group, "p_W", path, rows, {joints, 3});
  const auto q = readDoubles(group, "R_W", path, rows, {joints, 4});
  const auto order = readStringAttribute(group.openDataSet("R_W"), "order");
  if (order && *order != kQuaternionOrder)
    throw FormatError(join(path, "R_W") + " has quaternion order '" + *order + "', expected 'wxyz'");
  const auto com = readDoubles(group, "com_W", path, rows, {3});
  const auto status = readInts(group, "status", path, rows, {});
  const auto iterations = readInts(group, "iterations", path, rows, {});
  const auto residual = readDoubles(group, "level_residual", path, rows, {ik::kMaxPriorityLevels});
  const auto level_count = readInts(group, "level_count", path, rows, {});
  const auto clamped = readInts(group, "clamped_joints", path, rows, {});
  const auto observer = readInts(group, "observer_fired", path, rows, {2});
  const auto swivel = readDoubles(group, "swivel_angle", path, rows, {2});
  const auto time = readDoubles(group, "solve_time_us", path, rows, {});
  std::vector<ik::Posture> out(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    ik::Posture& posture = out[i];
    posture.solver = solver;
    posture.valid = valid[i] != 0;
    for (std::size_t j = 0; j < joints; ++j) {
      posture.p_W[j] = vec(&p[(i * joints + j) * 3]);
      const double* qj = &q[(i * joints + j) * 4];
      posture.R_W[j] = Eigen::Quaterniond(qj[0], qj[1], qj[2], qj[3]);
    }
    if (joints < kJoints)
      ik::placeLegsUnderRigidLowerBody(skeleton, posture.R_W[ik::index(ik::Joint::Foot)].toRotationMatrix(),
                                       posture);
    posture.com_W = vec(&com[i * 3]);
    ik::SolverStats& s = posture.stats;
    if (status[i] < 0 || status[i] > static_cast<std::int64_t>(ik::SolveStatus::NotRun))
      throw FormatError(join(path, "status") + " row " + std::to_string(i) + " holds " +
                        std::to_string(status[i]) + ", not a solve status (0.." +
                        std::to_string(static_cast<int>(ik::SolveStatus::NotRun)) + ")");
    s.status = static_cast<ik::SolveStatus>(status[i]);
    s.iterations = static_cast<int>(iterations[i]);
    for (int l = 0; l < ik::kMaxPriorityLevels; ++l)
      s.level_residual[l] = residual[i * ik::kMaxPriorityLevels + l];
    if (level_count[i] < 0 || level_count[i] > ik::kMaxPriorityLevels)
      throw FormatError(join(path, "level_count") + " row " + std::to_string(i) + " holds " +
                        std::to_string(level_count[i]) + ", expected 0.." +
                        std::to_string(ik::kMaxPriorityLevels));
    s.level_count = static_cast<int>(level_count[i]);
    s.clamped_joints = static_cast<int>(clamped[i]);
    s.observer_fired = {observer[2 * i] != 0, observer[2 * i + 1] != 0};
    s.swivel_angle = {swivel[2 * i], swivel[2 * i + 1]};
    s.solve_time_us = time[i];
  }
  return out;
}

std::vector<pipeline::StageTimings> readTimingColumns(const H5::Group& frames, std::size_t rows,
                                                      const std::string& path) {
  if (!frames.nameExists("timings")) throw FormatError("missing group " + path + "/timings");
  const H5::Group timings = frames.openGroup("timings");
  std::vector<pipeline::StageTimings> out(rows);
  for (std::size_t s = 0; s < kStageNames.size(); ++s) {
    const auto v = readDoubles(timings, std::string(kStageNames[s]) + "_us", path + "/timings", rows, {});
    for (std::size_t i = 0; i < rows; ++i) out[i].*kStageFields[s] = v[i];
  }
  return out;
}

std::vector<ik::FrameReach> readReachColumns(const H5::Group& frames, std::size_t rows,
                                             const std::string& frames_path) {
  std::vector<ik::FrameReach> out;
  if (!frames.nameExists("reach")) return out;
  const H5::Group g = frames.openGroup("reach");
  const std::string path = frames_path + "/reach";
  const auto valid = readInts(g, "valid", path, rows, {2, 2});
  const auto tag = readInts(g, "tag", path, rows, {2, 2});
  const auto position = readDoubles(g, "position_W", path, rows, {2, 2, 3});
  const auto achieved = readDoubles(g, "achieved_W", path, rows, {2, 2, 3});
  const auto residual = readDoubles(g, "residual", path, rows, {2, 2});
  const auto free = readInts(g, "collision_free", path, rows, {2, 2});
  out.resize(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    std::array<ik::ReachSample, 2>* solvers[2] = {&out[i].analytic, &out[i].numeric};
    for (std::size_t sv = 0; sv < 2; ++sv)
      for (std::size_t h = 0; h < 2; ++h) {
        const std::size_t k = i * 4 + sv * 2 + h;
        ik::ReachSample& sample = (*solvers[sv])[h];
        if (tag[k] < 0 || tag[k] >= static_cast<std::int64_t>(ik::kReachTagCount))
          throw FormatError(path + "/tag row " + std::to_string(i) + " holds " + std::to_string(tag[k]) +
                            ", not a reach tag (0..2)");
        sample.valid = valid[k] != 0;
        sample.hand = static_cast<ik::Side>(h);
        sample.solver = static_cast<ik::SolverKind>(sv);
        sample.tag = static_cast<ik::ReachTag>(tag[k]);
        sample.position_W = vec(&position[3 * k]);
        sample.achieved_W = vec(&achieved[3 * k]);
        sample.residual = residual[k];
        sample.collision_free = free[k] != 0;
      }
  }
  return out;
}

std::optional<std::string> readStringAttribute(const H5::H5Object& object, const std::string& name) {
  if (!object.attrExists(name)) return std::nullopt;
  H5::Attribute attribute = object.openAttribute(name);
  if (attribute.getTypeClass() != H5T_STRING) throw FormatError("attribute " + name + " is not a string");
  H5::StrType type = attribute.getStrType();
  if (attribute.getSpace().getSimpleExtentNpoints() != 1)
    throw FormatError("attribute " + name + " is not a single string");
  if (type.isVariableStr()) {
    std::string value;
    attribute.read(type, value);
    return value;
  }
  const std::size_t size = type.getSize();
  if (size > (std::size_t{64} << 20)) throw FormatError("attribute " + name + " is implausibly large");
  std::string value(size, '\0');
  attribute.read(type, value.data());
  const auto end = value.find('\0');
  if (end != std::string::npos) value.resize(end);
  return value;
}

std::optional<std::int64_t> readIntAttribute(const H5::H5Object& object, const std::string& name) {
  if (!object.attrExists(name)) return std::nullopt;
  H5::Attribute attribute = object.openAttribute(name);
  if (attribute.getTypeClass() != H5T_INTEGER || attribute.getSpace().getSimpleExtentNpoints() != 1)
    throw FormatError("attribute " + name + " is not a single integer");
  std::int64_t value = 0;
  attribute.read(H5::PredType::NATIVE_INT64, &value);
  return value;
}

std::optional<double> readDoubleAttribute(const H5::H5Object& object, const std::string& name) {
  if (!object.attrExists(name)) return std::nullopt;
  H5::Attribute attribute = object.openAttribute(name);
  const H5T_class_t type_class = attribute.getTypeClass();
  if ((type_class != H5T_FLOAT && type_class != H5T_INTEGER) ||
      attribute.getSpace().getSimpleExtentNpoints() != 1)
    throw FormatError("attribute " + name + " is not a single number");
  double value = 0;
  attribute.read(H5::PredType::NATIVE_DOUBLE, &value);
  return value;
}

}  // namespace reachlab::sessions::detail
