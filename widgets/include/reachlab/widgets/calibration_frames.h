// Where the calibration steps get "the current frame" from: the app hands them the live
// source's newest pair, a test or demo a fixed sequence. Called on the GUI thread only.
#pragma once

#include <QString>
#include <functional>
#include <opencv2/core.hpp>

namespace reachlab::widgets {

// Fills the pair (BGR 8-bit) and a caption naming the frame; false when no frame is available
// (source not started, camera lost), with the reason in `caption`.
using FrameGrabber = std::function<bool(cv::Mat& left, cv::Mat& right, QString& caption)>;

}  // namespace reachlab::widgets
