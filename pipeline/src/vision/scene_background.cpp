#include "reachlab/pipeline/vision/scene_background.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <opencv2/core/hal/intrin.hpp>
#include <stdexcept>

namespace reachlab::pipeline {
namespace {

// Brightness ratios the gain histogram covers, logarithmically (a light halved or doubled
// moves every bin alike).
constexpr double kGainMin = 0.25, kGainMax = 4.0;
constexpr int kGainGrid = 8;            // sample every 8th pixel of every 8th row
constexpr int kMinGainSamples = 32;     // fewer: keep the last gain
constexpr float kMinGainEnergy = 1200;  // |E|^2: darker model pixels say little about the light
// Brightness ratio within this of 1 (after the gain): the scene itself, which the update
// follows; further (a shadow, a highlight) it is left alone.
constexpr float kSceneBand = 0.15f;
constexpr int kModelFloor = 2;  // per channel: a black model pixel still has a direction

std::string viewName(int v) {
  return v == 0 ? "left" : "right";
}

}  // namespace

std::string checkStereoBackground(const StereoBackground& background, cv::Size size) {
  for (int v = 0; v < 2; ++v) {
    const BackgroundImage& b = background.views[static_cast<std::size_t>(v)];
    const std::string name = viewName(v);
    if (b.mean.empty() || b.mean.type() != CV_32FC3) return name + " mean: expected a 3-channel float image";
    if (b.spread.empty() || b.spread.type() != CV_32FC1)
      return name + " spread: expected a 1-channel float image";
    if (b.mean.size() != size || b.spread.size() != size)
      return name + " view is " + std::to_string(b.mean.cols) + "x" + std::to_string(b.mean.rows) +
             " (spread " + std::to_string(b.spread.cols) + "x" + std::to_string(b.spread.rows) +
             "), the images are " + std::to_string(size.width) + "x" + std::to_string(size.height);
    if (!cv::checkRange(b.mean, true, nullptr, 0.0, 255.0 + 1e-3))
      return name + " mean: values outside [0, 255] or not finite";
    if (!cv::checkRange(b.spread, true, nullptr, 0.0, 1e4)) return name + " spread: negative or not finite";
  }
  return {};
}

void BackgroundLearner::start(cv::Size size) {
  m_size = size;
  m_frames = 0;
  for (int v = 0; v < 2; ++v) {
    m_first[v].create(size, CV_8UC3);
    m_sum[v].create(size, CV_32FC3);
    m_sum_sq[v].create(size, CV_32FC3);
    m_sum[v].setTo(cv::Scalar::all(0));
    m_sum_sq[v].setTo(cv::Scalar::all(0));
  }
}

bool BackgroundLearner::add(const cv::Mat& left, const cv::Mat& right, std::string& error) {
  const cv::Mat* images[2] = {&left, &right};
  for (int v = 0; v < 2; ++v) {
    const cv::Mat& img = *images[v];
    if (img.empty() || img.type() != CV_8UC3 || img.size() != m_size) {
      error = "empty scene: the " + viewName(v) + " image is not an 8-bit BGR image of " +
              std::to_string(m_size.width) + "x" + std::to_string(m_size.height);
      return false;
    }
  }
  for (int v = 0; v < 2; ++v) {
    if (m_frames == 0) images[v]->copyTo(m_first[v]);
    for (int y = 0; y < m_size.height; ++y) {
      const unsigned char* p = images[v]->ptr<unsigned char>(y);
      const unsigned char* f = m_first[v].ptr<unsigned char>(y);
      float* s = m_sum[v].ptr<float>(y);
      float* q = m_sum_sq[v].ptr<float>(y);
      for (int i = 0; i < 3 * m_size.width; ++i) {
        const float d = static_cast<float>(p[i]) - static_cast<float>(f[i]);
        s[i] += d;
        q[i] += d * d;
      }
    }
  }
  ++m_frames;
  return true;
}

ModelFitResult BackgroundLearner::finish(StereoBackground& out) const {
  ModelFitResult result;
  if (m_frames == 0) {
    result.error = "empty scene: no frame captured";
    return result;
  }
  StereoBackground bg;
  bg.frames = m_frames;
  const float n = static_cast<float>(m_frames);
  for (int v = 0; v < 2; ++v) {
    BackgroundImage& b = bg.views[static_cast<std::size_t>(v)];
    b.mean.create(m_size, CV_32FC3);
    b.spread.create(m_size, CV_32FC1);
    for (int y = 0; y < m_size.height; ++y) {
      const unsigned char* f = m_first[v].ptr<unsigned char>(y);
      const float* s = m_sum[v].ptr<float>(y);
      const float* q = m_sum_sq[v].ptr<float>(y);
      float* m = b.mean.ptr<float>(y);
      float* sp = b.spread.ptr<float>(y);
      for (int x = 0; x < m_size.width; ++x) {
        float variance = 0.0f;
        for (int c = 0; c < 3; ++c) {
          const int i = 3 * x + c;
          const float mean_d = s[i] / n;
          m[i] = std::clamp(static_cast<float>(f[i]) + mean_d, 0.0f, 255.0f);
          variance += std::max(0.0f, q[i] / n - mean_d * mean_d);
        }
        sp[x] = std::sqrt(variance / 3.0f);
      }
    }
  }
  out = std::move(bg);
  result.ok = true;
  result.samples = m_frames;
  return result;
}

void SceneBackgroundModel::setLearned(const BackgroundImage& learned) {
  m_learned.mean = learned.mean.clone();
  m_learned.spread = learned.spread.clone();
  m_mean.create(learned.mean.size(), CV_32FC3);
  m_mean8.create(learned.mean.size(), CV_8UC3);
  m_energy.create(learned.mean.size(), CV_32FC1);
  m_noise.create(learned.mean.size(), CV_32FC1);
  m_block_counts.resize(static_cast<std::size_t>(learned.mean.cols / 4 + 1));
  restore();
  configure(m_settings);
}

void SceneBackgroundModel::clear() {
  m_learned = {};
  m_mean.release();
  m_mean8.release();
  m_energy.release();
  m_noise.release();
  m_gain = 1.0;
}

void SceneBackgroundModel::configure(const SegmentationSettings& settings) {
  m_settings = settings;
  refreshThresholds();
  if (!ready()) return;
  const float k = static_cast<float>(settings.scene_noise_sigmas);
  const float floor = static_cast<float>(settings.scene_min_spread);
  for (int y = 0; y < m_noise.rows; ++y) {
    const float* s = m_learned.spread.ptr<float>(y);
    float* t = m_noise.ptr<float>(y);
    for (int x = 0; x < m_noise.cols; ++x) {
      const float sigma = std::max(s[x], floor);
      t[x] = k * k * sigma * sigma;
    }
  }
}

void SceneBackgroundModel::restore() {
  if (m_learned.empty()) return;
  m_learned.mean.copyTo(m_mean);
  for (int y = 0; y < m_mean.rows; ++y) refreshRow(y);
  m_gain = 1.0;
  m_phase = 0;
  refreshThresholds();
}

namespace {

// The rounded model pixel (what classify reads) and its energy, from the float model pixel.
inline void roundPixel(const float* m, unsigned char* m8, float& energy) {
  int e = 0;
  for (int c = 0; c < 3; ++c) {
    const int v = std::clamp(static_cast<int>(m[c] + 0.5f), kModelFloor, 255);  // m >= 0
    m8[c] = static_cast<unsigned char>(v);
    e += v * v;
  }
  energy = static_cast<float>(e);
}

}  // namespace

void SceneBackgroundModel::refreshRow(int y) {
  const float* m = m_mean.ptr<float>(y);
  unsigned char* m8 = m_mean8.ptr<unsigned char>(y);
  float* e = m_energy.ptr<float>(y);
  for (int x = 0; x < m_mean.cols; ++x) roundPixel(m + 3 * x, m8 + 3 * x, e[x]);
}

double SceneBackgroundModel::estimateGain(const cv::Mat& bgr, const cv::Rect& exclude) {
  if (!ready() || bgr.size() != m_mean.size() || bgr.type() != CV_8UC3) return m_gain;
  const int bins = static_cast<int>(m_histogram.size());
  const double log_min = std::log(kGainMin);
  const double per_bin = (std::log(kGainMax) - log_min) / bins;
  const float c1 =
      1.0f + static_cast<float>(m_settings.scene_chroma_fraction * m_settings.scene_chroma_fraction);
  m_histogram.fill(0);
  int count = 0;
  for (int y = kGainGrid / 2; y < bgr.rows; y += kGainGrid) {
    const unsigned char* p = bgr.ptr<unsigned char>(y);
    const unsigned char* e = m_mean8.ptr<unsigned char>(y);
    const float* energy = m_energy.ptr<float>(y);
    const float* noise = m_noise.ptr<float>(y);
    const bool row_excluded = y >= exclude.y && y < exclude.y + exclude.height;
    for (int x = kGainGrid / 2; x < bgr.cols; x += kGainGrid) {
      if (row_excluded && x >= exclude.x && x < exclude.x + exclude.width) continue;
      const unsigned char* q = p + 3 * x;
      if (q[0] == 255 || q[1] == 255 || q[2] == 255) continue;  // clipped: its ratio is not the light's
      const float ee = energy[x];
      if (ee < kMinGainEnergy) continue;
      const unsigned char* m = e + 3 * x;
      const float ie = static_cast<float>(q[0] * m[0] + q[1] * m[1] + q[2] * m[2]);
      const float ii = static_cast<float>(q[0] * q[0] + q[1] * q[1] + q[2] * q[2]);
      if (ii * ee - c1 * ie * ie > noise[x] * ee) continue;  // another colour: not the scene
      const double ratio = ie / ee;
      if (ratio <= kGainMin || ratio >= kGainMax) continue;
      const int bin = std::clamp(static_cast<int>((std::log(ratio) - log_min) / per_bin), 0, bins - 1);
      ++m_histogram[static_cast<std::size_t>(bin)];
      ++count;
    }
  }
  if (count < kMinGainSamples) {
    refreshThresholds();
    return m_gain;
  }
  // The median, interpolated inside its bin.
  int below = 0;
  for (int b = 0; b < bins; ++b) {
    const int here = m_histogram[static_cast<std::size_t>(b)];
    if (2 * (below + here) >= count) {
      const double within = here > 0 ? (0.5 * count - below) / here : 0.5;
      m_gain = std::exp(log_min + (b + std::clamp(within, 0.0, 1.0)) * per_bin);
      break;
    }
    below += here;
  }
  refreshThresholds();
  return m_gain;
}

void SceneBackgroundModel::refreshThresholds() {
  m_lo = static_cast<float>(m_settings.scene_shadow_min * m_gain);
  m_hi = static_cast<float>(m_settings.scene_highlight_max * m_gain);
  m_c1 = 1.0f + static_cast<float>(m_settings.scene_chroma_fraction * m_settings.scene_chroma_fraction);
  const double weak = std::clamp(m_settings.scene_weak_fraction, 0.0, 1.0);
  m_hi_weak = static_cast<float>((1.0 + weak * (m_settings.scene_highlight_max - 1.0)) * m_gain);
  const double chroma_weak = weak * m_settings.scene_chroma_fraction;
  m_c1_weak = 1.0f + static_cast<float>(chroma_weak * chroma_weak);
}

namespace {

#if CV_SIMD128
// The four float vectors of 16 bytes, lowest first.
inline void toFloat(const cv::v_uint8x16& v, cv::v_float32x4 (&f)[4]) {
  cv::v_uint16x8 lo, hi;
  cv::v_expand(v, lo, hi);
  cv::v_uint32x4 a, b, c, d;
  cv::v_expand(lo, a, b);
  cv::v_expand(hi, c, d);
  f[0] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(a));
  f[1] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(b));
  f[2] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(c));
  f[3] = cv::v_cvt_f32(cv::v_reinterpret_as_s32(d));
}
#endif

}  // namespace

// One row of classify: 16 pixels at a time where the CPU has 128-bit vectors, the same float
// operations in the same order as differs() (the integer dot products are exact in float), so
// both give the same mask.
void SceneBackgroundModel::classifyRow(const unsigned char* p, const unsigned char* e, const float* energy,
                                       const float* noise, unsigned char* out, int n) const {
  int x = 0;
#if CV_SIMD128
  const cv::v_float32x4 lo = cv::v_setall_f32(m_lo), hi = cv::v_setall_f32(m_hi), c1 = cv::v_setall_f32(m_c1);
  for (; x + 16 <= n; x += 16) {
    cv::v_uint8x16 pb, pg, pr, eb, eg, er;
    cv::v_load_deinterleave(p + 3 * x, pb, pg, pr);
    cv::v_load_deinterleave(e + 3 * x, eb, eg, er);
    cv::v_float32x4 fpb[4], fpg[4], fpr[4], feb[4], feg[4], fer[4];
    toFloat(pb, fpb), toFloat(pg, fpg), toFloat(pr, fpr);
    toFloat(eb, feb), toFloat(eg, feg), toFloat(er, fer);
    cv::v_uint32x4 mask[4];
    for (int k = 0; k < 4; ++k) {
      const cv::v_float32x4 ie = fpb[k] * feb[k] + fpg[k] * feg[k] + fpr[k] * fer[k];
      const cv::v_float32x4 ii = fpb[k] * fpb[k] + fpg[k] * fpg[k] + fpr[k] * fpr[k];
      const cv::v_float32x4 ee = cv::v_load(energy + x + 4 * k);
      const cv::v_float32x4 te = cv::v_load(noise + x + 4 * k) * ee, drop = ee - ie;
      const cv::v_float32x4 beyond_noise = drop * drop > te;
      const cv::v_float32x4 too_dark = (ie < lo * ee) & beyond_noise;
      const cv::v_float32x4 too_bright = (ie > hi * ee) & beyond_noise;
      const cv::v_float32x4 other_colour = ii * ee - c1 * ie * ie > te;
      mask[k] = cv::v_reinterpret_as_u32(too_dark | too_bright | other_colour);
    }
    cv::v_store(out + x, cv::v_pack(cv::v_pack(mask[0], mask[1]), cv::v_pack(mask[2], mask[3])));
  }
#endif
  for (; x < n; ++x) out[x] = differs(p + 3 * x, e + 3 * x, energy[x], noise[x]) ? 255 : 0;
}

cv::Rect SceneBackgroundModel::classify(const cv::Mat& bgr, cv::Mat& subject) {
  CV_Assert(ready() && bgr.type() == CV_8UC3 && bgr.size() == m_mean.size());
  CV_Assert(subject.type() == CV_8UC1 && subject.size() == bgr.size());
  constexpr int kBlock = 4, kMinInBlock = 3;
  const int block_cols = (bgr.cols + kBlock - 1) / kBlock;
  m_block_counts.assign(static_cast<std::size_t>(block_cols), 0);  // sized by setLearned
  int* blocks = m_block_counts.data();
  int x0 = bgr.cols, y0 = bgr.rows, x1 = -1, y1 = -1;
  for (int y = 0; y < bgr.rows; ++y) {
    const unsigned char* p = bgr.ptr<unsigned char>(y);
    const unsigned char* e = m_mean8.ptr<unsigned char>(y);
    const float* energy = m_energy.ptr<float>(y);
    const float* noise = m_noise.ptr<float>(y);
    unsigned char* out = subject.ptr<unsigned char>(y);
    classifyRow(p, e, energy, noise, out, bgr.cols);
    int x = 0;
    for (; x + kBlock <= bgr.cols; x += kBlock) {  // set bytes of four: 0 or 255 each
      std::uint32_t word;
      std::memcpy(&word, out + x, sizeof word);
      blocks[x / kBlock] += static_cast<int>(((word & 0x01010101u) * 0x01010101u) >> 24);
    }
    for (; x < bgr.cols; ++x) blocks[x / kBlock] += out[x] & 1;
    if (y % kBlock != kBlock - 1 && y + 1 != bgr.rows) continue;
    for (int b = 0; b < block_cols; ++b) {
      if (blocks[b] >= kMinInBlock) {
        x0 = std::min(x0, b * kBlock), x1 = std::max(x1, std::min(bgr.cols, (b + 1) * kBlock));
        y0 = std::min(y0, y - y % kBlock), y1 = std::max(y1, y + 1);
      }
      blocks[b] = 0;
    }
  }
  return x1 < 0 ? cv::Rect() : cv::Rect(x0, y0, x1 - x0, y1 - y0);
}

void SceneBackgroundModel::update(const cv::Mat& bgr, const cv::Rect& exclude) {
  if (!ready() || m_settings.scene_update_rate <= 0.0) return;
  if (bgr.size() != m_mean.size() || bgr.type() != CV_8UC3) return;
  // Each row is visited every kUpdateStride frames: its step makes up for the others.
  const float scene_rate = std::min(1.0f, static_cast<float>(kUpdateStride * m_settings.scene_update_rate));
  const float other_rate = 0.25f * scene_rate;
  const float inv_gain = static_cast<float>(1.0 / m_gain);
  const float c1 =
      1.0f + static_cast<float>(m_settings.scene_chroma_fraction * m_settings.scene_chroma_fraction);
  const cv::Rect box = exclude & cv::Rect(0, 0, bgr.cols, bgr.rows);
  for (int y = m_phase; y < bgr.rows; y += kUpdateStride) {
    const unsigned char* p = bgr.ptr<unsigned char>(y);
    float* m = m_mean.ptr<float>(y);
    unsigned char* m8 = m_mean8.ptr<unsigned char>(y);
    float* energy = m_energy.ptr<float>(y);
    const float* noise = m_noise.ptr<float>(y);
    const bool row_excluded = !box.empty() && y >= box.y && y < box.y + box.height;
    for (int x = 0; x < bgr.cols; ++x) {
      if (row_excluded && x == box.x) {
        x = box.x + box.width - 1;  // skip the subject's box
        continue;
      }
      float i3[3], ie = 0.0f, ii = 0.0f, ee = 0.0f;
      for (int c = 0; c < 3; ++c) {
        i3[c] = p[3 * x + c] * inv_gain;
        ie += i3[c] * m[3 * x + c];
        ii += i3[c] * i3[c];
        ee += m[3 * x + c] * m[3 * x + c];
      }
      const bool scene_colour = ii * ee - c1 * ie * ie <= noise[x] * ee;
      float rate = other_rate;
      if (scene_colour) {
        if (std::fabs(ie - ee) > kSceneBand * ee) continue;  // a shadow or a highlight
        rate = scene_rate;
      }
      for (int c = 0; c < 3; ++c) m[3 * x + c] += rate * (i3[c] - m[3 * x + c]);
      roundPixel(m + 3 * x, m8 + 3 * x, energy[x]);
    }
  }
  m_phase = (m_phase + 1) % kUpdateStride;
}

void StereoSceneModel::set(const StereoBackground& background, cv::Size size) {
  const std::string problem = checkStereoBackground(background, size);
  if (!problem.empty()) throw std::invalid_argument("empty-scene background: " + problem);
  m_background = background;
  for (int v = 0; v < 2; ++v)
    m_views[static_cast<std::size_t>(v)].setLearned(background.views[static_cast<std::size_t>(v)]);
}

void StereoSceneModel::clear() {
  m_background = {};
  for (auto& m : m_views) m.clear();
}

void StereoSceneModel::configure(const SegmentationSettings& settings) {
  for (auto& m : m_views) m.configure(settings);
}

void StereoSceneModel::restore() {
  for (auto& m : m_views) m.restore();
}

void StereoSceneModel::startCapture(cv::Size size, int frames, CaptureDone done) {
  if (frames < 1) throw std::invalid_argument("empty-scene capture: at least one frame is needed");
  m_learner.start(size);
  m_capture_frames = frames;
  m_capture_done = std::move(done);
}

void StereoSceneModel::captureFrame(const cv::Mat& left, const cv::Mat& right) {
  if (m_capture_frames <= 0) return;
  std::string error;
  ModelFitResult fit;
  if (!m_learner.add(left, right, error)) {
    fit.error = error;
  } else if (--m_capture_frames > 0) {
    return;
  } else {
    StereoBackground background;
    fit = m_learner.finish(background);
    if (fit.ok) set(background, m_learner.size());
  }
  m_capture_frames = 0;
  m_learner = BackgroundLearner{};  // frees the sums
  CaptureDone done = std::move(m_capture_done);
  m_capture_done = {};
  if (done) done(fit, m_background);
}

}  // namespace reachlab::pipeline
