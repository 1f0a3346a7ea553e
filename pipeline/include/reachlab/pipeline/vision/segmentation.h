// Per-image segmentation for vision: silhouette (chroma key, a learned model of the empty scene
// or the MOG2 background model), skin pixels inside it, and skin blobs with centroid, area and
// moment ellipse. Paper §4 steps 1-3.
#pragma once

#include <cstdint>
#include <opencv2/core.hpp>
#include <opencv2/video/background_segm.hpp>
#include <string>
#include <vector>

#include "reachlab/pipeline/settings/pipeline_settings.h"
#include "reachlab/pipeline/vision/model_fit.h"
#include "reachlab/pipeline/vision/scene_background.h"
#include "reachlab/pipeline/vision/vision_result.h"

namespace reachlab::pipeline {

// BGR -> {background, subject, skin} decided once per colour: a 32x32x32 lookup table over
// the top five bits of each channel, rebuilt when the settings change, so per-pixel work
// is one table read.
class ColourClassifier {
 public:
  static constexpr unsigned char kSubjectBit = 1;  // not the chroma-key colour
  static constexpr unsigned char kSkinBit = 2;     // inside the skin model

  ColourClassifier();
  void configure(const SegmentationSettings& segmentation, const SkinSettings& skin);
  unsigned char classOf(const cv::Vec3b& bgr) const { return m_lut[indexOf(bgr[0], bgr[1], bgr[2])]; }
  static int indexOf(int b, int g, int r) { return ((b >> 3) << 10) | ((g >> 3) << 5) | (r >> 3); }
  const unsigned char* table() const { return m_lut.data(); }

 private:
  std::vector<unsigned char> m_lut;
};

// Skin model from operator-selected pixels: `bgr` an 8-bit BGR image, `selection` a CV_8U mask
// of the same size (non-zero = skin sample). Fits mean and covariance of the rg chromaticity
// into `skin` (covariance regularised so a uniform patch still gives a usable model). Needs
// at least 20 bright-enough samples; otherwise `skin` is unchanged and the result says why.
ModelFitResult trainSkinModel(const cv::Mat& bgr, const cv::Mat& selection, SkinSettings& skin);
// Key colour from background frames (no subject in view, or `masks` of the background
// region, may be empty): the circular mean hue of the saturated pixels and a tolerance of
// 3 standard deviations (at least 12 degrees) into `segmentation`.
ModelFitResult learnChromaKey(const std::vector<cv::Mat>& background_frames,
                              SegmentationSettings& segmentation);

// Image moments of a silhouette: m00 (pixels) and the centroid.
struct SilhouetteMoments {
  double m00 = 0.0, m10 = 0.0, m01 = 0.0;
  bool found() const { return m00 > 0.0; }
  cv::Point2d centroid() const { return {m10 / m00, m01 / m00}; }
};

// 8-connected components of a binary image (non-zero = set) with their area, box and sums of
// coordinates, into buffers sized once per image size. OpenCV's connectedComponentsWithStats
// allocates its work arrays and output rows on every call; this runs on every frame.
class ComponentLabeller {
 public:
  struct Component {
    int area = 0;
    int x0 = 0, y0 = 0, x1 = 0, y1 = 0;  // inclusive bounding box
    std::int64_t sum_x = 0, sum_y = 0;
    cv::Rect box() const { return {x0, y0, x1 - x0 + 1, y1 - y0 + 1}; }
    cv::Point2d centroid() const { return {double(sum_x) / area, double(sum_y) / area}; }
  };
  // Sizes the buffers for images up to `size` (allocates only when it grows).
  void reserve(cv::Size size);
  // Labels `mask` (CV_8UC1, at most the reserved size): labels 1..count() in raster order of
  // each component's first pixel, 0 = background.
  void label(const cv::Mat& mask);
  int count() const { return m_count; }
  const Component& component(int label) const { return m_components[static_cast<std::size_t>(label)]; }
  const int* row(int y) const { return m_labels.data() + static_cast<std::size_t>(y) * m_stride; }

 private:
  int find(int i);
  std::vector<int> m_labels, m_parent;
  std::vector<Component> m_components;
  int m_stride = 0, m_count = 0;
};

// Binary opening and closing by a (2r+1)^2 square inside a box of an image, separably with
// running counts; the border is neutral (outside the box never erodes nor dilates), as
// OpenCV's BORDER_CONSTANT with its default morphology border value and BORDER_ISOLATED, which
// this replaces: cv::morphologyEx builds (allocates) a filter engine on every call.
class BinaryMorphology {
 public:
  void reserve(cv::Size size);
  // In place on `image` (CV_8UC1, 0/255), using `scratch` (same size and type) in between.
  void open(cv::Mat& image, cv::Mat& scratch, int radius);
  void close(cv::Mat& image, cv::Mat& scratch, int radius);

 private:
  void rows(cv::Mat& image, int radius, bool erode);
  void columns(const cv::Mat& src, cv::Mat& dst, int radius, bool erode);
  std::vector<int> m_prefix, m_counts;
};

// One image: silhouette mask, skin blobs, moments. Owns its buffers (reused from frame to
// frame: no allocation after the first frame of a given size, except in OpenCV internals of
// the MOG2 fallback).
class ImageSegmenter {
 public:
  void configure(const PipelineSettings& settings);
  // The empty-scene model the EmptyScene method classifies against and updates (not owned;
  // null or not ready: that method finds no silhouette).
  void setSceneModel(SceneBackgroundModel* model) { m_scene = model; }
  // `bgr` CV_8UC3. Fills `blobs` (largest first, at most max_blobs, cleared first).
  void process(const cv::Mat& bgr, const ColourClassifier& classifier, std::vector<SkinBlob>& blobs);
  void reset();  // forgets the background model

  const cv::Mat& silhouette() const { return m_silhouette; }  // CV_8U, 255 = subject
  const cv::Mat& skin() const { return m_skin; }              // CV_8U, 255 = skin inside the silhouette box
  // With the EmptyScene method, what the empty-scene test sees in pixel (x, y) of the image of
  // the last process() (SceneBackgroundModel::cuesOf), while that image lives (until
  // releaseFrame()); 0 with the other methods, outside the image or after releaseFrame().
  unsigned char sceneCueAt(int x, int y) const;
  void releaseFrame() { m_frame = nullptr; }
  cv::Rect silhouetteBox() const { return m_box; }
  const SilhouetteMoments& moments() const { return m_moments; }

  // Splits blob `blob` (an index into the blobs of the last process()) among `count` (1..3)
  // effectors that share it (hands together, a hand over the face): each pixel goes to the
  // seed of least (|x - seed| / radius)^2 (a power diagram, so a small hand beside the large
  // face is not cut at the midpoint), then each seed moves to its part's centroid; a few
  // rounds of this k-means. `parts[k]` gets centroid, area, moment ellipse and box of part k
  // (area 0: the part came out empty). `seeds` start at the effectors' predicted positions,
  // `radius` from their expected areas. No allocation.
  void splitBlob(int blob, int count, const cv::Point2d* seeds, const double* radius, SkinBlob* parts) const;
  // How far blob `blob` (an index into the blobs of the last process()) reaches from `from`
  // along the unit image direction `u`, pixels: the largest (p - from).u over its pixels, and
  // into `at_border` whether a pixel that far (within one pixel) lies on the image's border.
  // -infinity for an index out of range. No allocation.
  double reachAlong(int blob, const cv::Point2d& from, const cv::Point2d& u, bool& at_border) const;

 private:
  void classify(const cv::Mat& bgr, const ColourClassifier& classifier);
  void classifyAgainstScene(const cv::Mat& bgr);
  void growIntoWeak(const cv::Mat& bgr, const cv::Rect& dense);
  void cleanUp();
  void keepSubjectComponents();
  void updateScene(const cv::Mat& bgr);
  void findBlobs(const cv::Mat& bgr, const ColourClassifier& classifier, std::vector<SkinBlob>& blobs);

  SegmentationSettings m_seg;
  BlobSettings m_blob;
  bool m_use_mog2 = false;
  bool m_use_scene = false;
  cv::Ptr<cv::BackgroundSubtractorMOG2> m_mog2;
  SceneBackgroundModel* m_scene = nullptr;
  cv::Rect m_subject_area;  // the last silhouette box found, padded: the scene model's blind spot
  cv::Mat m_raw, m_skin, m_tmp, m_silhouette;
  cv::Mat m_changed;                        // EmptyScene: the subject before the opening and closing
  const cv::Mat* m_frame = nullptr;         // the image of the last process(), until releaseFrame()
  std::vector<unsigned char> m_reach_rows;  // growIntoWeak's two rows
  ComponentLabeller m_components;           // the silhouette's, then the skin's (one at a time)
  BinaryMorphology m_morphology;
  int m_open_radius = 0, m_close_radius = 0;
  cv::Rect m_box;
  cv::Size m_image_size;  // of the last process()
  cv::Rect m_work;        // padded bounding box of the raw subject mask
  SilhouetteMoments m_moments;
  struct Candidate {
    int label;
    int area;
  };
  std::vector<Candidate> m_candidates;
  std::vector<int> m_blob_label;  // skin component label of each blob of the last process()
};

}  // namespace reachlab::pipeline
