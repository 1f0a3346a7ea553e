// The empty-scene model (scene_background.h): learning, the shadow-aware colour test, the
// global gain, the masked slow update and the capture of a running pipeline, on small images
// whose answer is known pixel by pixel.
#include <gtest/gtest.h>

#include <opencv2/core.hpp>
#include <random>

#include "reachlab/pipeline/vision/scene_background.h"

namespace reachlab::pipeline {
namespace {

const cv::Size kSize(64, 48);

// A textured scene: colour bands, so every test sees several model colours.
cv::Mat scene() {
  cv::Mat img(kSize, CV_8UC3);
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x) {
      const int band = (x / 16 + y / 12) % 4;
      static const cv::Vec3b colours[4] = {{190, 205, 210}, {70, 110, 160}, {150, 155, 160}, {60, 140, 90}};
      img.at<cv::Vec3b>(y, x) = colours[band];
    }
  return img;
}

cv::Mat noisy(const cv::Mat& img, double sigma, std::mt19937& rng) {
  std::normal_distribution<double> n(0.0, sigma);
  cv::Mat out = img.clone();
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x)
      for (int c = 0; c < 3; ++c)
        out.at<cv::Vec3b>(y, x)[c] = cv::saturate_cast<uchar>(img.at<cv::Vec3b>(y, x)[c] + n(rng));
  return out;
}

cv::Mat scaled(const cv::Mat& img, double gain) {
  cv::Mat out;
  img.convertTo(out, -1, gain, 0.0);
  return out;
}

StereoBackground learned(double sigma, int frames = 30) {
  std::mt19937 rng(5);
  BackgroundLearner learner;
  learner.start(kSize);
  std::string error;
  const cv::Mat base = scene();
  for (int i = 0; i < frames; ++i)
    EXPECT_TRUE(learner.add(noisy(base, sigma, rng), noisy(base, sigma, rng), error));
  StereoBackground bg;
  EXPECT_TRUE(learner.finish(bg).ok);
  return bg;
}

SceneBackgroundModel modelOf(const StereoBackground& bg, const SegmentationSettings& settings = {}) {
  SceneBackgroundModel model;
  model.configure(settings);
  model.setLearned(bg.views[0]);
  return model;
}

int subjectPixels(const cv::Mat& mask, const cv::Rect& area) {
  return cv::countNonZero(mask(area));
}

TEST(BackgroundLearner, MeanAndSpreadOfNoisyFrames) {
  const StereoBackground bg = learned(3.0, 60);
  ASSERT_EQ(checkStereoBackground(bg, kSize), "");
  EXPECT_EQ(bg.frames, 60);
  const cv::Mat base = scene();
  double worst_mean = 0.0, spread_sum = 0.0;
  for (int y = 0; y < kSize.height; ++y)
    for (int x = 0; x < kSize.width; ++x) {
      for (int c = 0; c < 3; ++c)
        worst_mean =
            std::max(worst_mean, std::abs(static_cast<double>(bg.views[0].mean.at<cv::Vec3f>(y, x)[c]) -
                                          base.at<cv::Vec3b>(y, x)[c]));
      spread_sum += bg.views[1].spread.at<float>(y, x);
    }
  EXPECT_LT(worst_mean, 2.0);  // 3 / sqrt(60) per pixel, a few sigma at most
  EXPECT_NEAR(spread_sum / kSize.area(), 3.0, 0.3);
}

TEST(BackgroundLearner, RefusesOtherSizesAndFinishingEmpty) {
  BackgroundLearner learner;
  learner.start(kSize);
  StereoBackground bg;
  const ModelFitResult none = learner.finish(bg);
  EXPECT_FALSE(none.ok);
  EXPECT_NE(none.error.find("no frame"), std::string::npos);
  std::string error;
  EXPECT_FALSE(learner.add(cv::Mat(10, 10, CV_8UC3), scene(), error));
  EXPECT_NE(error.find("left"), std::string::npos) << error;
  EXPECT_FALSE(learner.add(scene(), cv::Mat(kSize, CV_8UC1), error));
  EXPECT_NE(error.find("right"), std::string::npos) << error;
}

TEST(CheckStereoBackground, NamesTheViewAndTheProblem) {
  StereoBackground bg = learned(2.0, 3);
  EXPECT_NE(checkStereoBackground(bg, {32, 24}).find("left view is 64x48"), std::string::npos);
  bg.views[1].spread.at<float>(3, 4) = -1.0f;
  EXPECT_NE(checkStereoBackground(bg, kSize).find("right spread"), std::string::npos);
  bg.views[1].mean.release();
  EXPECT_NE(checkStereoBackground(bg, kSize).find("right mean"), std::string::npos);
}

TEST(SceneBackgroundModel, TheSceneItsShadowsAndHighlightsAreNotSubject) {
  SceneBackgroundModel model = modelOf(learned(2.0));
  std::mt19937 rng(7);
  cv::Mat frame = noisy(scene(), 2.0, rng);
  cv::Mat mask(kSize, CV_8UC1);
  model.classify(frame, mask);
  EXPECT_LE(cv::countNonZero(mask), kSize.area() / 500);  // noise outliers only
  // A soft shadow (60 % of the light) and a highlight (125 %) keep the colour's direction.
  const cv::Rect shadow(0, 0, 32, 48), highlight(32, 0, 32, 48);
  cv::Mat lit = frame.clone();
  scaled(frame(shadow), 0.6).copyTo(lit(shadow));
  scaled(frame(highlight), 1.25).copyTo(lit(highlight));
  model.classify(lit, mask);
  EXPECT_LE(cv::countNonZero(mask), kSize.area() / 200);
}

TEST(SceneBackgroundModel, OtherColoursAndDarkClothesAreSubject) {
  SceneBackgroundModel model = modelOf(learned(2.0));
  cv::Mat frame = scene();
  const cv::Rect shirt(8, 8, 20, 20), trousers(36, 20, 20, 20);
  frame(shirt).setTo(cv::Scalar(150, 70, 45));    // blue shirt on every band
  frame(trousers).setTo(cv::Scalar(60, 52, 50));  // dark grey: a shadow would not be this dark
  cv::Mat mask(kSize, CV_8UC1);
  model.estimateGain(frame, {});
  model.classify(frame, mask);
  EXPECT_EQ(subjectPixels(mask, shirt), shirt.area());
  EXPECT_EQ(subjectPixels(mask, trousers), trousers.area());
  const cv::Point inside(10, 10);
  EXPECT_TRUE(model.isSubject(frame.ptr<unsigned char>(inside.y) + 3 * inside.x, inside.x, inside.y));
  EXPECT_FALSE(model.isSubject(frame.ptr<unsigned char>(2) + 3 * 60, 60, 2));
}

TEST(SceneBackgroundModel, GlobalLightChangesAreTheGainAndLeaveShadowsBackground) {
  SceneBackgroundModel model = modelOf(learned(2.0));
  std::mt19937 rng(8);
  for (const double light : {0.7, 1.3}) {
    cv::Mat frame = scaled(noisy(scene(), 2.0, rng), light);
    const cv::Rect person(20, 10, 16, 30), shadow(48, 0, 16, 48);
    frame(person).setTo(cv::Scalar(150, 70, 45));
    scaled(frame(shadow), 0.6).copyTo(frame(shadow));  // the person's shadow in the new light
    // The person's box is excluded from the estimate; the shadow is a third of the rest.
    EXPECT_NEAR(model.estimateGain(frame, person), light, 0.03 * light);
    cv::Mat mask(kSize, CV_8UC1);
    model.classify(frame, mask);
    EXPECT_EQ(subjectPixels(mask, person), person.area()) << light;
    EXPECT_LE(subjectPixels(mask, shadow), shadow.area() / 100) << light;
    EXPECT_LE(cv::countNonZero(mask) - person.area(), kSize.area() / 100) << light;
  }
}

// classify works 16 pixels at a time where it can: every pixel of random scenes, frames and
// gains, at a width that leaves a tail, gets the answer of the one-pixel test.
TEST(SceneBackgroundModel, ClassifyAgreesWithThePixelTestEverywhere) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> byte(0, 255);
  const cv::Size size(53, 17);
  auto random = [&] {
    cv::Mat img(size, CV_8UC3);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < 3 * size.width; ++x) img.ptr<uchar>(y)[x] = static_cast<uchar>(byte(rng));
    return img;
  };
  BackgroundImage learned;
  random().convertTo(learned.mean, CV_32FC3);
  learned.spread = cv::Mat(size, CV_32FC1, cv::Scalar(3.0));
  SceneBackgroundModel model;
  model.setLearned(learned);
  for (int trial = 0; trial < 20; ++trial) {
    cv::Mat frame = random();
    if (trial % 2) {  // half the frames: the scene under another light, mostly background
      learned.mean.convertTo(frame, CV_8UC3, 0.5 + 0.05 * trial);
    }
    model.estimateGain(frame, {});
    cv::Mat mask(size, CV_8UC1);
    model.classify(frame, mask);
    for (int y = 0; y < size.height; ++y)
      for (int x = 0; x < size.width; ++x) {
        const uchar* p = frame.ptr<uchar>(y) + 3 * x;
        ASSERT_EQ(mask.at<uchar>(y, x) != 0, model.isSubject(p, x, y))
            << "trial " << trial << " at " << x << "," << y;
        const uchar cues = model.cuesOf(p, x, y);
        ASSERT_EQ((cues & SceneBackgroundModel::kSubjectCue) != 0, model.isSubject(p, x, y));
        if (cues & SceneBackgroundModel::kSubjectCue) {
          ASSERT_TRUE(cues & SceneBackgroundModel::kWeak);
        }
        ASSERT_EQ(model.passesWeakTest(p, x, y), (cues & SceneBackgroundModel::kWeak) != 0);
      }
  }
}

// Something of the scene's colour but darker in front of it is the scene in shadow to the test:
// not subject, but shaded in its cues (where vision looks for a bowed head's hair), as a real
// shadow is; the lit scene is neither, the subject is the subject.
TEST(SceneBackgroundModel, DarkerInTheScenesColourIsShadedNotSubject) {
  SceneBackgroundModel model = modelOf(learned(2.0));
  std::mt19937 rng(9);
  cv::Mat frame = noisy(scene(), 2.0, rng);
  const cv::Rect hair(4, 4, 8, 8), shadow(20, 4, 8, 8), shirt(36, 4, 8, 8);
  scaled(frame(hair), 0.6).copyTo(frame(hair));
  scaled(frame(shadow), 0.75).copyTo(frame(shadow));
  frame(shirt).setTo(cv::Scalar(150, 70, 45));
  model.estimateGain(frame, {});
  const auto count = [&](const cv::Rect& r, uchar cue) {
    int n = 0;
    for (int y = r.y; y < r.y + r.height; ++y)
      for (int x = r.x; x < r.x + r.width; ++x)
        n += (model.cuesOf(frame.ptr<uchar>(y) + 3 * x, x, y) & cue) != 0;
    return n;
  };
  const cv::Rect all(0, 0, kSize.width, kSize.height);
  EXPECT_EQ(count(hair, SceneBackgroundModel::kSubjectCue), 0);
  EXPECT_EQ(count(hair, SceneBackgroundModel::kShaded), hair.area());
  EXPECT_EQ(count(shadow, SceneBackgroundModel::kShaded), shadow.area());
  EXPECT_EQ(count(shirt, SceneBackgroundModel::kSubjectCue), shirt.area());
  EXPECT_EQ(count(shirt, SceneBackgroundModel::kShaded), 0);
  EXPECT_LE(count(all, SceneBackgroundModel::kShaded) - hair.area() - shadow.area(), kSize.area() / 500);
}

// The hysteresis' weaker test (scene_weak_fraction of the chroma fraction and of the highlight's
// excess) passes what differs a little less than the test wants: skin a little nearer the colour
// of the cardboard behind it, a highlight somewhat too bright; at 1 it is the test itself.
TEST(SceneBackgroundModel, TheWeakerTestPassesWhatIsNearlySubject) {
  BackgroundImage card;
  card.mean = cv::Mat(kSize, CV_32FC3, cv::Scalar(80, 132, 175));  // the lab's cardboard
  card.spread = cv::Mat(kSize, CV_32FC1, cv::Scalar(2.0));
  for (const double weak : {0.5, 1.0}) {
    SegmentationSettings settings;
    settings.scene_weak_fraction = weak;
    SceneBackgroundModel model;
    model.configure(settings);
    model.setLearned(card);
    const unsigned char skin[3] = {117, 145, 196};      // colour distortion 26 grey levels, the bound 23
    const unsigned char nearly[3] = {108, 146, 195};    // 18: over the weaker test's 13
    const unsigned char brighter[3] = {100, 165, 219};  // 1.25 times as bright, the bound 1.35
    const unsigned char card_pixel[3] = {81, 131, 176};
    EXPECT_TRUE(model.isSubject(skin, 3, 3));
    EXPECT_TRUE(model.passesWeakTest(skin, 3, 3));
    EXPECT_FALSE(model.isSubject(nearly, 3, 3));
    EXPECT_FALSE(model.isSubject(brighter, 3, 3));
    EXPECT_EQ(model.passesWeakTest(nearly, 3, 3), weak < 1.0) << weak;
    EXPECT_EQ(model.passesWeakTest(brighter, 3, 3), weak < 1.0) << weak;
    EXPECT_FALSE(model.passesWeakTest(card_pixel, 3, 3));
  }
}

TEST(SceneBackgroundModel, TooFewSceneSamplesKeepTheLastGain) {
  SceneBackgroundModel model = modelOf(learned(2.0));
  cv::Mat frame = scaled(scene(), 0.8);
  EXPECT_NEAR(model.estimateGain(frame, {}), 0.8, 0.03);
  cv::Mat covered(kSize, CV_8UC3, cv::Scalar(150, 70, 45));  // the whole view is someone's shirt
  EXPECT_NEAR(model.estimateGain(covered, {}), 0.8, 0.03);
}

TEST(SceneBackgroundModel, UpdateFollowsTheSceneButNeverUnderTheSubject) {
  SegmentationSettings settings;
  settings.scene_update_rate = 0.05;
  SceneBackgroundModel model = modelOf(learned(2.0), settings);
  // A poster put up outside the subject's box, and a subject who never moves.
  const cv::Rect person(20, 10, 16, 30), poster(44, 4, 16, 16);
  cv::Mat frame = scene();
  frame(person).setTo(cv::Scalar(150, 70, 45));
  frame(poster).setTo(cv::Scalar(40, 40, 200));
  cv::Mat mask(kSize, CV_8UC1);
  for (int i = 0; i < 2000; ++i) {
    model.estimateGain(frame, person);
    model.update(frame, person);
  }
  model.classify(frame, mask);
  EXPECT_EQ(subjectPixels(mask, person), person.area());  // still there after a minute
  EXPECT_EQ(subjectPixels(mask, poster), 0);              // the poster became the scene
  // restore() forgets what the update followed.
  model.restore();
  model.classify(frame, mask);
  EXPECT_EQ(subjectPixels(mask, poster), poster.area());
}

TEST(SceneBackgroundModel, ShadowsAreNotLearned) {
  SegmentationSettings settings;
  settings.scene_update_rate = 0.05;
  SceneBackgroundModel model = modelOf(learned(2.0), settings);
  cv::Mat frame = scene();
  const cv::Rect shadow(0, 0, 30, 48);
  scaled(frame(shadow), 0.6).copyTo(frame(shadow));
  for (int i = 0; i < 400; ++i) model.update(frame, {});
  // When whoever cast it leaves, the lit floor is not a ghost.
  cv::Mat mask(kSize, CV_8UC1);
  model.classify(scene(), mask);
  EXPECT_LE(cv::countNonZero(mask), kSize.area() / 500);
}

TEST(StereoSceneModel, CaptureLearnsTheNextFramesThenReports) {
  StereoSceneModel scene_model;
  EXPECT_FALSE(scene_model.ready());
  int calls = 0;
  ModelFitResult outcome;
  int frames = 0;
  scene_model.startCapture(kSize, 3, [&](const ModelFitResult& fit, const StereoBackground& bg) {
    ++calls;
    outcome = fit;
    frames = bg.frames;
  });
  EXPECT_TRUE(scene_model.capturing());
  const cv::Mat img = scene();
  scene_model.captureFrame(img, img);
  scene_model.captureFrame(img, img);
  EXPECT_EQ(calls, 0);
  EXPECT_FALSE(scene_model.ready());
  scene_model.captureFrame(img, img);
  EXPECT_EQ(calls, 1);
  EXPECT_TRUE(outcome.ok) << outcome.error;
  EXPECT_EQ(frames, 3);
  EXPECT_TRUE(scene_model.ready());
  EXPECT_FALSE(scene_model.capturing());
  EXPECT_TRUE(scene_model.view(1).ready());
  EXPECT_THROW(scene_model.startCapture(kSize, 0, {}), std::invalid_argument);
}

TEST(StereoSceneModel, CaptureOfWrongImagesFailsWithTheReason) {
  StereoSceneModel scene_model;
  ModelFitResult outcome;
  scene_model.startCapture(kSize, 5,
                           [&](const ModelFitResult& fit, const StereoBackground&) { outcome = fit; });
  scene_model.captureFrame(cv::Mat(8, 8, CV_8UC3), cv::Mat(8, 8, CV_8UC3));
  EXPECT_FALSE(outcome.ok);
  EXPECT_NE(outcome.error.find("64x48"), std::string::npos) << outcome.error;
  EXPECT_FALSE(scene_model.capturing());
  EXPECT_FALSE(scene_model.ready());
  EXPECT_THROW(scene_model.set(learned(2.0, 2), {32, 32}), std::invalid_argument);
}

}  // namespace
}  // namespace reachlab::pipeline
