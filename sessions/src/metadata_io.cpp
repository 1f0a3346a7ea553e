#include "metadata_io.h"

#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "background_io.h"
#include "h5_io.h"
#include "reachlab/pipeline/io/input_file.h"
#include "reachlab/sessions/errors.h"
#include "scene_meshes_io.h"
#include "session_schema.h"

namespace reachlab::sessions::detail {
namespace {

template <int R, int C>
std::vector<double> rowMajor(const cv::Matx<double, R, C>& m) {
  return std::vector<double>(m.val, m.val + R * C);
}

std::vector<double> rowMajor(const cv::Mat& m) {
  cv::Mat d;
  m.convertTo(d, CV_64F);
  d = d.reshape(1, 1);
  return std::vector<double>(d.begin<double>(), d.end<double>());
}

std::vector<double> readFixed(const H5::Group& group, const std::string& name, const std::string& path,
                              const std::vector<hsize_t>& dims) {
  const std::string full = path + "/" + name;
  std::vector<hsize_t> actual;
  H5::DataSet ds = openFloatDataset(group, name, full, actual);
  if (actual != dims) {
    std::string want, got;
    for (hsize_t d : dims) want += (want.empty() ? "" : "x") + std::to_string(d);
    for (hsize_t d : actual) got += (got.empty() ? "" : "x") + std::to_string(d);
    throw FormatError(full + " has shape " + (got.empty() ? "scalar" : got) + ", expected " + want);
  }
  std::size_t n = 1;
  for (hsize_t d : dims) n *= d;
  std::vector<double> out(n);
  ds.read(out.data(), H5::PredType::NATIVE_DOUBLE);
  for (std::size_t i = 0; i < n; ++i)
    if (!std::isfinite(out[i]))
      throw FormatError(full + " holds a non-finite value at element " + std::to_string(i));
  return out;
}

template <int R, int C>
void fill(cv::Matx<double, R, C>& m, const std::vector<double>& v) {
  for (int i = 0; i < R * C; ++i) m.val[i] = v[static_cast<std::size_t>(i)];
}

nlohmann::json parseJson(const std::string& text, const std::string& where) {
  try {
    if (const auto problem = pipeline::jsonNestingProblem(text, 32))
      throw FormatError(where + ": " + *problem);
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(where + " is not valid JSON: " + e.what());
  }
}

// Segment lengths a person has (metres): a recorded skeleton outside them is damaged, and the
// solvers would refuse it later with a less helpful message.
void checkSkeleton(const ik::Skeleton& s, const std::string& where) {
  const auto check = [&](const char* field, double value, double lo, double hi) {
    if (!(value >= lo && value <= hi))
      throw FormatError(where + " json " + std::string(field) + " is " + std::to_string(value) +
                        " m, expected " + std::to_string(lo) + " to " + std::to_string(hi) + " m");
  };
  check("subject_height", s.subject_height, 0.5, 2.7);
  for (int side = 0; side < 2; ++side) {
    check("upper_arm_length", s.upper_arm_length[side], 0.05, 1.0);
    check("forearm_length", s.forearm_length[side], 0.05, 1.0);
    check("thigh_length", s.thigh_length[side], 0.05, 1.0);
    check("shank_length", s.shank_length[side], 0.05, 1.0);
  }
  check("hip_width", s.hip_width, 0.0, 1.0);
  check("shoulder_width", s.shoulder_width, 0.05, 1.0);
  for (const auto& [field, value] :
       {std::pair{"foot_to_back", s.foot_to_back}, std::pair{"back_to_thorax", s.back_to_thorax},
        std::pair{"thorax_to_neck", s.thorax_to_neck}, std::pair{"neck_to_head", s.neck_to_head}})
    check(field, value, 0.0, 2.0);
  for (const Eigen::Vector3d& p : s.rest_W)
    if (!p.allFinite() || p.cwiseAbs().maxCoeff() > 10.0)
      throw FormatError(where + "/rest_W holds a joint that is not a position near the subject");
}

}  // namespace

std::string skeletonToJson(const ik::Skeleton& s) {
  nlohmann::json j;
  j["subject_height"] = s.subject_height;
  j["upper_arm_length"] = {s.upper_arm_length[0], s.upper_arm_length[1]};
  j["forearm_length"] = {s.forearm_length[0], s.forearm_length[1]};
  j["shoulder_width"] = s.shoulder_width;
  j["back_to_thorax"] = s.back_to_thorax;
  j["thorax_to_neck"] = s.thorax_to_neck;
  j["foot_to_back"] = s.foot_to_back;
  j["neck_to_head"] = s.neck_to_head;
  j["thigh_length"] = {s.thigh_length[0], s.thigh_length[1]};
  j["shank_length"] = {s.shank_length[0], s.shank_length[1]};
  j["hip_width"] = s.hip_width;
  return j.dump();
}

void writeMetadata(H5::H5File& file, const SessionMetadata& m, ImageStorage images) {
  H5::Group root = file.openGroup("/");
  writeStringAttribute(root, "reachlab_format", kFormatTag);
  writeIntAttribute(root, "format_version", kSessionFormatVersion);
  writeStringAttribute(root, "created_utc", m.created_utc);
  writeStringAttribute(root, "source", m.source);
  writeDoubleAttribute(root, "frame_rate", m.frame_rate);
  writeStringAttribute(root, "units", "m,rad,s");
  writeStringAttribute(root, "world_frame",
                       "right-handed, z up, x forward (subject toward cameras), y to the subject's left, "
                       "origin on the floor under the virtual foot joint");
  std::string joints;
  for (std::size_t j = 0; j < ik::kJointCount; ++j)
    joints += (j ? "," : "") + std::string(ik::jointName(static_cast<ik::Joint>(j)));
  writeStringAttribute(root, "joints", joints);
  writeStringAttribute(root, "image_storage", imageStorageName(images));

  if (m.calibration) {
    const pipeline::StereoCalibration& c = *m.calibration;
    H5::Group g = detail::createGroup(file, "calibration");
    writeMatrix(g, "M1", {3, 3}, rowMajor(c.M1).data());
    writeMatrix(g, "M2", {3, 3}, rowMajor(c.M2).data());
    const auto d1 = rowMajor(c.D1), d2 = rowMajor(c.D2);
    writeMatrix(g, "D1", {d1.size()}, d1.data());
    writeMatrix(g, "D2", {d2.size()}, d2.data());
    writeMatrix(g, "R", {3, 3}, rowMajor(c.R).data());
    writeMatrix(g, "T", {3}, c.T.val);
    writeMatrix(g, "E", {3, 3}, rowMajor(c.E).data());
    writeMatrix(g, "F", {3, 3}, rowMajor(c.F).data());
    Eigen::Matrix<double, 4, 4, Eigen::RowMajor> X = c.X_WCl.matrix();
    writeMatrix(g, "X_WCl", {4, 4}, X.data());
    const double size[2] = {static_cast<double>(c.image_size.width),
                            static_cast<double>(c.image_size.height)};
    writeMatrix(g, "image_size", {2}, size);
    writeDoubleAttribute(g, "rms_px", c.rms_px);
    writeStringAttribute(g, "conventions",
                         "OpenCV stereo_calib names; camera frames x right, y down, z forward; "
                         "p_Cr = R p_Cl + T; X_WCl = left camera pose in world (4x4 row-major)");
  }
  for (const auto& [name, skeleton] :
       {std::pair{"skeleton", &m.skeleton}, std::pair{"truth_skeleton", &m.truth_skeleton}}) {
    if (!*skeleton) continue;
    H5::Group g = detail::createGroup(file, name);
    writeStringAttribute(g, "json", skeletonToJson(**skeleton));
    std::vector<double> rest;
    for (const auto& p : (*skeleton)->rest_W) rest.insert(rest.end(), {p.x(), p.y(), p.z()});
    writeMatrix(g, "rest_W", {ik::kJointCount, 3}, rest.data());
  }
  if (m.background) writeBackground(file, *m.background);
  H5::Group settings = detail::createGroup(file, "settings");
  for (const auto& [stage, json] : m.settings_json) writeStringAttribute(settings, stage, json);
  H5::Group scene = detail::createGroup(file, "scene");
  writeStringAttribute(scene, "json", m.scene_json.empty() ? "{}" : m.scene_json);
  writeSceneMeshes(scene, m.scene_meshes);
}

namespace {

// /skeleton (or /truth_skeleton): the lengths (attribute json) and the rest posture; a format-1
// file's legs follow the height.
ik::Skeleton readSkeleton(const H5::H5File& file, const std::string& name) {
  H5::Group g = file.openGroup(name);
  const std::string where = "/" + name;
  const auto text = readStringAttribute(g, "json");
  if (!text) throw FormatError("missing attribute " + where + " json");
  const nlohmann::json j = parseJson(*text, where + " json");
  ik::Skeleton s;
  try {
    s.subject_height = j.at("subject_height").get<double>();
    s.upper_arm_length = {j.at("upper_arm_length").at(0).get<double>(),
                          j.at("upper_arm_length").at(1).get<double>()};
    s.forearm_length = {j.at("forearm_length").at(0).get<double>(),
                        j.at("forearm_length").at(1).get<double>()};
    s.shoulder_width = j.at("shoulder_width").get<double>();
    s.back_to_thorax = j.at("back_to_thorax").get<double>();
    s.thorax_to_neck = j.at("thorax_to_neck").get<double>();
    s.foot_to_back = j.at("foot_to_back").get<double>();
    s.neck_to_head = j.at("neck_to_head").get<double>();
    if (j.contains("thigh_length")) {
      s.thigh_length = {j.at("thigh_length").at(0).get<double>(), j.at("thigh_length").at(1).get<double>()};
      s.shank_length = {j.at("shank_length").at(0).get<double>(), j.at("shank_length").at(1).get<double>()};
      s.hip_width = j.at("hip_width").get<double>();
    }
  } catch (const nlohmann::json::exception& e) {
    throw FormatError(where + " json lacks a field: " + e.what());
  }
  // Format 1 (11 joints, no legs in the json): the legs follow the height, as for a skeleton
  // clicked without knees and ankles.
  const bool legs = j.contains("thigh_length");
  const std::size_t joints = legs ? ik::kJointCount : ik::kUpperJointCount;
  const auto rest = readFixed(g, "rest_W", where, {joints, 3});
  for (std::size_t k = 0; k < joints; ++k) s.rest_W[k] = {rest[3 * k], rest[3 * k + 1], rest[3 * k + 2]};
  if (!legs)
    if (const std::string error = ik::addProportionalLegs(s); !error.empty())
      throw FormatError(where + " (format 1, no legs): " + error);
  checkSkeleton(s, where);
  return s;
}

}  // namespace

SessionMetadata readMetadata(const H5::H5File& file) {
  SessionMetadata m;
  H5::Group root = file.openGroup("/");
  m.created_utc = readStringAttribute(root, "created_utc").value_or("");
  m.source = readStringAttribute(root, "source").value_or("");
  m.frame_rate = readDoubleAttribute(root, "frame_rate").value_or(0.0);
  if (!std::isfinite(m.frame_rate) || m.frame_rate < 0)
    throw FormatError("attribute /frame_rate is not a rate");
  if (file.nameExists("calibration")) {
    H5::Group g = file.openGroup("calibration");
    pipeline::StereoCalibration c;
    fill(c.M1, readFixed(g, "M1", "/calibration", {3, 3}));
    fill(c.M2, readFixed(g, "M2", "/calibration", {3, 3}));
    for (auto [mat, name] : {std::pair{&c.D1, "D1"}, std::pair{&c.D2, "D2"}}) {
      const hsize_t n = rowCount(g, name, "/calibration");
      if (n < 4 || n > 14)
        throw FormatError("/calibration/" + std::string(name) + " has " + std::to_string(n) +
                          " coefficients, expected 4..14");
      const auto v = readFixed(g, name, "/calibration", {n});
      *mat = cv::Mat(1, static_cast<int>(n), CV_64F);
      for (hsize_t i = 0; i < n; ++i) mat->at<double>(static_cast<int>(i)) = v[i];
    }
    fill(c.R, readFixed(g, "R", "/calibration", {3, 3}));
    const auto t = readFixed(g, "T", "/calibration", {3});
    c.T = cv::Vec3d(t[0], t[1], t[2]);
    fill(c.E, readFixed(g, "E", "/calibration", {3, 3}));
    fill(c.F, readFixed(g, "F", "/calibration", {3, 3}));
    const auto x = readFixed(g, "X_WCl", "/calibration", {4, 4});
    Eigen::Matrix<double, 4, 4, Eigen::RowMajor> X(x.data());
    c.X_WCl.matrix() = X;
    const auto size = readFixed(g, "image_size", "/calibration", {2});
    if (!(size[0] >= 0 && size[1] >= 0 && size[0] <= pipeline::kMaxImageSide &&
          size[1] <= pipeline::kMaxImageSide))
      throw FormatError("/calibration/image_size is not an image size (at most " +
                        std::to_string(pipeline::kMaxImageSide) + " pixels a side)");
    c.image_size = cv::Size(static_cast<int>(size[0]), static_cast<int>(size[1]));
    c.rms_px = readDoubleAttribute(g, "rms_px").value_or(0.0);
    m.calibration = c;
  }
  if (file.nameExists("skeleton")) m.skeleton = readSkeleton(file, "skeleton");
  if (file.nameExists("truth_skeleton")) m.truth_skeleton = readSkeleton(file, "truth_skeleton");
  m.background = readBackground(
      file, m.calibration ? std::optional<cv::Size>(m.calibration->image_size) : std::optional<cv::Size>());
  if (file.nameExists("settings")) {
    H5::Group g = file.openGroup("settings");
    const int count = g.getNumAttrs();
    for (int i = 0; i < count; ++i) {
      H5::Attribute a = g.openAttribute(static_cast<unsigned>(i));
      const std::string name = a.getName();
      a.close();
      m.settings_json[name] = readStringAttribute(g, name).value_or("");
      parseJson(m.settings_json[name], "/settings " + name);
    }
  }
  if (file.nameExists("scene")) {
    H5::Group g = file.openGroup("scene");
    m.scene_json = readStringAttribute(g, "json").value_or("{}");
    parseJson(m.scene_json, "/scene json");
    m.scene_meshes = readSceneMeshes(g);
  }
  return m;
}

}  // namespace reachlab::sessions::detail
