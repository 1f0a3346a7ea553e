// Reading /frames/vision and /frames/collision (written by FrameColumnsWriter::append): what
// vision tracked and what each body touched, frame by frame.
#include <string>

#include "reachlab/sessions/errors.h"
#include "session_schema.h"

namespace reachlab::sessions::detail {

std::vector<FrameVision> readVisionColumns(const H5::Group& frames, std::size_t rows) {
  std::vector<FrameVision> out;
  if (!frames.nameExists("vision")) return out;
  const H5::Group g = frames.openGroup("vision");
  const std::string path = "/frames/vision";
  const auto valid = readInts(g, "valid", path, rows, {});
  const auto state = readInts(g, "track_state", path, rows, {3});
  const auto confidence = readDoubles(g, "track_confidence", path, rows, {3});
  const auto p = readDoubles(g, "track_p_W", path, rows, {3, 3});
  const auto wrist = readInts(g, "wrist_found", path, rows, {2, 2});
  const auto cog = readInts(g, "cog_found", path, rows, {2});
  out.resize(rows);
  for (std::size_t i = 0; i < rows; ++i) {
    FrameVision& v = out[i];
    v.valid = valid[i] != 0;
    for (std::size_t e = 0; e < 3; ++e) {
      const std::int64_t s = state[3 * i + e];
      if (s < 0 || s > static_cast<std::int64_t>(pipeline::TrackState::Lost))
        throw FormatError(path + "/track_state row " + std::to_string(i) + " holds " + std::to_string(s) +
                          ", not a track state (0..3)");
      v.state[e] = static_cast<pipeline::TrackState>(s);
      v.confidence[e] = confidence[3 * i + e];
      v.p_W[e] = {p[9 * i + 3 * e], p[9 * i + 3 * e + 1], p[9 * i + 3 * e + 2]};
    }
    for (std::size_t view = 0; view < 2; ++view) {
      for (std::size_t side = 0; side < 2; ++side)
        v.wrist_found[view][side] = wrist[4 * i + 2 * view + side] != 0;
      v.cog_found[view] = cog[2 * i + view] != 0;
    }
  }
  return out;
}

std::vector<std::array<FrameCollision, 3>> readCollisionColumns(const H5::Group& frames, std::size_t rows) {
  std::vector<std::array<FrameCollision, 3>> out;
  if (!frames.nameExists("collision")) return out;
  const H5::Group g = frames.openGroup("collision");
  out.resize(rows);
  const char* bodies[3] = {"analytic", "numeric", "truth"};
  for (std::size_t k = 0; k < 3; ++k) {
    const std::string path = std::string("/frames/collision/") + bodies[k];
    if (!g.nameExists(bodies[k])) throw FormatError("missing group " + path);
    const H5::Group b = g.openGroup(bodies[k]);
    const auto evaluated = readInts(b, "evaluated", path, rows, {});
    const auto contacts = readInts(b, "contact_count", path, rows, {});
    const auto distance = readDoubles(b, "min_distance", path, rows, {});
    const auto nearest = readInts(b, "nearest_obstacle", path, rows, {});
    for (std::size_t i = 0; i < rows; ++i) {
      FrameCollision& c = out[i][k];
      c.evaluated = evaluated[i] != 0;
      c.contact_count = static_cast<int>(contacts[i]);
      c.min_distance = distance[i];
      c.nearest_obstacle = static_cast<int>(nearest[i]);
    }
  }
  return out;
}

}  // namespace reachlab::sessions::detail
