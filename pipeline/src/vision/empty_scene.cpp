#include "reachlab/pipeline/vision/empty_scene.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "sources/image_folder_source.h"

namespace reachlab::pipeline {

EmptySceneSpec parseEmptySceneSpec(const std::string& text) {
  const std::string forms =
      "expected first:SECONDS, LEFT,RIGHT (folders or globs) or a folder DIR of left*/right* images";
  EmptySceneSpec spec;
  if (text.rfind("first:", 0) == 0) {
    std::size_t used = 0;
    double seconds = 0.0;
    try {
      seconds = std::stod(text.substr(6), &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || used != text.size() - 6 || !(seconds > 0.0 && seconds <= 600.0))
      throw std::invalid_argument("'" + text + "': the seconds must be a number in (0, 600]; " + forms);
    spec.kind = EmptySceneSpec::Kind::FirstSeconds;
    spec.seconds = seconds;
    return spec;
  }
  spec.kind = EmptySceneSpec::Kind::Folder;
  const std::size_t comma = text.find(',');
  if (comma != std::string::npos) {
    spec.left = text.substr(0, comma);
    spec.right = text.substr(comma + 1);
  } else {
    spec.left = (std::filesystem::path(text) / "left*").string();
    spec.right = (std::filesystem::path(text) / "right*").string();
  }
  if (text.empty() || spec.left.empty() || spec.right.empty())
    throw std::invalid_argument("'" + text + "': " + forms);
  return spec;
}

StereoBackground learnEmptyScene(FrameSource& source, int frames, cv::Size size) {
  BackgroundLearner learner;
  learner.start(size);
  StereoFrame frame;
  std::string error;
  while (frames <= 0 || learner.frames() < frames) {
    const SourceStatus status = source.next(frame);
    if (status.state == SourceState::EndOfStream && frames <= 0) break;
    if (status.state != SourceState::Ok)
      throw std::runtime_error("empty scene from " + source.describe() + ": after " +
                               std::to_string(learner.frames()) + " pairs: " + status.message);
    if (!learner.add(frame.left, frame.right, error))
      throw std::runtime_error("empty scene from " + source.describe() + ": " + error);
  }
  StereoBackground background;
  const ModelFitResult fit = learner.finish(background);
  if (!fit.ok) throw std::runtime_error("empty scene from " + source.describe() + ": " + fit.error);
  return background;
}

StereoBackground learnEmptyScene(const EmptySceneSpec& spec, FrameSource& source, cv::Size size) {
  if (spec.kind == EmptySceneSpec::Kind::FirstSeconds) {
    const double rate = source.frameRate() > 0.0 ? source.frameRate() : 30.0;
    const int frames = std::max(1, static_cast<int>(std::lround(spec.seconds * rate)));
    return learnEmptyScene(source, frames, size);
  }
  ImageFolderSource folder(spec.left, spec.right);
  return learnEmptyScene(folder, 0, size);
}

}  // namespace reachlab::pipeline
