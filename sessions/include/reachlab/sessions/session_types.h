// Plain values a session file holds, shared by the writer, the reader, reanalysis, reports
// and exports: the session-wide metadata and the per-frame columns as loaded into memory.
#pragma once

#include <array>
#include <cstdint>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "reachlab/ik/goals.h"
#include "reachlab/ik/posture.h"
#include "reachlab/ik/scene.h"
#include "reachlab/ik/skeleton.h"
#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/frame/frame_result.h"
#include "reachlab/pipeline/vision/scene_background.h"

namespace reachlab::sessions {

// The format version this build writes and the newest it reads (docs/session-format.md).
inline constexpr int kSessionFormatVersion = 2;

// How raw stereo frames are stored, the user's choice per recording.
enum class ImageStorage : int {
  None = 0,  // no images (smallest; IK-only reanalysis still possible)
  Raw = 1,   // [N,H,W,3] uint8, one frame per chunk, deflate (level 0: uncompressed)
  Jpeg = 2,  // encoded bytes per frame, flat uint8 dataset + per-frame offset/size
  Png = 3,   // as Jpeg, lossless
};
std::string imageStorageName(ImageStorage storage);
// Parses "none", "raw", "jpeg", "png"; throws std::invalid_argument naming the value.
ImageStorage parseImageStorage(const std::string& name);

// A mesh obstacle's triangles as recorded: the session keeps its own copy, so reanalysis and
// playback do not depend on the mesh file still being where the scene said.
struct StoredMesh {
  std::string file;          // as the scene names it (obstacles[i].file)
  double scale = 1.0;        // the obstacle's scale; `mesh` is already scaled (metres)
  std::string source_path;   // where it was loaded from when recorded (absolute when known)
  std::string content_hash;  // "fnv1a64:<16 hex>" of the vertices and triangles, checked on read
  std::shared_ptr<const ik::TriangleMesh> mesh;
};
// "fnv1a64:<16 hex digits>" over the mesh's vertex coordinates and triangle indices.
std::string meshContentHash(const ik::TriangleMesh& mesh);

// Session-wide values, written once when recording starts.
struct SessionMetadata {
  std::string created_utc;  // ISO-8601; the writer fills it when empty
  std::string source;       // FrameSource::describe() of the recorded source
  double frame_rate = 0.0;  // nominal, frames per second (0: unknown)
  std::optional<pipeline::StereoCalibration> calibration;
  std::optional<ik::Skeleton> skeleton;
  // The skeleton of the body the frames' truth belongs to (a synthetic performer's own,
  // FrameSource::truthSkeleton): the collision check of the true body takes its segment sizes,
  // live and in a reanalysis alike. Absent for real sources and older files.
  std::optional<ik::Skeleton> truth_skeleton;
  std::string scene_json;                            // obstacles etc. as JSON text ("" when none)
  std::vector<StoredMesh> scene_meshes;              // the scene's meshes (/scene/meshes)
  std::map<std::string, std::string> settings_json;  // stage name → that stage's settings JSON
  // The empty scene the EmptyScene segmentation used (as learned; /background), when it did.
  std::optional<pipeline::StereoBackground> background;
};

// Sets `metadata`'s scene: its JSON (as a scene file holds it) and a copy of every mesh.
void setScene(SessionMetadata& metadata, const ik::Scene& scene);

// How the recording ended, from /recording in the file.
struct RecordingStatus {
  std::int64_t frames_received = 0;  // frames the pipeline handed to the writer
  std::int64_t frames_written = 0;   // frames in the file when the counters were last flushed
  std::int64_t frames_dropped = 0;   // frames lost entirely (queue full or after a stop)
  std::int64_t images_dropped = 0;   // frames kept without their images (disk too slow)
  bool closed_cleanly = false;       // false: the process died or the writer failed
  std::string state;                 // "recording", "closed" or "failed: <reason>"
};

// The per-frame data of a recording (or an analysis) as columns of equal length.
// What vision reported in one frame (/frames/vision): the effectors' tracks (head, left hand,
// right hand) and each view's wrist and CoG detections.
struct FrameVision {
  bool valid = false;
  std::array<pipeline::TrackState, 3> state{pipeline::TrackState::Lost, pipeline::TrackState::Lost,
                                            pipeline::TrackState::Lost};
  std::array<double, 3> confidence{};
  std::array<Eigen::Vector3d, 3> p_W{};
  std::array<std::array<bool, 2>, 2> wrist_found{};  // [view][side]
  std::array<bool, 2> cog_found{};                   // [view]
};

// One body's collision check in one frame (/frames/collision/<analytic|numeric|truth>).
struct FrameCollision {
  bool evaluated = false;
  int contact_count = 0;  // including the contacts not listed
  double min_distance = std::numeric_limits<double>::infinity();
  int nearest_obstacle = -1;
};

struct FrameColumns {
  std::vector<std::int64_t> index;
  std::vector<double> t_s;
  std::vector<ik::EffectorGoals> goals;
  std::vector<ik::Posture> analytic;  // valid == false where the solver did not run
  std::vector<ik::Posture> numeric;
  std::vector<std::optional<pipeline::GroundTruth>> truth;  // empty when the source had none
  std::vector<pipeline::StageTimings> timings;
  std::vector<ik::FrameReach> reach;  // empty when the recording has no /frames/reach
  std::vector<FrameVision> vision;    // empty when the recording has no /frames/vision
  // [analytic, numeric, truth] per frame; empty when the recording has no /frames/collision.
  std::vector<std::array<FrameCollision, 3>> collision;
  std::size_t size() const { return index.size(); }
};

// One named posture sequence inside an analysis: "analytic", "pik_5", ...
struct AnalysisTrack {
  std::string name;
  ik::SolverKind solver = ik::SolverKind::Analytic;
  int pik_steps = 0;  // numeric solver's step budget (0 for analytic)
  std::vector<ik::Posture> postures;
};

// What a vision reanalysis recomputed besides postures (/analyses/<name>/frames), rows aligned
// with /frames.
struct AnalysisFrames {
  std::vector<ik::EffectorGoals> goals;
  std::vector<pipeline::StageTimings> timings;
  std::vector<ik::FrameReach> reach;  // empty when the reanalysis had no scene
};

// A reanalysis stored under /analyses/<name>: settings used and one or more tracks over the
// same frames as the recording; `frames` when vision was rerun (the tracks then follow its goals).
struct Analysis {
  std::string name;
  std::string created_utc;
  std::string settings_json;
  std::vector<AnalysisTrack> tracks;
  std::optional<AnalysisFrames> frames;
};

}  // namespace reachlab::sessions
