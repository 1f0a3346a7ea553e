// Segmentation without a green screen: a per-pixel model of the empty scene, learned while
// nobody is in view (the calibration flow's Background step, `--background first:SECONDS`),
// against which each frame's subject is found. The colour distance is shadow-aware, after
// Horprasert, Harwood & Davis (1999): a colour is split into its brightness ratio to the
// model (alpha) and the distortion orthogonal to the model's colour direction, so the
// subject's shadow on the floor and wall (alpha < 1, no distortion) and a light change (all
// alphas move together: a global gain) stay background, while other colours are subject.
#pragma once

#include <array>
#include <functional>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/model_fit.h"

namespace reachlab::pipeline {

// What the empty-scene step learns for one camera.
struct BackgroundImage {
  cv::Mat mean;    // CV_32FC3: mean BGR colour of the empty scene
  cv::Mat spread;  // CV_32FC1: frame-to-frame noise, RMS over the channels, grey levels
  bool empty() const { return mean.empty(); }
};

// Both cameras' models: what a session records (/background) and reanalysis reuses.
struct StereoBackground {
  std::array<BackgroundImage, 2> views;  // left, right
  int frames = 0;                        // empty-scene pairs it was learned from
  bool empty() const { return views[0].empty() || views[1].empty(); }
  cv::Size size() const { return views[0].mean.size(); }
};

// "" when `background` is usable for images of `size`, else what is wrong (sizes, types,
// non-finite or negative values), naming the view.
std::string checkStereoBackground(const StereoBackground& background, cv::Size size);

// Accumulates empty-scene pairs into a StereoBackground. Buffers are allocated by start();
// add() does not allocate.
class BackgroundLearner {
 public:
  void start(cv::Size size);
  // False (and `error` says why) for images that are not 8-bit BGR of the started size.
  bool add(const cv::Mat& left, const cv::Mat& right, std::string& error);
  int frames() const { return m_frames; }
  cv::Size size() const { return m_size; }
  // The mean and spread of the pairs added; fails without any.
  ModelFitResult finish(StereoBackground& out) const;

 private:
  cv::Size m_size;
  int m_frames = 0;
  // Sums of the deviations from the first frame (small numbers: float stays exact enough).
  std::array<cv::Mat, 2> m_first, m_sum, m_sum_sq;
};

// One camera's live model: classifies frames against the learned scene and follows slow
// changes of it outside the subject. No allocation after setLearned().
class SceneBackgroundModel {
 public:
  // Allocates the working copy and starts from the learned scene.
  void setLearned(const BackgroundImage& learned);
  void clear();
  bool ready() const { return !m_mean.empty(); }
  const BackgroundImage& learned() const { return m_learned; }
  void configure(const SegmentationSettings& settings);
  // Back to the learned scene (a clip restarts): forgets what the update followed.
  void restore();

  // The scene's brightness relative to the model: the median brightness ratio over a sparse
  // grid of pixels outside `exclude` whose colour matches the model's direction; 1 with too
  // few such pixels. Also remembered as gain().
  double estimateGain(const cv::Mat& bgr, const cv::Rect& exclude);
  double gain() const { return m_gain; }
  // 255 where `bgr` is subject, 0 where it is the scene (lit, shadowed or highlighted), in
  // `subject` (CV_8UC1 of the image's size, allocated by the caller). Returns the box of the
  // 4x4 blocks holding at least 3 subject pixels: where something is, without the isolated
  // noise speckles strewn over the whole image (empty: nothing).
  cv::Rect classify(const cv::Mat& bgr, cv::Mat& subject);
  // The same test for the one pixel (x, y) whose BGR colour is `p` (after estimateGain).
  bool isSubject(const unsigned char* p, int x, int y) const {
    const unsigned char* e = m_mean8.ptr<unsigned char>(y) + 3 * x;
    return differs(p, e, m_energy.ptr<float>(y)[x], m_noise.ptr<float>(y)[x]);
  }
  // What the test sees in the pixel (x, y) of colour `p` beyond its verdict (after estimateGain):
  static constexpr unsigned char kSubjectCue = 1;  // isSubject
  // Darker than the scene beyond the noise, in its colour: a shadow, or something of the scene's
  // colour but darker in front of it (dark hair before a brown panel). Which of the two only the
  // place can tell: vision looks for a bowed head's hair there (head_outline.h).
  static constexpr unsigned char kShaded = 2;
  // Passes the weaker test of the hysteresis (SegmentationSettings::scene_weak_fraction); every
  // subject pixel does.
  static constexpr unsigned char kWeak = 4;
  unsigned char cuesOf(const unsigned char* p, int x, int y) const {
    const unsigned char* e = m_mean8.ptr<unsigned char>(y) + 3 * x;
    return cues(p, e, m_energy.ptr<float>(y)[x], m_noise.ptr<float>(y)[x]);
  }
  // cuesOf(p, x, y) & kWeak (every subject pixel passes it).
  bool passesWeakTest(const unsigned char* p, int x, int y) const {
    const unsigned char* e = m_mean8.ptr<unsigned char>(y) + 3 * x;
    return weak(p, e, m_energy.ptr<float>(y)[x], m_noise.ptr<float>(y)[x]);
  }
  // The model's empty-scene colour (BGR, rounded) at (x, y).
  const unsigned char* modelPixel(int x, int y) const { return m_mean8.ptr<unsigned char>(y) + 3 * x; }
  // Moves the model toward the gain-corrected frame outside `exclude` (the subject's padded
  // box), on one row in kUpdateStride per call: scene-coloured pixels at the settings' rate,
  // other pixels (an object put down or moved away) at a quarter of it; shadows and highlights
  // are not learned (they leave with whoever casts them).
  void update(const cv::Mat& bgr, const cv::Rect& exclude);

  static constexpr int kUpdateStride = 16;

 private:
  void refreshRow(int y);
  void refreshThresholds();
  void classifyRow(const unsigned char* p, const unsigned char* e, const float* energy, const float* noise,
                   unsigned char* out, int n) const;
  // alpha = ie / ee is the brightness ratio; the brightness change (1 - alpha)|E| is compared
  // with the noise, the colour distortion |I - alpha E|^2 = ii - ie^2 / ee with the noise plus
  // a fraction of alpha|E| (both sides times ee: no division).
  bool differs(const unsigned char* p, const unsigned char* e, float ee, float noise) const {
    return differsWithin(p, e, ee, noise, m_hi, m_c1);
  }
  // The hysteresis' weaker test: differs() with the weaker highlight and chroma bounds (its
  // darkness bound is the same).
  bool weak(const unsigned char* p, const unsigned char* e, float ee, float noise) const {
    return differsWithin(p, e, ee, noise, m_hi_weak, m_c1_weak);
  }
  // The test itself, with the highlight bound `hi` and the chroma bound `c1` given.
  bool differsWithin(const unsigned char* p, const unsigned char* e, float ee, float noise, float hi,
                     float c1) const {
    const float ie = static_cast<float>(p[0] * e[0] + p[1] * e[1] + p[2] * e[2]);
    const float ii = static_cast<float>(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    const float te = noise * ee, drop = ee - ie;
    const bool beyond_noise = drop * drop > te;
    const bool too_dark = ie < m_lo * ee && beyond_noise;
    const bool too_bright = ie > hi * ee && beyond_noise;
    return too_dark || too_bright || ii * ee - c1 * ie * ie > te;
  }
  unsigned char cues(const unsigned char* p, const unsigned char* e, float ee, float noise) const {
    if (differs(p, e, ee, noise)) return kSubjectCue | kWeak;
    const float ie = static_cast<float>(p[0] * e[0] + p[1] * e[1] + p[2] * e[2]);
    const float drop = ee - ie;
    const bool shaded = drop > 0.0f && drop * drop > noise * ee;
    return static_cast<unsigned char>((weak(p, e, ee, noise) ? kWeak : 0) | (shaded ? kShaded : 0));
  }

  BackgroundImage m_learned;
  cv::Mat m_mean;    // CV_32FC3, the model after updates
  cv::Mat m_mean8;   // CV_8UC3, m_mean rounded (at least 2 per channel): what classify reads
  cv::Mat m_energy;  // CV_32FC1, |m_mean8|^2
  cv::Mat m_noise;   // CV_32FC1, (noise sigmas x max(spread, floor))^2
  SegmentationSettings m_settings;
  double m_gain = 1.0;
  float m_lo = 0.0f, m_hi = 0.0f, m_c1 = 1.0f;  // brightness bounds times the gain, 1 + fraction^2
  float m_hi_weak = 0.0f, m_c1_weak = 1.0f;     // the same of the hysteresis' weaker test
  int m_phase = 0;
  std::array<int, 256> m_histogram{};
  std::vector<int> m_block_counts;  // subject pixels per 4x4 block of one block row
};

// Both cameras' live models, the empty scene they were learned from, and a capture of a new
// one from the frames of a running pipeline. Owned by Vision.
class StereoSceneModel {
 public:
  using CaptureDone = std::function<void(const ModelFitResult&, const StereoBackground&)>;

  // Throws std::invalid_argument naming the problem when `background` does not fit `size`.
  void set(const StereoBackground& background, cv::Size size);
  void clear();
  bool ready() const { return !m_background.empty(); }
  const StereoBackground& background() const { return m_background; }
  void configure(const SegmentationSettings& settings);
  void restore();  // both views back to the learned scene
  SceneBackgroundModel& view(int v) { return m_views[static_cast<std::size_t>(v)]; }
  const SceneBackgroundModel& view(int v) const { return m_views[static_cast<std::size_t>(v)]; }

  // The next `frames` pairs given to captureFrame() are the empty scene; after the last the
  // learned model replaces the current one and `done` gets the outcome. Allocates here.
  void startCapture(cv::Size size, int frames, CaptureDone done);
  bool capturing() const { return m_capture_frames > 0; }
  void captureFrame(const cv::Mat& left, const cv::Mat& right);

 private:
  std::array<SceneBackgroundModel, 2> m_views;
  StereoBackground m_background;
  BackgroundLearner m_learner;
  int m_capture_frames = 0;
  CaptureDone m_capture_done;
};

}  // namespace reachlab::pipeline
