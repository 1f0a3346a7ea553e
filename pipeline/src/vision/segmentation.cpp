#include "reachlab/pipeline/vision/segmentation.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "reachlab/pipeline/vision/camouflage.h"

namespace reachlab::pipeline {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Hue in degrees [0, 360), saturation and value in [0, 1], of an 8-bit BGR colour.
void hsvOf(double b, double g, double r, double& h, double& s, double& v) {
  const double mx = std::max({b, g, r}), mn = std::min({b, g, r});
  v = mx / 255.0;
  s = mx > 0.0 ? (mx - mn) / mx : 0.0;
  const double d = mx - mn;
  if (d <= 0.0) {
    h = 0.0;
    return;
  }
  if (mx == r)
    h = 60.0 * std::fmod((g - b) / d + 6.0, 6.0);
  else if (mx == g)
    h = 60.0 * ((b - r) / d + 2.0);
  else
    h = 60.0 * ((r - g) / d + 4.0);
}

double hueDistance(double a, double b) {
  const double d = std::fabs(a - b);
  return std::min(d, 360.0 - d);
}

bool isSkin(const SkinSettings& skin, double b, double g, double r) {
  const double sum = b + g + r;
  if (sum < 3.0 * skin.min_intensity || sum <= 0.0) return false;
  const double dr = r / sum - skin.mean_rg[0], dg = g / sum - skin.mean_rg[1];
  const double a = skin.cov_rg[0], c = skin.cov_rg[1], d = skin.cov_rg[2];
  const double det = a * d - c * c;
  if (!(det > 0.0)) return false;
  const double m2 = (d * dr * dr - 2.0 * c * dr * dg + a * dg * dg) / det;
  return m2 <= skin.max_mahalanobis * skin.max_mahalanobis;
}

}  // namespace

ColourClassifier::ColourClassifier() : m_lut(32 * 32 * 32, 0) {
  configure(SegmentationSettings{}, SkinSettings{});
}

void ColourClassifier::configure(const SegmentationSettings& seg, const SkinSettings& skin) {
  for (int bi = 0; bi < 32; ++bi)
    for (int gi = 0; gi < 32; ++gi)
      for (int ri = 0; ri < 32; ++ri) {
        const double b = bi * 8 + 3.5, g = gi * 8 + 3.5, r = ri * 8 + 3.5;
        double h, s, v;
        hsvOf(b, g, r, h, s, v);
        const bool key = v >= seg.key_min_value && s >= seg.key_min_saturation &&
                         hueDistance(h, seg.key_hue_deg) <= seg.key_hue_tolerance_deg;
        unsigned char c = key ? 0 : kSubjectBit;
        if (isSkin(skin, b, g, r)) c |= kSkinBit;
        m_lut[static_cast<std::size_t>((bi << 10) | (gi << 5) | ri)] = c;
      }
}

ModelFitResult trainSkinModel(const cv::Mat& bgr, const cv::Mat& selection, SkinSettings& skin) {
  ModelFitResult result;
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    result.error = "skin training: expected an 8-bit BGR image";
    return result;
  }
  if (selection.size() != bgr.size() || selection.type() != CV_8UC1) {
    result.error = "skin training: the selection must be an 8-bit mask of the image's size";
    return result;
  }
  // Samples darker than this carry no usable chromaticity.
  constexpr int kMinTrainingIntensity = 15;
  double sr = 0, sg = 0, srr = 0, srg = 0, sgg = 0, si = 0;
  int n = 0;
  for (int y = 0; y < bgr.rows; ++y) {
    const cv::Vec3b* p = bgr.ptr<cv::Vec3b>(y);
    const unsigned char* m = selection.ptr<unsigned char>(y);
    for (int x = 0; x < bgr.cols; ++x) {
      if (!m[x]) continue;
      const double sum = double(p[x][0]) + p[x][1] + p[x][2];
      if (sum < 3.0 * kMinTrainingIntensity) continue;
      si += sum / 3.0;
      const double r = p[x][2] / sum, g = p[x][1] / sum;
      sr += r;
      sg += g;
      srr += r * r;
      srg += r * g;
      sgg += g * g;
      ++n;
    }
  }
  result.samples = n;
  if (n < 20) {
    result.error =
        "skin training: " + std::to_string(n) + " usable skin samples (bright enough), at least 20 needed";
    return result;
  }
  const double mr = sr / n, mg = sg / n;
  // Regularised: quantisation of the lookup table and sensor noise widen the real spread.
  constexpr double kFloor = 0.0002;
  skin.mean_rg = {mr, mg};
  skin.cov_rg = {srr / n - mr * mr + kFloor, srg / n - mr * mg, sgg / n - mg * mg + kFloor};
  // Dark skin lowers the intensity floor (to 60 % of the samples' mean, so shadows still count).
  skin.min_intensity =
      std::min(skin.min_intensity, std::max(kMinTrainingIntensity, static_cast<int>(0.6 * si / n)));
  result.ok = true;
  return result;
}

ModelFitResult learnChromaKey(const std::vector<cv::Mat>& frames, SegmentationSettings& seg) {
  ModelFitResult result;
  double sx = 0, sy = 0;
  int n = 0;
  for (std::size_t f = 0; f < frames.size(); ++f) {
    const cv::Mat& img = frames[f];
    if (img.empty() || img.type() != CV_8UC3) {
      result.error = "chroma key: background frame " + std::to_string(f) + " is not an 8-bit BGR image";
      return result;
    }
    for (int y = 0; y < img.rows; y += 2) {
      const cv::Vec3b* p = img.ptr<cv::Vec3b>(y);
      for (int x = 0; x < img.cols; x += 2) {
        double h, s, v;
        hsvOf(p[x][0], p[x][1], p[x][2], h, s, v);
        if (s < seg.key_min_saturation || v < seg.key_min_value) continue;
        sx += std::cos(h * kPi / 180.0);
        sy += std::sin(h * kPi / 180.0);
        ++n;
      }
    }
  }
  result.samples = n;
  if (n < 100) {
    result.error = "chroma key: " + std::to_string(n) + " saturated background pixels, at least 100 needed";
    return result;
  }
  const double mean = std::atan2(sy, sx) * 180.0 / kPi;
  const double hue = mean < 0.0 ? mean + 360.0 : mean;
  // Circular spread: R = |mean resultant|, sigma = sqrt(-2 ln R).
  const double R = std::min(1.0, std::hypot(sx, sy) / n);
  const double sigma_deg = std::sqrt(std::max(0.0, -2.0 * std::log(std::max(R, 1e-9)))) * 180.0 / kPi;
  seg.key_hue_deg = hue;
  seg.key_hue_tolerance_deg = std::clamp(3.0 * sigma_deg, 12.0, 60.0);
  result.ok = true;
  return result;
}

void ImageSegmenter::configure(const PipelineSettings& settings) {
  const bool was_mog2 = m_use_mog2;
  m_seg = settings.segmentation;
  m_blob = settings.blobs;
  m_use_mog2 = m_seg.method == SegmentationMethod::BackgroundModel;
  m_use_scene = m_seg.method == SegmentationMethod::EmptyScene;
  // Squares, not discs: separable, and the masks' shapes do not need round corners.
  m_open_radius = std::max(0, m_seg.open_radius_px);
  m_close_radius = std::max(0, m_seg.close_radius_px);
  if (m_use_mog2 && (!was_mog2 || !m_mog2)) reset();
  if (m_use_mog2) {
    m_mog2->setHistory(m_seg.mog2_history);
    m_mog2->setVarThreshold(m_seg.mog2_var_threshold);
  }
  m_candidates.reserve(64);
  m_blob_label.reserve(static_cast<std::size_t>(std::max(16, m_blob.max_blobs)));
}

void ImageSegmenter::reset() {
  m_subject_area = {};
  if (m_use_mog2)
    m_mog2 = cv::createBackgroundSubtractorMOG2(m_seg.mog2_history, m_seg.mog2_var_threshold, true);
}

namespace {

// A row of the hysteresis once no later row looks at it: its joined pixels (1) become subject.
void finishJoined(unsigned char* row, int n) {
  for (int x = 0; x < n; ++x) row[x] = row[x] ? 255 : 0;
}

}  // namespace

// The subject is what differs from the empty scene; skin is looked for later, inside it only.
// Without a learned scene nothing is subject: the state the GUI shows until one is captured.
void ImageSegmenter::classifyAgainstScene(const cv::Mat& bgr) {
  if (!m_scene || !m_scene->ready() || m_scene->learned().mean.size() != bgr.size()) {
    for (int y = 0; y < m_raw.rows; ++y) std::memset(m_raw.ptr<unsigned char>(y), 0, m_raw.cols);
    return;
  }
  m_scene->estimateGain(bgr, m_subject_area);
  // Noise speckles all over the image would stretch the work box (cleanUp) to the whole
  // image: outside the box of dense blocks they are cleared here, inside the opening does.
  const cv::Rect dense = m_scene->classify(bgr, m_raw);
  for (int y = 0; y < m_raw.rows; ++y) {
    unsigned char* row = m_raw.ptr<unsigned char>(y);
    if (y < dense.y || y >= dense.y + dense.height) {
      std::memset(row, 0, m_raw.cols);
      continue;
    }
    std::memset(row, 0, dense.x);
    std::memset(row + dense.x + dense.width, 0, m_raw.cols - dense.x - dense.width);
  }
  growIntoWeak(bgr, dense);
}

// Hysteresis: the pixels within kWeakReach of the subject that pass the weaker test join it
// (and count as differing from the scene, for the skin). Skin before wood or cardboard of
// nearly its colour passes the test in most pixels but not all: noise leaves it speckled, and
// the opening then erased the hand's part there (turn-side-table's hand before the workshop's
// crate, far-lateral-reach's before the lab's boxes). Joined pixels are 1 until the end, so
// that only the test's own subject pixels (255) reach: no chain grows away from them.
void ImageSegmenter::growIntoWeak(const cv::Mat& bgr, const cv::Rect& dense) {
  constexpr int kWeakReach = 2;  // pixels: the gaps noise leaves in a marginal region
  static_assert(kWeakReach == 2, "the columns' OR below is written out for a reach of 2");
  if (dense.empty() || m_seg.scene_weak_fraction >= 1.0) return;
  const cv::Rect box =
      ((dense + cv::Size(2 * kWeakReach, 2 * kWeakReach)) - cv::Point(kWeakReach, kWeakReach)) &
      cv::Rect(0, 0, m_raw.cols, m_raw.rows);
  // Rows of the image's width with kWeakReach of zeros either side (sized once per width).
  m_reach_rows.resize(2 * static_cast<std::size_t>(m_raw.cols + 2 * kWeakReach));
  unsigned char* column = m_reach_rows.data() + kWeakReach;    // subject within reach rows
  unsigned char* near = column + m_raw.cols + 2 * kWeakReach;  // ... and columns
  const int x0 = box.x, x1 = box.x + box.width, y_end = box.y + box.height;
  std::memset(column + x0 - kWeakReach, 0, box.width + 2 * kWeakReach);
  for (int y = box.y; y < y_end; ++y) {
    std::memset(column + x0, 0, box.width);
    for (int r = std::max(box.y, y - kWeakReach); r <= std::min(y_end - 1, y + kWeakReach); ++r) {
      const unsigned char* raw = m_raw.ptr<unsigned char>(r);
      for (int x = x0; x < x1; ++x) column[x] |= raw[x] >> 7;  // 255 counts, a joined 1 does not
    }
    for (int x = x0; x < x1; ++x)
      near[x] = column[x - 2] | column[x - 1] | column[x] | column[x + 1] | column[x + 2];
    unsigned char* raw = m_raw.ptr<unsigned char>(y);
    const unsigned char* p = bgr.ptr<unsigned char>(y);
    for (int x = x0; x < x1; ++x)
      if (near[x] && !raw[x] && m_scene->passesWeakTest(p + 3 * x, x, y)) raw[x] = 1;
    if (y - kWeakReach >= box.y) finishJoined(m_raw.ptr<unsigned char>(y - kWeakReach) + x0, box.width);
  }
  for (int y = std::max(box.y, y_end - kWeakReach); y < y_end; ++y)
    finishJoined(m_raw.ptr<unsigned char>(y) + x0, box.width);
}

unsigned char ImageSegmenter::sceneCueAt(int x, int y) const {
  if (!m_use_scene || !m_frame || !m_scene || !m_scene->ready()) return 0;
  if (x < 0 || y < 0 || x >= m_frame->cols || y >= m_frame->rows) return 0;
  return m_scene->cuesOf(m_frame->ptr<unsigned char>(y) + 3 * x, x, y);
}

void ImageSegmenter::classify(const cv::Mat& bgr, const ColourClassifier& classifier) {
  m_raw.create(bgr.size(), CV_8UC1);
  m_skin.create(bgr.size(), CV_8UC1);
  if (m_use_scene) {
    classifyAgainstScene(bgr);
    cleanUp();
    return;
  }
  const unsigned char* lut = classifier.table();
  // With the background model the key bit means nothing: skin is the colour alone.
  const unsigned char skin_needs = m_use_mog2 ? 0 : ColourClassifier::kSubjectBit;
  for (int y = 0; y < bgr.rows; ++y) {
    const unsigned char* p = bgr.ptr<unsigned char>(y);
    unsigned char* subject = m_raw.ptr<unsigned char>(y);
    unsigned char* skin = m_skin.ptr<unsigned char>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      const unsigned char c = lut[((p[0] >> 3) << 10) | ((p[1] >> 3) << 5) | (p[2] >> 3)];
      subject[x] = static_cast<unsigned char>(-(c & 1));  // 255 when the subject bit is set
      skin[x] = static_cast<unsigned char>(-((c >> 1) & ((c & skin_needs) == skin_needs)));
    }
  }
  if (m_use_mog2) {
    m_mog2->apply(bgr, m_tmp, m_seg.mog2_learning_rate);
    cv::threshold(m_tmp, m_raw, 200, 255, cv::THRESH_BINARY);  // drops MOG2's shadow label (127)
  }
  cleanUp();
}

void ImageSegmenter::cleanUp() {
  // Everything after classification works inside the subject's bounding box (padded for
  // the morphology): the chroma-key background around it is empty by construction.
  const int pad = std::max(m_seg.open_radius_px, m_seg.close_radius_px) + 1;
  m_work = (cv::boundingRect(m_raw) + cv::Size(2 * pad, 2 * pad)) - cv::Point(pad, pad);
  m_work &= cv::Rect(0, 0, m_raw.cols, m_raw.rows);
  if (m_work.empty()) return;
  m_tmp.create(m_raw.size(), CV_8UC1);
  if (m_use_scene) {  // what differs from the scene, before the opening and closing change it
    m_changed.create(m_raw.size(), CV_8UC1);
    m_raw(m_work).copyTo(m_changed(m_work));
  }
  // Inside the box only, with a neutral border: the pixels around the box (of m_tmp above
  // all) are stale, and reading them once made results depend on the heap, run to run.
  cv::Mat work = m_raw(m_work), scratch = m_tmp(m_work);
  if (m_open_radius > 0) m_morphology.open(work, scratch, m_open_radius);
  if (m_close_radius > 0) m_morphology.close(work, scratch, m_close_radius);
}

// The subject is the largest component (and parts nearly as large); skin-coloured things
// elsewhere in the room do not belong to it.
void ImageSegmenter::keepSubjectComponents() {
  m_moments = {};
  m_box = {};
  m_silhouette = m_raw;  // shares the buffer; callers copy when they publish
  if (m_work.empty()) return;
  m_components.reserve(m_raw.size());
  m_components.label(m_raw(m_work));
  const int count = m_components.count();
  int largest = 0;
  for (int i = 1; i <= count; ++i) largest = std::max(largest, m_components.component(i).area);
  const double min_area =
      std::max(m_seg.min_part_fraction * largest, m_blob.min_area_fraction * m_raw.total());
  for (int i = 1; i <= count; ++i) {
    const ComponentLabeller::Component& comp = m_components.component(i);
    const cv::Rect box = comp.box();
    const int area = comp.area;
    if (area >= min_area && area > 0) {
      const cv::Point2d c = comp.centroid();
      m_moments.m00 += area;
      m_moments.m10 += area * (c.x + m_work.x);
      m_moments.m01 += area * (c.y + m_work.y);
      const cv::Rect image_box = box + m_work.tl();
      m_box = m_box.empty() ? image_box : (m_box | image_box);
      continue;
    }
    // Erase a rejected component inside its own box only: rejected parts are small.
    for (int y = box.y; y < box.y + box.height; ++y) {
      const int* l = m_components.row(y);
      unsigned char* m = m_raw.ptr<unsigned char>(y + m_work.y) + m_work.x;
      for (int x = box.x; x < box.x + box.width; ++x)
        if (l[x] == i) m[x] = 0;
    }
  }
}

// The scene model follows the room outside the subject: the padded box of this frame's
// silhouette, or of the last one found (a subject the segmentation misses for a moment must not
// be learned into the scene meanwhile).
void ImageSegmenter::updateScene(const cv::Mat& bgr) {
  if (!m_use_scene || !m_scene || !m_scene->ready() || m_scene->learned().mean.size() != bgr.size()) return;
  if (!m_box.empty()) {
    const int pad = std::max(8, bgr.cols / 40);
    m_subject_area = (m_box + cv::Size(2 * pad, 2 * pad)) - cv::Point(pad, pad);
  }
  m_scene->update(bgr, m_subject_area);
}

void ImageSegmenter::findBlobs(const cv::Mat& bgr, const ColourClassifier& classifier,
                               std::vector<SkinBlob>& blobs) {
  blobs.clear();
  m_blob_label.clear();
  if (m_box.empty()) return;
  cv::Mat skin = m_skin(m_box);
  if (m_use_scene) {
    // Skin only inside the silhouette, so wood, posters or furniture of skin colour in the
    // room are never looked at; and only where the pixel itself differs from the empty scene
    // (as the chroma key's skin needs the subject bit; the hysteresis' pixels included): the
    // closing fills gaps of the silhouette with the room, whose pale walls can pass for skin.
    const unsigned char* lut = classifier.table();
    for (int y = 0; y < m_box.height; ++y) {
      const unsigned char* p = bgr.ptr<unsigned char>(y + m_box.y) + 3 * m_box.x;
      const unsigned char* in = m_silhouette.ptr<unsigned char>(y + m_box.y) + m_box.x;
      const unsigned char* changed = m_changed.ptr<unsigned char>(y + m_box.y) + m_box.x;
      unsigned char* out = skin.ptr<unsigned char>(y);
      for (int x = 0; x < m_box.width; ++x, p += 3) {
        const unsigned char c = lut[((p[0] >> 3) << 10) | ((p[1] >> 3) << 5) | (p[2] >> 3)];
        out[x] = (c & ColourClassifier::kSkinBit) && in[x] && changed[x] ? 255 : 0;
      }
    }
  } else {
    cv::bitwise_and(skin, m_silhouette(m_box), skin);
  }
  m_components.label(skin);
  const int count = m_components.count();
  const double min_area = std::max(4.0, m_blob.min_area_fraction * m_raw.total());
  m_candidates.clear();
  for (int i = 1; i <= count; ++i) {
    const int area = m_components.component(i).area;
    if (area >= min_area) m_candidates.push_back({i, area});
  }
  // Equal areas in raster order: the order must not depend on the sort's implementation.
  std::sort(m_candidates.begin(), m_candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.area != b.area ? a.area > b.area : a.label < b.label;
  });
  const std::size_t keep =
      std::min<std::size_t>(m_candidates.size(), static_cast<std::size_t>(m_blob.max_blobs));
  for (std::size_t k = 0; k < keep; ++k) {
    const int i = m_candidates[k].label;
    const ComponentLabeller::Component& comp = m_components.component(i);
    const cv::Rect box = comp.box();
    const double cx = comp.centroid().x, cy = comp.centroid().y;
    // Central second moments over the blob's own box.
    double sxx = 0, sxy = 0, syy = 0;
    for (int y = box.y; y < box.y + box.height; ++y) {
      const int* l = m_components.row(y);
      const double dy = y - cy;
      for (int x = box.x; x < box.x + box.width; ++x)
        if (l[x] == i) {
          const double dx = x - cx;
          sxx += dx * dx;
          sxy += dx * dy;
          syy += dy * dy;
        }
    }
    const double n = comp.area;
    sxx /= n;
    sxy /= n;
    syy /= n;
    const double tr = 0.5 * (sxx + syy);
    const double disc = std::sqrt(std::max(0.0, 0.25 * (sxx - syy) * (sxx - syy) + sxy * sxy));
    const double l1 = tr + disc, l2 = std::max(0.0, tr - disc);
    const double angle = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
    SkinBlob blob;
    blob.centroid = cv::Point2d(cx + m_box.x, cy + m_box.y);
    blob.area_px = n;
    // A uniform ellipse of semi-axes a, b has variances a^2/4 and b^2/4: full axes 4 sigma.
    blob.ellipse = cv::RotatedRect(
        cv::Point2f(static_cast<float>(blob.centroid.x), static_cast<float>(blob.centroid.y)),
        cv::Size2f(static_cast<float>(4.0 * std::sqrt(l1)), static_cast<float>(4.0 * std::sqrt(l2))),
        static_cast<float>(angle * 180.0 / kPi));
    blob.bbox = box + m_box.tl();
    if (m_use_scene) blob.camouflaged = camouflagedSides(m_components, i, m_box.tl(), bgr, *m_scene);
    blob.cut = static_cast<std::uint8_t>((blob.bbox.x <= 0 ? SkinBlob::kCutLeft : 0) |
                                         (blob.bbox.br().x >= bgr.cols ? SkinBlob::kCutRight : 0) |
                                         (blob.bbox.y <= 0 ? SkinBlob::kCutTop : 0) |
                                         (blob.bbox.br().y >= bgr.rows ? SkinBlob::kCutBottom : 0));
    blobs.push_back(blob);
    m_blob_label.push_back(i);
  }
}

namespace {

// Centroid, area and 4-sigma moment ellipse from pixel sums (image coordinates).
void partFromSums(double n, double sx, double sy, double sxx, double sxy, double syy, SkinBlob& part) {
  part = SkinBlob{};
  if (n <= 0.0) return;
  const double cx = sx / n, cy = sy / n;
  const double vxx = std::max(0.0, sxx / n - cx * cx), vyy = std::max(0.0, syy / n - cy * cy);
  const double vxy = sxy / n - cx * cy;
  const double tr = 0.5 * (vxx + vyy);
  const double disc = std::sqrt(std::max(0.0, 0.25 * (vxx - vyy) * (vxx - vyy) + vxy * vxy));
  const double l1 = tr + disc, l2 = std::max(0.0, tr - disc);
  const double angle = 0.5 * std::atan2(2.0 * vxy, vxx - vyy);
  part.centroid = cv::Point2d(cx, cy);
  part.area_px = n;
  part.ellipse = cv::RotatedRect(
      cv::Point2f(static_cast<float>(cx), static_cast<float>(cy)),
      cv::Size2f(static_cast<float>(4.0 * std::sqrt(l1)), static_cast<float>(4.0 * std::sqrt(l2))),
      static_cast<float>(angle * 180.0 / kPi));
}

}  // namespace

void ImageSegmenter::splitBlob(int blob, int count, const cv::Point2d* seeds, const double* radius,
                               SkinBlob* parts) const {
  constexpr int kMaxParts = 3;
  constexpr int kRounds = 4;  // the seeds settle within a few pixels in two or three
  count = std::clamp(count, 0, kMaxParts);
  for (int k = 0; k < count; ++k) parts[k] = SkinBlob{};
  if (blob < 0 || blob >= static_cast<int>(m_blob_label.size()) || count == 0) return;
  const int label = m_blob_label[static_cast<std::size_t>(blob)];
  // The blob's box in the skin labels' frame (the silhouette box).
  std::array<cv::Point2d, kMaxParts> seed{};
  std::array<double, kMaxParts> inv_r2{};
  for (int k = 0; k < count; ++k) {
    seed[k] = seeds[k] - cv::Point2d(m_box.x, m_box.y);
    inv_r2[k] = 1.0 / std::max(1.0, radius[k] * radius[k]);
  }
  const ComponentLabeller::Component& comp = m_components.component(label);
  std::array<double, kMaxParts> n{}, sx{}, sy{}, sxx{}, sxy{}, syy{};
  for (int round = 0; round < kRounds; ++round) {
    n = {}, sx = {}, sy = {}, sxx = {}, sxy = {}, syy = {};
    for (int y = comp.y0; y <= comp.y1; ++y) {
      const int* l = m_components.row(y);
      for (int x = comp.x0; x <= comp.x1; ++x) {
        if (l[x] != label) continue;
        int best = 0;
        double best_d = std::numeric_limits<double>::infinity();
        for (int k = 0; k < count; ++k) {
          const double dx = x - seed[k].x, dy = y - seed[k].y;
          const double d = (dx * dx + dy * dy) * inv_r2[k];
          if (d < best_d) {
            best_d = d;
            best = k;
          }
        }
        n[best] += 1.0;
        sx[best] += x;
        sy[best] += y;
        if (round + 1 == kRounds) {
          sxx[best] += double(x) * x;
          sxy[best] += double(x) * y;
          syy[best] += double(y) * y;
        }
      }
    }
    for (int k = 0; k < count; ++k)
      if (n[k] > 0.0) seed[k] = cv::Point2d(sx[k] / n[k], sy[k] / n[k]);
  }
  const double ox = m_box.x, oy = m_box.y;
  for (int k = 0; k < count; ++k) {
    // Back to image coordinates: shift the sums by the box origin.
    const double N = n[k];
    const double Sx = sx[k] + N * ox, Sy = sy[k] + N * oy;
    const double Sxx = sxx[k] + 2.0 * ox * sx[k] + N * ox * ox;
    const double Syy = syy[k] + 2.0 * oy * sy[k] + N * oy * oy;
    const double Sxy = sxy[k] + ox * sy[k] + oy * sx[k] + N * ox * oy;
    partFromSums(N, Sx, Sy, Sxx, Sxy, Syy, parts[k]);
    parts[k].bbox = comp.box() + m_box.tl();
  }
}

double ImageSegmenter::reachAlong(int blob, const cv::Point2d& from, const cv::Point2d& u,
                                  bool& at_border) const {
  at_border = false;
  if (blob < 0 || blob >= static_cast<int>(m_blob_label.size()))
    return -std::numeric_limits<double>::infinity();
  const int label = m_blob_label[static_cast<std::size_t>(blob)];
  const ComponentLabeller::Component& comp = m_components.component(label);
  const cv::Point2d origin = from - cv::Point2d(m_box.x, m_box.y);
  double reach = -std::numeric_limits<double>::infinity();
  for (int y = comp.y0; y <= comp.y1; ++y) {
    const int* l = m_components.row(y);
    for (int x = comp.x0; x <= comp.x1; ++x)
      if (l[x] == label) reach = std::max(reach, (x - origin.x) * u.x + (y - origin.y) * u.y);
  }
  // Second pass: is any pixel that far on the image border?
  for (int y = comp.y0; y <= comp.y1 && !at_border; ++y) {
    const int* l = m_components.row(y);
    const int image_y = y + m_box.y;
    for (int x = comp.x0; x <= comp.x1; ++x) {
      if (l[x] != label || (x - origin.x) * u.x + (y - origin.y) * u.y < reach - 1.0) continue;
      const int image_x = x + m_box.x;
      if (image_x <= 0 || image_y <= 0 || image_x + 1 >= m_image_size.width ||
          image_y + 1 >= m_image_size.height) {
        at_border = true;
        break;
      }
    }
  }
  return reach;
}

void ImageSegmenter::process(const cv::Mat& bgr, const ColourClassifier& classifier,
                             std::vector<SkinBlob>& blobs) {
  m_frame = &bgr;
  m_image_size = bgr.size();
  classify(bgr, classifier);
  keepSubjectComponents();
  updateScene(bgr);
  findBlobs(bgr, classifier, blobs);
}

}  // namespace reachlab::pipeline
