// The session file layout in code (docs/session-format.md in prose): names of groups and
// datasets, and the column sets that the writer appends to and the reader validates.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "h5_io.h"
#include "reachlab/pipeline/frame/frame_result.h"
#include "reachlab/sessions/session_types.h"

namespace reachlab::sessions::detail {

inline constexpr const char* kFormatTag = "reachlab-session";
inline constexpr const char* kQuaternionOrder = "wxyz";
inline constexpr std::array<const char*, 7> kStageNames = {"source",    "vision", "analytic", "numeric",
                                                           "collision", "reach",  "total"};
// The StageTimings field each kStageNames entry stores (/frames/timings/<name>_us), in that order.
using StageField = double pipeline::StageTimings::*;
inline constexpr std::array<StageField, kStageNames.size()> kStageFields = {
    &pipeline::StageTimings::source_us,    &pipeline::StageTimings::vision_us,
    &pipeline::StageTimings::analytic_us,  &pipeline::StageTimings::numeric_us,
    &pipeline::StageTimings::collision_us, &pipeline::StageTimings::reach_us,
    &pipeline::StageTimings::total_us};
inline constexpr std::array<const char*, 4> kGoalNames = {"head_W", "wrist_left_W", "wrist_right_W", "cog_W"};
// The observed-elbow goals (ik::EffectorGoals::elbow_*), by ik::Side: a position [N,3] and a
// confidence [N] each; absent = NaN position and confidence 0. Additive to format v1: files
// written before the elbow cue have neither and read with the elbow goals absent.
inline constexpr std::array<const char*, 2> kElbowGoalNames = {"elbow_left_W", "elbow_right_W"};
inline constexpr std::array<const char*, 2> kElbowConfidenceNames = {"elbow_left_confidence",
                                                                     "elbow_right_confidence"};
// The foot goals (ik::EffectorGoals::foot_*, the silhouette foot cue), by ik::Side: the ankle
// [N,3] (NaN = absent) and planted [N] (1 planted, 0 lifted, NaN absent). Files written before
// the foot cue have neither and read with the foot goals absent.
inline constexpr std::array<const char*, 2> kFootGoalNames = {"foot_left_W", "foot_right_W"};
inline constexpr std::array<const char*, 2> kFootPlantedNames = {"foot_left_planted", "foot_right_planted"};
// The foot goals' heel lift [N] (radians about the ball, 0 flat; NaN where the goal is absent).
// Files written before the heel lift have none and read with the heels flat.
inline constexpr std::array<const char*, 2> kFootHeelLiftNames = {"foot_left_heel_lift",
                                                                  "foot_right_heel_lift"};
// The measured pelvis (ik::EffectorGoals::pelvis_W, the silhouette hip band) [N,3], NaN where
// absent. Files written before the hip band have none and read with the pelvis goal absent.
inline constexpr const char* kPelvisGoalName = "pelvis_W";

// Appends postures to the datasets of one posture group (frames/postures/analytic,
// analyses/<name>/<track>), created in `group`.
class PostureColumnsWriter {
 public:
  PostureColumnsWriter(H5::Group& group, hsize_t chunk, int deflate);
  void append(const ik::Posture& posture);
  void write();

 private:
  Column m_valid, m_p, m_q, m_com, m_status, m_iterations, m_residual, m_level_count, m_clamped, m_observer,
      m_swivel, m_time;
};

// Every per-frame column of /frames except images. Without postures (a vision reanalysis's
// /analyses/<name>/frames, whose postures are its tracks) the postures group is left out.
class FrameColumnsWriter {
 public:
  FrameColumnsWriter(H5::Group& frames, bool with_truth, hsize_t chunk, int deflate,
                     bool with_postures = true);
  void append(const pipeline::FrameResult& result);
  void write();
  std::size_t rowsBuffered() const { return m_index.rowsBuffered(); }

 private:
  void appendVisionAndContacts(const pipeline::FrameResult& r);
  void appendTruth(const std::optional<pipeline::GroundTruth>& truth);
  Column m_index, m_t, m_loop;
  std::array<Column, kStageNames.size()> m_timings;
  std::array<Column, kGoalNames.size()> m_goals;
  std::array<Column, 2> m_elbow_goals, m_elbow_confidence;               // by ik::Side
  std::array<Column, 2> m_foot_goals, m_foot_planted, m_foot_heel_lift;  // by ik::Side
  Column m_pelvis_goal;
  std::optional<PostureColumnsWriter> m_analytic, m_numeric;
  // Vision (2D detections, tracker states), collision and reach: additive to format v1.
  Column m_vision_valid, m_track_state, m_track_confidence, m_track_p, m_track_px, m_wrist_found, m_wrist_px,
      m_cog_found, m_cog_px;
  std::array<std::array<Column, 4>, 3> m_collision;  // [analytic, numeric, truth] × fields
  Column m_reach_valid, m_reach_tag, m_reach_position, m_reach_achieved, m_reach_residual, m_reach_free;
  bool m_with_truth = false;
  Column m_truth_present, m_truth_p, m_truth_com, m_truth_left_px, m_truth_right_px, m_truth_visible;
};

// Reach samples of <path>/reach ([N, solver, hand]); empty when the group is absent. `path`
// names `frames` in messages (/frames or /analyses/<name>/frames).
std::vector<ik::FrameReach> readReachColumns(const H5::Group& frames, std::size_t rows,
                                             const std::string& path = "/frames");
// Vision's tracks and detections of /frames/vision and the collision checks of /frames/collision
// (session_detail_io.cpp); empty when the group is absent.
std::vector<FrameVision> readVisionColumns(const H5::Group& frames, std::size_t rows);
std::vector<std::array<FrameCollision, 3>> readCollisionColumns(const H5::Group& frames, std::size_t rows);
// The IK goals of <path>/goals (NaN rows are absent goals; the elbow goals absent throughout
// when their datasets are, as in files written before the elbow cue) and the stage times of <path>/timings.
std::vector<ik::EffectorGoals> readGoalColumns(const H5::Group& frames, std::size_t rows,
                                               const std::string& path);
std::vector<pipeline::StageTimings> readTimingColumns(const H5::Group& frames, std::size_t rows,
                                                      const std::string& path);

// Reading. Every function validates rank, shape and type class of what it reads and throws
// FormatError naming the dataset (full path in the file) on a mismatch; `rows` is the
// number of frames expected.
// Format 1 stored the 11 joints before the legs: such postures get their legs placed under the
// rigid lower body they had (ik::placeLegsUnderRigidLowerBody with `skeleton`).
std::vector<ik::Posture> readPostureColumns(const H5::Group& group, const std::string& path, std::size_t rows,
                                            ik::SolverKind solver, const ik::Skeleton& skeleton);
// The joint count of a per-frame joint dataset (its second dimension): ik::kJointCount, or
// ik::kUpperJointCount for one written before the legs. Anything else: ik::kJointCount (the
// shape check that follows names the mismatch).
std::size_t jointColumns(const H5::Group& group, const std::string& name, const std::string& path);
// Number of rows of a per-frame dataset (first dimension); FormatError when not a dataset.
std::size_t rowCount(const H5::Group& group, const std::string& name, const std::string& path);

// `path`/`name`, one slash between them.
std::string join(const std::string& path, const std::string& name);

// Reads a whole [rows, row_dims...] dataset into doubles/int64 (converted by HDF5).
std::vector<double> readDoubles(const H5::Group& group, const std::string& name, const std::string& path,
                                std::size_t rows, const std::vector<hsize_t>& row_dims);
std::vector<std::int64_t> readInts(const H5::Group& group, const std::string& name, const std::string& path,
                                   std::size_t rows, const std::vector<hsize_t>& row_dims);

// String attribute (fixed or variable length); nullopt when absent.
std::optional<std::string> readStringAttribute(const H5::H5Object& object, const std::string& name);
std::optional<std::int64_t> readIntAttribute(const H5::H5Object& object, const std::string& name);
std::optional<double> readDoubleAttribute(const H5::H5Object& object, const std::string& name);

}  // namespace reachlab::sessions::detail
