#include "reachlab/pipeline/performer/bvh.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "reachlab/pipeline/io/input_file.h"

namespace reachlab::pipeline {
namespace {

using V = Eigen::Vector3d;

// Limits checked before anything is allocated or recursed into (a crafted file must not
// exhaust the stack, the memory or the render loop): CMU skeletons have 31 joints 10 deep.
constexpr int kMaxJointDepth = 100;
constexpr std::size_t kMaxJoints = 1000;
constexpr int kMaxFrames = 1'000'000;   // 2.3 h at 120 fps
constexpr double kMaxValue = 1e6;       // |offset|, |channel value| in file units or degrees
constexpr double kMinFrameTime = 1e-4;  // 10 kHz
constexpr double kMaxFrameTime = 1.0;   // 1 fps
constexpr std::uint64_t kMaxBvhBytes = std::uint64_t{1} << 30;

// The file split into lines (LF, CRLF and lone CR all end a line), each split into tokens.
struct Lines {
  std::vector<std::vector<std::string>> tokens;
};

Lines splitLines(std::istream& in) {
  Lines lines;
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::vector<std::string> current;
  std::string token;
  auto flushToken = [&] {
    if (!token.empty()) current.push_back(std::move(token)), token.clear();
  };
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n' || c == '\r') {
      flushToken();
      lines.tokens.push_back(std::move(current));
      current.clear();
      if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
    } else if (c == ' ' || c == '\t' || c == '\f' || c == '\v') {
      flushToken();
    } else {
      token.push_back(c);
    }
  }
  flushToken();
  if (!current.empty()) lines.tokens.push_back(std::move(current));
  return lines;
}

// Token reader over the hierarchy part, with the line number of every token.
class TokenStream {
 public:
  TokenStream(const Lines& lines, const std::string& source) : m_lines(lines), m_source(source) {}
  bool atEnd() {
    skipEmpty();
    return m_line >= m_lines.tokens.size();
  }
  const std::string& peek() {
    skipEmpty();
    if (m_line >= m_lines.tokens.size()) fail("unexpected end of file");
    return m_lines.tokens[m_line][m_token];
  }
  std::string next() {
    std::string t = peek();
    ++m_token;
    return t;
  }
  void expect(const std::string& what) {
    const std::string t = atEnd() ? std::string("end of file") : next();
    if (t != what) fail("expected '" + what + "', got '" + t + "'", m_line + 1);
  }
  double number(const std::string& what) {
    const std::string t = atEnd() ? std::string("end of file") : next();
    char* end = nullptr;
    errno = 0;
    const double v = std::strtod(t.c_str(), &end);
    if (end == t.c_str() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
      fail("expected a number for " + what + ", got '" + t + "'", lineNumber());
    if (std::abs(v) > kMaxValue)
      fail(what + " is " + t + ", beyond the ±1e6 a BVH value can plausibly be", lineNumber());
    return v;
  }
  int lineNumber() const { return static_cast<int>(m_line) + 1; }
  // Line index just after the current token's line (where the motion section starts).
  std::size_t lineIndexAfterCurrent() const { return m_token == 0 ? m_line : m_line + 1; }
  [[noreturn]] void fail(const std::string& message, int line = 0) const {
    throw BvhError(m_source + ":" + std::to_string(line > 0 ? line : lineNumber()) + ": " + message);
  }

 private:
  void skipEmpty() {
    while (m_line < m_lines.tokens.size() && m_token >= m_lines.tokens[m_line].size()) ++m_line, m_token = 0;
  }
  const Lines& m_lines;
  const std::string& m_source;
  std::size_t m_line = 0, m_token = 0;
};

bool channelFromName(const std::string& s, BvhChannel& c) {
  static const std::array<std::pair<const char*, BvhChannel>, 6> names = {
      {{"Xposition", BvhChannel::Xposition},
       {"Yposition", BvhChannel::Yposition},
       {"Zposition", BvhChannel::Zposition},
       {"Xrotation", BvhChannel::Xrotation},
       {"Yrotation", BvhChannel::Yrotation},
       {"Zrotation", BvhChannel::Zrotation}}};
  for (const auto& [name, channel] : names)
    if (s == name) return c = channel, true;
  return false;
}

const char* channelName(BvhChannel c) {
  static const std::array<const char*, 6> names = {"Xposition", "Yposition", "Zposition",
                                                   "Xrotation", "Yrotation", "Zrotation"};
  return names[static_cast<int>(c)];
}

void parseJoint(TokenStream& ts, BvhClip& clip, int parent, bool end_site, int depth) {
  if (depth > kMaxJointDepth) ts.fail("joints nested more than " + std::to_string(kMaxJointDepth) + " deep");
  if (clip.joints.size() >= kMaxJoints) ts.fail("more than " + std::to_string(kMaxJoints) + " joints");
  BvhJoint joint;
  joint.parent = parent;
  joint.end_site = end_site;
  if (end_site) {
    ts.expect("Site");
    joint.name = clip.joints[parent].name + "_End";
  } else {
    if (ts.atEnd()) ts.fail("expected a joint name");
    joint.name = ts.next();
    if (joint.name == "{") ts.fail("expected a joint name before '{'");
  }
  ts.expect("{");
  ts.expect("OFFSET");
  for (int i = 0; i < 3; ++i) joint.offset[i] = ts.number("OFFSET of " + joint.name);
  if (!end_site) {
    ts.expect("CHANNELS");
    const int line = ts.lineNumber();
    const double n = ts.number("the CHANNELS count of " + joint.name);
    if (n != std::floor(n) || n < 0 || n > 6)
      ts.fail("CHANNELS count of " + joint.name + " must be 0 to 6", line);
    for (int i = 0; i < static_cast<int>(n); ++i) {
      const int channel_line = ts.lineNumber();
      const std::string name = ts.next();
      BvhChannel c;
      if (!channelFromName(name, c))
        ts.fail("unknown channel '" + name + "' of " + joint.name +
                    " (expected Xposition Yposition Zposition Xrotation Yrotation Zrotation)",
                channel_line);
      joint.channels.push_back(c);
    }
    joint.first_channel = clip.channel_count;
    clip.channel_count += static_cast<int>(joint.channels.size());
  }
  const int index = static_cast<int>(clip.joints.size());
  clip.joints.push_back(joint);
  for (;;) {
    const std::string t = ts.atEnd() ? std::string("end of file") : ts.peek();
    if (t == "}") {
      ts.next();
      return;
    }
    if (end_site)
      ts.fail("expected '}' closing the End Site of " + clip.joints[parent].name + ", got '" + t + "'");
    if (t == "JOINT") {
      ts.next();
      parseJoint(ts, clip, index, false, depth + 1);
    } else if (t == "End") {
      ts.next();
      parseJoint(ts, clip, index, true, depth + 1);
    } else {
      ts.fail("expected JOINT, End Site or '}' in " + joint.name + ", got '" + t + "'");
    }
  }
}

Eigen::Matrix3d axisRotation(BvhChannel c, double degrees) {
  const double a = degrees * M_PI / 180.0;
  switch (c) {
    case BvhChannel::Xrotation:
      return Eigen::AngleAxisd(a, V::UnitX()).toRotationMatrix();
    case BvhChannel::Yrotation:
      return Eigen::AngleAxisd(a, V::UnitY()).toRotationMatrix();
    default:
      return Eigen::AngleAxisd(a, V::UnitZ()).toRotationMatrix();
  }
}

}  // namespace

int BvhClip::find(const std::string& name) const {
  for (std::size_t i = 0; i < joints.size(); ++i)
    if (joints[i].name == name) return static_cast<int>(i);
  return -1;
}

void BvhClip::positions(int i, std::vector<V>& out) const {
  out.resize(joints.size());
  std::vector<Eigen::Matrix3d> rotation(joints.size());
  const double* values_i = i >= 0 ? frame(i) : nullptr;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const BvhJoint& joint = joints[j];
    V translation = joint.offset;
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    if (values_i) {
      for (std::size_t c = 0; c < joint.channels.size(); ++c) {
        const double v = values_i[joint.first_channel + static_cast<int>(c)];
        const BvhChannel ch = joint.channels[c];
        if (ch == BvhChannel::Xposition)
          translation.x() += v;
        else if (ch == BvhChannel::Yposition)
          translation.y() += v;
        else if (ch == BvhChannel::Zposition)
          translation.z() += v;
        else
          R = R * axisRotation(ch, v);  // channels apply in the order listed
      }
    }
    if (joint.parent < 0) {
      out[j] = translation;
      rotation[j] = R;
    } else {
      out[j] = out[joint.parent] + rotation[joint.parent] * translation;
      rotation[j] = rotation[joint.parent] * R;
    }
  }
}

BvhClip parseBvh(std::istream& in, const std::string& source) {
  const Lines lines = splitLines(in);
  TokenStream ts(lines, source);
  BvhClip clip;
  if (ts.atEnd()) ts.fail("empty file: expected HIERARCHY", 1);
  ts.expect("HIERARCHY");
  ts.expect("ROOT");
  parseJoint(ts, clip, -1, false, 0);
  ts.expect("MOTION");
  ts.expect("Frames:");
  const int frames_line = ts.lineNumber();
  const double frames = ts.number("Frames:");
  if (frames != std::floor(frames) || frames < 1 || frames > kMaxFrames)
    ts.fail("Frames: must be a whole number from 1 to " + std::to_string(kMaxFrames), frames_line);
  ts.expect("Frame");
  ts.expect("Time:");
  const int time_line = ts.lineNumber();
  clip.frame_time = ts.number("Frame Time:");
  if (!(clip.frame_time >= kMinFrameTime && clip.frame_time <= kMaxFrameTime))
    ts.fail("Frame Time: must be from 0.0001 to 1 s (10000 to 1 frames per second)", time_line);
  clip.frame_count = static_cast<int>(frames);
  std::size_t line = ts.lineIndexAfterCurrent();
  // Reserve no more than the file can hold: Frames: may overstate it.
  const std::size_t lines_left = lines.tokens.size() - std::min(line, lines.tokens.size());
  clip.values.reserve(std::min<std::size_t>(clip.frame_count, lines_left) * clip.channel_count);
  int frame = 0;
  for (; line < lines.tokens.size() && frame < clip.frame_count; ++line) {
    const auto& tokens = lines.tokens[line];
    if (tokens.empty()) continue;
    if (static_cast<int>(tokens.size()) != clip.channel_count)
      throw BvhError(source + ":" + std::to_string(line + 1) + ": frame " + std::to_string(frame) + " has " +
                     std::to_string(tokens.size()) + " values, expected " +
                     std::to_string(clip.channel_count) + " (one per channel)");
    for (const std::string& t : tokens) {
      char* end = nullptr;
      const double v = std::strtod(t.c_str(), &end);
      if (end == t.c_str() || *end != '\0' || !std::isfinite(v) || std::abs(v) > kMaxValue)
        throw BvhError(source + ":" + std::to_string(line + 1) + ": frame " + std::to_string(frame) +
                       ": expected a number within ±1e6, got '" + t + "'");
      clip.values.push_back(v);
    }
    ++frame;
  }
  if (frame < clip.frame_count)
    throw BvhError(source + ":" + std::to_string(line + 1) + ": the file ends after " +
                   std::to_string(frame) + " frames but Frames: (line " + std::to_string(frames_line) +
                   ") says " + std::to_string(clip.frame_count));
  for (; line < lines.tokens.size(); ++line)
    if (!lines.tokens[line].empty())
      throw BvhError(source + ":" + std::to_string(line + 1) + ": data after the last of the " +
                     std::to_string(clip.frame_count) + " frames");
  return clip;
}

BvhClip readBvh(const std::string& path) {
  if (const auto problem = inputFileProblem(path, kMaxBvhBytes)) throw BvhError(path + ": " + *problem);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw BvhError(path + ": cannot open the file");
  return parseBvh(in, path);
}

void writeBvh(const BvhClip& clip, std::ostream& out) {
  out << std::setprecision(9);
  out << "HIERARCHY\n";
  std::vector<int> depth(clip.joints.size(), 0);
  auto closeTo = [&](int from_depth, int to_depth) {
    for (int d = from_depth; d >= to_depth; --d) out << std::string(d, '\t') << "}\n";
  };
  int open_depth = -1;
  for (std::size_t j = 0; j < clip.joints.size(); ++j) {
    const BvhJoint& joint = clip.joints[j];
    depth[j] = joint.parent < 0 ? 0 : depth[joint.parent] + 1;
    if (open_depth >= depth[j]) closeTo(open_depth, depth[j]);
    const std::string indent(depth[j], '\t');
    if (joint.end_site)
      out << indent << "End Site\n";
    else
      out << indent << (joint.parent < 0 ? "ROOT " : "JOINT ") << joint.name << '\n';
    out << indent << "{\n"
        << indent << "\tOFFSET " << joint.offset.x() << ' ' << joint.offset.y() << ' ' << joint.offset.z()
        << '\n';
    if (!joint.end_site) {
      out << indent << "\tCHANNELS " << joint.channels.size();
      for (BvhChannel c : joint.channels) out << ' ' << channelName(c);
      out << '\n';
    }
    open_depth = depth[j];
  }
  closeTo(open_depth, 0);
  out << "MOTION\nFrames: " << clip.frame_count << "\nFrame Time: " << clip.frame_time << '\n';
  for (int f = 0; f < clip.frame_count; ++f) {
    const double* v = clip.frame(f);
    for (int c = 0; c < clip.channel_count; ++c) out << (c ? " " : "") << v[c];
    out << '\n';
  }
}

void writeBvh(const BvhClip& clip, const std::string& path) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw BvhError(path + ": cannot write the file");
  writeBvh(clip, out);
  if (!out) throw BvhError(path + ": writing failed");
}

}  // namespace reachlab::pipeline
