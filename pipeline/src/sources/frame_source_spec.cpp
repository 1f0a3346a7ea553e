// The spec-string factory for frame sources and its registry of kinds.
#include "reachlab/pipeline/sources/frame_source_spec.h"

#include <map>
#include <mutex>

#include "sources/camera_pair_source.h"
#include "sources/image_folder_source.h"
#include "sources/video_pair_source.h"

namespace reachlab::pipeline {
namespace {

struct Kind {
  FrameSourceFactory factory;
  std::string usage;
};

// Exactly two non-empty comma-separated parts.
std::pair<std::string, std::string> twoParts(const std::string& kind, const std::string& argument,
                                             const std::string& what) {
  const std::size_t comma = argument.find(',');
  if (comma == std::string::npos || argument.find(',', comma + 1) != std::string::npos)
    throw FrameSourceError(kind + ": expected '" + kind + ":" + what +
                           "' (two parts separated by one comma), got '" + kind + ":" + argument + "'");
  std::pair<std::string, std::string> parts{argument.substr(0, comma), argument.substr(comma + 1)};
  if (parts.first.empty() || parts.second.empty())
    throw FrameSourceError(kind + ": the " + std::string(parts.first.empty() ? "left" : "right") +
                           " part of '" + kind + ":" + argument + "' is empty");
  return parts;
}

int deviceIndex(const std::string& text, const char* side) {
  std::size_t used = 0;
  int index = -1;
  try {
    index = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || index < 0)
    throw FrameSourceError(std::string("camera: ") + side +
                           " device must be a non-negative integer index, got '" + text + "'");
  return index;
}

struct Registry {
  std::mutex mutex;
  std::map<std::string, Kind> kinds;
  Registry() {
    kinds["video"] = {[](const std::string& a) -> std::unique_ptr<FrameSource> {
                        const auto [l, r] = twoParts("video", a, "LEFT,RIGHT");
                        return std::make_unique<VideoPairSource>(l, r);
                      },
                      "LEFT,RIGHT  two video files"};
    kinds["images"] = {[](const std::string& a) -> std::unique_ptr<FrameSource> {
                         const auto [l, r] = twoParts("images", a, "LEFT,RIGHT");
                         return std::make_unique<ImageFolderSource>(l, r);
                       },
                       "LEFT,RIGHT  two image folders or quoted globs, paired by sorted name"};
    kinds["camera"] = {[](const std::string& a) -> std::unique_ptr<FrameSource> {
                         const auto [l, r] = twoParts("camera", a, "I,J");
                         const int li = deviceIndex(l, "left"), ri = deviceIndex(r, "right");
                         if (li == ri)
                           throw FrameSourceError("camera: left and right are the same device " + l);
                         return std::make_unique<CameraPairSource>(li, ri);
                       },
                       "I,J  two capture device indices (/dev/videoI, /dev/videoJ)"};
  }
};

Registry& registry() {
  static Registry instance;
  return instance;
}

std::string knownKinds(const Registry& r) {
  std::string out;
  for (const auto& [name, kind] : r.kinds) out += (out.empty() ? "" : ", ") + name;
  return out;
}

}  // namespace

void registerFrameSourceKind(const std::string& kind, FrameSourceFactory factory, const std::string& usage) {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  r.kinds[kind] = {std::move(factory), usage};
}

std::vector<std::string> frameSourceUsages() {
  Registry& r = registry();
  std::lock_guard<std::mutex> lock(r.mutex);
  std::vector<std::string> out;
  for (const auto& [name, kind] : r.kinds) out.push_back(name + ":" + kind.usage);
  return out;
}

std::unique_ptr<FrameSource> openFrameSource(const std::string& spec) {
  const std::size_t colon = spec.find(':');
  Registry& r = registry();
  FrameSourceFactory factory;
  {
    std::lock_guard<std::mutex> lock(r.mutex);
    if (colon == std::string::npos || colon == 0)
      throw FrameSourceError("source spec '" + spec + "' must be KIND:ARGUMENTS with KIND one of " +
                             knownKinds(r));
    const auto it = r.kinds.find(spec.substr(0, colon));
    if (it == r.kinds.end())
      throw FrameSourceError("unknown source kind '" + spec.substr(0, colon) + "' in '" + spec +
                             "' (known: " + knownKinds(r) + ")");
    factory = it->second.factory;
  }
  return factory(spec.substr(colon + 1));
}

}  // namespace reachlab::pipeline
