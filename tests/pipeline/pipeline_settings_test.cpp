#include "reachlab/pipeline/settings/pipeline_settings.h"

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

namespace reachlab::pipeline {
namespace {

TEST(PipelineSettings, JsonRoundTripKeepsEveryField) {
  PipelineSettings s;
  s.segmentation.method = SegmentationMethod::BackgroundModel;
  s.segmentation.key_hue_deg = 101.5;
  s.skin.mean_rg = {0.5, 0.3};
  s.blobs.max_blobs = 6;
  s.tracking2d.merge_area_ratio = 1.7;
  s.tracking3d.lost_after_frames = 17;
  s.wrists.use_major_axis = false;
  s.cog.enabled = false;
  s.cog.area_correction = false;
  s.cog.depth_correction = false;
  s.solvers.mode = SolverMode::Numeric;
  s.hips.enabled = false;
  s.hips.rows = 12;
  s.hips.arm_clearance_m = 0.04;
  s.hips.hold_frames = 2;
  const PipelineSettings r = settingsFromJson(settingsToJson(s));
  EXPECT_EQ(settingsToJson(r), settingsToJson(s));
  EXPECT_EQ(r.segmentation.method, SegmentationMethod::BackgroundModel);
  EXPECT_EQ(r.tracking3d.lost_after_frames, 17);
  EXPECT_EQ(r.solvers.mode, SolverMode::Numeric);
  EXPECT_FALSE(r.wrists.use_major_axis);
  EXPECT_FALSE(r.cog.area_correction);
  EXPECT_FALSE(r.cog.depth_correction);
  EXPECT_FALSE(r.hips.enabled);
  EXPECT_EQ(r.hips.rows, 12);
  EXPECT_DOUBLE_EQ(r.hips.arm_clearance_m, 0.04);
  EXPECT_EQ(r.hips.hold_frames, 2);
}

// Settings recorded before the CoG's depth correction existed have a "cog" without it: they are
// read as they ran, without it; a file without "cog" at all takes the default (on).
TEST(PipelineSettings, ACogWithoutDepthCorrectionIsReadAsRecordedWithoutIt) {
  EXPECT_FALSE(
      settingsFromJson(R"({"cog": {"enabled": true, "area_correction": true}})").cog.depth_correction);
  EXPECT_TRUE(settingsFromJson(R"({"cog": {"depth_correction": true}})").cog.depth_correction);
  EXPECT_TRUE(settingsFromJson("{}").cog.depth_correction);
  EXPECT_TRUE(PipelineSettings{}.cog.depth_correction);
}

TEST(PipelineSettings, MissingFieldsKeepDefaults) {
  const PipelineSettings r = settingsFromJson(R"({"tracking3d": {"lost_after_frames": 4}})");
  EXPECT_EQ(r.tracking3d.lost_after_frames, 4);
  EXPECT_EQ(settingsToJson(settingsFromJson("{}")), settingsToJson(PipelineSettings{}));
}

void expectError(const std::string& json, const std::string& fragment) {
  try {
    settingsFromJson(json);
    ADD_FAILURE() << "no error for " << json;
  } catch (const SettingsError& e) {
    EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
  }
}

TEST(PipelineSettings, BadFieldsAreNamed) {
  expectError(R"({"tracking3d": {"lost_after_frames": "ten"}})", "tracking3d.lost_after_frames");
  expectError(R"({"tracking3d": {"lost_after_frames": -1}})", "tracking3d.lost_after_frames");
  expectError(R"({"skin": {"mean_rg": [0.4]}})", "skin.mean_rg");
  expectError(R"({"skin": {"cov_rg": [0.001, 0.01, 0.001]}})", "skin.cov_rg");
  expectError(R"({"segmentation": {"method": "magic"}})", "segmentation.method");
  expectError(R"({"segmentation": {"key_hue_degs": 3}})", "segmentation.key_hue_degs");
  expectError(R"({"wrists": {"enabled": 1}})", "wrists.enabled");
  expectError(R"({"hips": {"rows": 0}})", "hips.rows");
  expectError(R"({"hips": {"rows": 33}})", "hips.rows");
  expectError(R"({"hips": {"width_tolerance": 0}})", "hips.width_tolerance");
  expectError(R"({"hips": {"arm_clearance_m": -0.1}})", "hips.arm_clearance_m");
  expectError(R"({"nonsense": {}})", "nonsense");
  expectError(R"({"blobs": 3})", "blobs");
  expectError("{not json", "not valid JSON");
  expectError(R"({"blobs": {"max_blobs": 1e811}})", "not valid JSON");  // out_of_range, not a parse error
}

TEST(PipelineSettings, ValidateRejectsOutOfRange) {
  PipelineSettings s;
  s.tracking3d.gate_mahalanobis = 0.0;
  EXPECT_THROW(validateSettings(s), SettingsError);
  EXPECT_NO_THROW(validateSettings(PipelineSettings{}));
}

}  // namespace
}  // namespace reachlab::pipeline
