// Reading and writing StereoCalibration as OpenCV FileStorage files with the key names of
// OpenCV's stereo_calib sample, so the sample's own intrinsics.yml/extrinsics.yml load too.
#include <algorithm>
#include <cmath>
#include <opencv2/calib3d.hpp>
#include <optional>
#include <string_view>

#include "reachlab/pipeline/calibration/stereo_calibration.h"
#include "reachlab/pipeline/io/input_file.h"

namespace reachlab::pipeline {
namespace {

constexpr std::uint64_t kMaxCalibrationBytes = std::uint64_t{1} << 20;  // real files are ~2 KB
constexpr int kMaxCalibrationNesting = 16;                              // real files nest 2 levels

std::string sizeText(const cv::Mat& m) {
  return std::to_string(m.rows) + "x" + std::to_string(m.cols);
}

[[noreturn]] void fail(const std::string& file, const std::string& key, const std::string& what) {
  throw CalibrationError(file + ": key '" + key + "': " + what);
}

bool allFinite(const cv::Mat& m) {
  return cv::checkRange(m);
}

// One matrix key: empty Mat when absent and not required; CV_64F otherwise.
cv::Mat readMatrix(const cv::FileStorage& fs, const std::string& file, const std::string& key,
                   bool required) {
  const cv::FileNode node = fs[key];
  if (node.empty() || node.isNone()) {
    if (required) fail(file, key, "missing (expected an !!opencv-matrix)");
    return {};
  }
  // The matrix's declared size is checked before OpenCV allocates it (found by fuzz_calibration:
  // a declared 10^5 x 10^5 matrix asked for 48 GB). Calibration matrices are at most 4x4.
  constexpr int kMaxMatrixSide = 16;
  if (node.isMap()) {
    const cv::FileNode rows = node["rows"], cols = node["cols"];
    // Not a whole number (e.g. "cols: cols: 4") is refused too: OpenCV reads such a size as an
    // arbitrary int and allocated 48 GB for it (fuzz_calibration, 2026-12-24).
    if (!rows.isInt() || !cols.isInt())
      fail(file, key, "rows and cols must be whole numbers (an !!opencv-matrix)");
    if (static_cast<int>(rows) < 0 || static_cast<int>(rows) > kMaxMatrixSide || static_cast<int>(cols) < 0 ||
        static_cast<int>(cols) > kMaxMatrixSide)
      fail(file, key,
           "declares a matrix larger than " + std::to_string(kMaxMatrixSide) + "x" +
               std::to_string(kMaxMatrixSide) + " (a calibration matrix is at most 4x4)");
  }
  cv::Mat m;
  try {
    node >> m;
  } catch (const cv::Exception& e) {
    fail(file, key, "malformed matrix (" + e.msg + ")");
  }
  if (m.empty()) fail(file, key, "not a matrix (expected an !!opencv-matrix with rows, cols, dt, data)");
  if (m.channels() != 1) fail(file, key, "expected a single-channel matrix");
  cv::Mat out;
  m.convertTo(out, CV_64F);
  if (!allFinite(out)) fail(file, key, "contains a non-finite value");
  return out;
}

cv::Matx33d toMatx33(const cv::Mat& m, const std::string& file, const std::string& key) {
  if (m.rows != 3 || m.cols != 3) fail(file, key, "expected a 3x3 matrix, got " + sizeText(m));
  return cv::Matx33d(m);
}

void checkCameraMatrix(const cv::Matx33d& M, const std::string& file, const std::string& key) {
  if (!(M(0, 0) > 0.0 && M(1, 1) > 0.0) || M(1, 0) != 0.0 || M(2, 0) != 0.0 || M(2, 1) != 0.0 ||
      M(2, 2) != 1.0)
    fail(file, key,
         "not a camera matrix (expected [fx s cx; 0 fy cy; 0 0 1] with fx, fy > 0, finite entries)");
}

cv::Mat checkDistortion(const cv::Mat& D, const std::string& file, const std::string& key) {
  if (D.rows != 1 && D.cols != 1) fail(file, key, "expected a row or column vector, got " + sizeText(D));
  const int n = static_cast<int>(D.total());
  if (n != 4 && n != 5 && n != 8 && n != 12)
    fail(file, key,
         "expected 4, 5, 8 or 12 distortion coefficients (k1 k2 p1 p2 [k3 [k4 k5 k6 [s1..s4]]]), got " +
             std::to_string(n) + (n == 14 ? " (the tilted-sensor model is not supported)" : ""));
  if (!allFinite(D)) fail(file, key, "contains a non-finite value");
  return D.reshape(1, 1).clone();
}

void checkRotation(const cv::Matx33d& R, const std::string& file, const std::string& key) {
  const cv::Matx33d should_be_identity = R.t() * R;
  const double off = cv::norm(should_be_identity - cv::Matx33d::eye(), cv::NORM_INF);
  if (!(off < 1e-6) || !(cv::determinant(R) > 0.0))
    fail(file, key, "not a rotation matrix (R^T R must be I within 1e-6 and det R = +1)");
}

cv::Vec3d toVec3(const cv::Mat& m, const std::string& file, const std::string& key) {
  if (m.total() != 3 || (m.rows != 1 && m.cols != 1))
    fail(file, key, "expected a 3-vector, got " + sizeText(m));
  const cv::Vec3d v(m.at<double>(0), m.at<double>(1), m.at<double>(2));
  if (!(cv::norm(v) > 0.0)) fail(file, key, "zero baseline (the two cameras coincide)");
  return v;
}

Eigen::Isometry3d toIsometry(const cv::Mat& m, const std::string& file, const std::string& key) {
  if (m.rows != 4 || m.cols != 4) fail(file, key, "expected a 4x4 homogeneous transform, got " + sizeText(m));
  if (m.at<double>(3, 0) != 0.0 || m.at<double>(3, 1) != 0.0 || m.at<double>(3, 2) != 0.0 ||
      m.at<double>(3, 3) != 1.0)
    fail(file, key, "last row must be [0 0 0 1]");
  cv::Matx33d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = m.at<double>(r, c);
  checkRotation(R, file, key);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = R(r, c);
    X.translation()(r) = m.at<double>(r, 3);
  }
  return X;
}

// image_width/image_height, as OpenCV's calibration sample writes them. Returns 0x0 when
// both are absent and they are not required.
cv::Size readImageSize(const cv::FileStorage& fs, const std::string& file, bool required) {
  const cv::FileNode w = fs["image_width"], h = fs["image_height"];
  if (w.empty() && h.empty() && !required) return {0, 0};
  for (const auto& [node, key] : {std::pair{w, "image_width"}, std::pair{h, "image_height"}}) {
    if (node.empty() || node.isNone()) fail(file, key, "missing (expected a positive integer, pixels)");
    if (!node.isInt() || static_cast<int>(node) <= 0 || static_cast<int>(node) > kMaxImageSide)
      fail(file, key,
           "expected a positive integer of at most " + std::to_string(kMaxImageSide) + " (pixels)");
  }
  return {static_cast<int>(w), static_cast<int>(h)};
}

// The first line of a YAML text that no OpenCV calibration file has, and why, if any. Such a
// file's lines are blank, a comment, a directive, "---" or "...", "key: value" (the top level's
// keys at column 0), or the numbers of a matrix's flow sequence ("data: [ ..." continued on the
// next lines). OpenCV 4.6's YAML reader never returns on some others (fuzz_calibration,
// 2026-12-24: an indented top level as in "%YAML:1.0\n a: 0\n---\n-", and "---\xfb:2\n:---").
struct YamlLineProblem {
  std::size_t line = 0;  // 1-based
  const char* what = "";
};
// How many '[' of a flow sequence a line opens, less the ']' it closes. A bracket inside quotes
// or after a comment's '#' is text to OpenCV: counted, it let the lines after `a: "["` or
// `a: 1 # [` pass as a matrix's numbers while OpenCV read them as the top level, where "--" and
// "-  7" hang its parser (fuzz_calibration, 2026-12-25).
int flowDepthChange(std::string_view row) {
  int change = 0;
  char quote = 0;
  for (const char ch : row) {
    if (quote != 0) {
      if (ch == quote) quote = 0;
    } else if (ch == '"' || ch == '\'') {
      quote = ch;
    } else if (ch == '#') {
      break;
    } else {
      change += ch == '[' ? 1 : ch == ']' ? -1 : 0;
    }
  }
  return change;
}

std::optional<YamlLineProblem> yamlLineProblem(const std::string& text) {
  const std::size_t first = text.find_first_not_of(" \t\r\n");
  if (first == std::string::npos || text[first] == '<' || text[first] == '{')
    return std::nullopt;  // XML, JSON
  const auto isKeyChar = [](char c) {
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_';
  };
  const auto isDataChar = [&](char c) {
    return isKeyChar(c) || c == '+' || c == '-' || c == '.' || c == ',' || c == ' ' || c == '\t' || c == ']';
  };
  int flow = 0;               // open '[' of a matrix's data
  bool seen_content = false;  // a line past the directives and document markers
  std::size_t line = 1;
  for (std::size_t start = 0; start <= text.size(); ++line) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string_view row(text.data() + start, end - start);
    while (!row.empty() && (row.back() == '\r' || row.back() == ' ' || row.back() == '\t'))
      row.remove_suffix(1);
    const std::size_t c = row.find_first_not_of(" \t");
    bool ok = c == std::string_view::npos || row[c] == '#';
    if (!ok && flow > 0) {
      ok = std::all_of(row.begin(), row.end(), isDataChar);
    } else if (!ok) {
      ok = (c == 0 && row[0] == '%') || row == "---" || row == "...";
      if (!ok && !seen_content && c > 0)
        return YamlLineProblem{
            line, "the top-level keys must start at the beginning of the line (not a calibration file)"};
      seen_content = seen_content || !ok;
      if (!ok && isKeyChar(row[c]) && (row[c] < '0' || row[c] > '9')) {
        std::size_t k = c;
        while (k < row.size() && isKeyChar(row[k])) ++k;
        ok = k < row.size() && row[k] == ':' && (k + 1 == row.size() || row[k + 1] == ' ');
      }
    }
    if (!ok)
      return YamlLineProblem{
          line, "not a line of a calibration file (expected 'key: value', a comment or a matrix's numbers)"};
    if (c != std::string_view::npos && row[c] != '#') flow += flowDepthChange(row);
    if (flow < 0) return YamlLineProblem{line, "a ']' closes no '[' (not a calibration file)"};
    if (end == text.size()) break;
    start = end + 1;
  }
  return std::nullopt;
}

cv::FileStorage openForReading(const std::string& path) {
  // OpenCV's parsers recurse per nesting level and read FIFOs forever: checked first.
  std::string text;
  try {
    text = readInputFile(path, kMaxCalibrationBytes);
  } catch (const std::runtime_error& e) {
    throw CalibrationError(std::string(e.what()) + " (expected a calibration file)");
  }
  if (const auto problem = markupNestingProblem(text, kMaxCalibrationNesting))
    throw CalibrationError(path + ": " + *problem);
  if (const auto problem = yamlLineProblem(text))
    throw CalibrationError(path + ": line " + std::to_string(problem->line) + ": " + problem->what);
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::READ))
      throw CalibrationError(path + ": cannot open the calibration file (missing or unreadable)");
  } catch (const cv::Exception& e) {
    throw CalibrationError(path + ": not a readable OpenCV FileStorage file (" + e.msg + ")");
  } catch (const std::length_error& e) {  // found by fuzz_calibration: OpenCV's YAML parser's own
    throw CalibrationError(path + ": not a readable OpenCV FileStorage file (" + e.what() + ")");
  }
  // Key lookups throw cv::Exception unless the top level is a map (found by the fuzzer: a
  // YAML document that is a list or a scalar). A lookup searches every document of the file, so
  // each must be one (fuzz_calibration in CI, 2026-12-25: a second document that is a list, which
  // passed the line check behind a '[' in a string; that check counts no such '[' now, and this one
  // stays for what still passes it). root(i) past the last document is a node of no file.
  for (int document = 0;; ++document) {
    const cv::FileNode root = fs.root(document);
    if (root.fs == nullptr) break;
    if (!root.isMap())
      throw CalibrationError(path + ": not a calibration file (the top level of document " +
                             std::to_string(document + 1) + " is not a map of keys)");
  }
  return fs;
}

void readIntrinsics(const cv::FileStorage& fs, const std::string& file, StereoCalibration& calib) {
  calib.M1 = toMatx33(readMatrix(fs, file, "M1", true), file, "M1");
  checkCameraMatrix(calib.M1, file, "M1");
  calib.D1 = checkDistortion(readMatrix(fs, file, "D1", true), file, "D1");
  calib.M2 = toMatx33(readMatrix(fs, file, "M2", true), file, "M2");
  checkCameraMatrix(calib.M2, file, "M2");
  calib.D2 = checkDistortion(readMatrix(fs, file, "D2", true), file, "D2");
}

void readExtrinsics(const cv::FileStorage& fs, const std::string& file, StereoCalibration& calib) {
  calib.R = toMatx33(readMatrix(fs, file, "R", true), file, "R");
  checkRotation(calib.R, file, "R");
  calib.T = toVec3(readMatrix(fs, file, "T", true), file, "T");
  const cv::Mat E = readMatrix(fs, file, "E", false);
  const cv::Mat F = readMatrix(fs, file, "F", false);
  if (E.empty() || F.empty()) {
    calib.updateEssentialAndFundamental();
  } else {
    calib.E = toMatx33(E, file, "E");
    calib.F = toMatx33(F, file, "F");
  }
}

// The optional ReachLab keys: rig placement and the calibration's RMS.
void readPlacement(const cv::FileStorage& fs, const std::string& file, StereoCalibration& calib) {
  const cv::Mat X = readMatrix(fs, file, "X_WCl", false);
  calib.X_WCl = X.empty() ? Eigen::Isometry3d::Identity() : toIsometry(X, file, "X_WCl");
  const cv::FileNode rms = fs["rms"];
  if (rms.empty() || rms.isNone()) {
    calib.rms_px = 0.0;
  } else {
    if (!rms.isReal() && !rms.isInt()) fail(file, "rms", "expected a number (pixels)");
    calib.rms_px = static_cast<double>(rms);
    if (!(calib.rms_px >= 0.0) || !std::isfinite(calib.rms_px))
      fail(file, "rms", "expected a finite non-negative number (pixels)");
  }
}

}  // namespace

void saveStereoCalibration(const StereoCalibration& calib, const std::string& path) {
  // The same checks a reader applies, so a file we write always loads.
  const std::string where = path + " (saving)";
  if (calib.image_size.width <= 0 || calib.image_size.height <= 0)
    fail(where, "image_width", "image_size must be set (pixels) before saving");
  checkCameraMatrix(calib.M1, where, "M1");
  checkCameraMatrix(calib.M2, where, "M2");
  const cv::Mat D1 = checkDistortion(calib.D1, where, "D1");
  const cv::Mat D2 = checkDistortion(calib.D2, where, "D2");
  checkRotation(calib.R, where, "R");
  toVec3(cv::Mat(calib.T), where, "T");
  cv::Matx44d X;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) X(r, c) = calib.X_WCl.matrix()(r, c);
  toIsometry(cv::Mat(X), where, "X_WCl");

  cv::Mat R1, R2, P1, P2, Q;
  try {
    cv::stereoRectify(calib.M1, D1, calib.M2, D2, calib.image_size, calib.R, calib.T, R1, R2, P1, P2, Q,
                      cv::CALIB_ZERO_DISPARITY, 1, calib.image_size);
  } catch (const cv::Exception& e) {
    throw CalibrationError(path + ": cannot compute the rectification to save (" + e.msg + ")");
  }
  cv::FileStorage fs;
  try {
    if (!fs.open(path, cv::FileStorage::WRITE))
      throw CalibrationError(path + ": cannot open the calibration file for writing");
    fs.writeComment(
        "ReachLab stereo calibration: OpenCV stereo_calib keys; X_WCl = left camera pose "
        "in the world (metres, z up); rms in pixels");
    fs << "image_width" << calib.image_size.width << "image_height" << calib.image_size.height;
    fs << "M1" << cv::Mat(calib.M1) << "D1" << D1 << "M2" << cv::Mat(calib.M2) << "D2" << D2;
    fs << "R" << cv::Mat(calib.R) << "T" << cv::Mat(calib.T) << "E" << cv::Mat(calib.E) << "F"
       << cv::Mat(calib.F);
    fs << "R1" << R1 << "R2" << R2 << "P1" << P1 << "P2" << P2 << "Q" << Q;
    fs << "X_WCl" << cv::Mat(X) << "rms" << calib.rms_px;
    fs.release();
  } catch (const cv::Exception& e) {
    throw CalibrationError(path + ": cannot write the calibration file (" + e.msg + ")");
  }
}

namespace {

StereoCalibration readOneFile(const std::string& path) {
  const cv::FileStorage fs = openForReading(path);
  StereoCalibration calib;
  if (!fs["M1"].empty() && fs["R"].empty() && fs["T"].empty())
    fail(path, "R",
         "missing: this looks like an intrinsics-only file (OpenCV's intrinsics.yml); load it together "
         "with its extrinsics file");
  if (fs["M1"].empty() && !fs["R"].empty())
    fail(path, "M1",
         "missing: this looks like an extrinsics-only file (OpenCV's extrinsics.yml); load it together "
         "with its intrinsics file");
  calib.image_size = readImageSize(fs, path, true);
  readIntrinsics(fs, path, calib);
  readExtrinsics(fs, path, calib);
  readPlacement(fs, path, calib);
  return calib;
}

StereoCalibration readTwoFiles(const std::string& intrinsics_path, const std::string& extrinsics_path) {
  const cv::FileStorage intrinsics = openForReading(intrinsics_path);
  const cv::FileStorage extrinsics = openForReading(extrinsics_path);
  StereoCalibration calib;
  calib.image_size = readImageSize(intrinsics, intrinsics_path, false);
  if (calib.image_size.area() == 0) calib.image_size = readImageSize(extrinsics, extrinsics_path, false);
  readIntrinsics(intrinsics, intrinsics_path, calib);
  readExtrinsics(extrinsics, extrinsics_path, calib);
  // The placement may live in either file (ours puts it with the extrinsics).
  const bool in_extrinsics = !extrinsics["X_WCl"].empty() || !extrinsics["rms"].empty();
  readPlacement(in_extrinsics ? extrinsics : intrinsics, in_extrinsics ? extrinsics_path : intrinsics_path,
                calib);
  return calib;
}

// What OpenCV still throws while our readers look keys up (an assertion on a shape no check
// above foresaw) reaches the user as a CalibrationError naming the file, not as a crash.
template <typename Read>
StereoCalibration readRefusingOpenCvErrors(const std::string& files, Read read) {
  try {
    return read();
  } catch (const cv::Exception& e) {
    throw CalibrationError(files + ": not a readable calibration (" + e.msg + ")");
  }
}

}  // namespace

StereoCalibration loadStereoCalibration(const std::string& path) {
  return readRefusingOpenCvErrors(path, [&] { return readOneFile(path); });
}

StereoCalibration loadStereoCalibration(const std::string& intrinsics_path,
                                        const std::string& extrinsics_path) {
  return readRefusingOpenCvErrors(intrinsics_path + " with " + extrinsics_path,
                                  [&] { return readTwoFiles(intrinsics_path, extrinsics_path); });
}

}  // namespace reachlab::pipeline
