// A BVH whose rest pose does not stand upright (joint orients baked into the channels), written
// from a CMU clip here, loads with the subject's real height in the CLI and in the window, with
// its skeleton map given on the command line or in the field beside the BVH file.
#include <gtest/gtest.h>

#include <QApplication>
#include <QTest>
#include <cstdio>
#include <filesystem>
#include <regex>

#include "gui/main_window.h"
#include "reachlab/widgets/control_panel.h"
#include "reachlab/widgets/error_banner.h"
#include "support/bvh_fixtures.h"
#include "support/qt_wait.h"
#include "support/test_paths.h"

namespace reachlab::app {
namespace {

struct BakedClip {
  std::string bvh, map;
};

// CMU 115_02 with baked joint orients, and a map that gives its units (1.75 m over the
// original's standing height): the file of the issue that failed with "got 0.997811".
BakedClip bakedClip() {
  const std::filesystem::path dir = test::processTempDir("app_bvh_rest_pose");
  BakedClip clip{(dir / "baked.bvh").string(), (dir / "baked_units.map").string()};
  pipeline::writeBvh(test::bakeJointOrients(pipeline::readBvh(test::cmuClipPath("cmu_115_02.bvh")), 3),
                     clip.bvh);
  pipeline::SkeletonMap map = pipeline::cmuSkeletonMap();
  map.metres_per_unit =
      1.75 / pipeline::loadBvhMotion(test::cmuClipPath("cmu_115_02.bvh"), "", 1.75)->standingHeightUnits();
  test::writeSkeletonMap(map, clip.map);
  return clip;
}

std::string run(const std::string& command) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return out;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) out += buffer;
  pclose(pipe);
  return out;
}

double numberAfter(const std::string& text, const std::string& key) {
  std::smatch m;
  if (!std::regex_search(text, m, std::regex("\"" + key + "\":([0-9.eE+-]+)"))) return -1.0;
  return std::stod(m[1]);
}

TEST(BvhRestPose, TheCliPlaysABakedOrientFileAtTheSubjectsHeight) {
  const BakedClip clip = bakedClip();
  const std::string out = run(std::string(REACHLAB_CLI) + " --json evaluate --motion " + clip.bvh +
                              " --skeleton-map " + clip.map + " --seconds 0.3 --resolution 320x240");
  EXPECT_NEAR(numberAfter(out, "performer_height_m"), 1.75, 0.05) << out.substr(0, 600);
  EXPECT_NE(out.find("rest pose is not upright"), std::string::npos) << out.substr(0, 600);
  // The clicked skeleton sees the same person.
  EXPECT_NEAR(numberAfter(out, "subject_height_m"), 1.75, 0.08) << out.substr(0, 600);
}

TEST(BvhRestPose, TheWindowPlaysABakedOrientFileWithTheMapBesideTheBvhField) {
  const BakedClip clip = bakedClip();
  MainWindowOptions options;
  options.use_settings = false;
  MainWindow window(options);
  window.show();
  ASSERT_TRUE(QTest::qWaitForWindowExposed(&window));
  widgets::SourceRequest request;
  request.kind = widgets::SourceKind::Bvh;
  request.path_a = clip.bvh;
  request.skeleton_map = clip.map;
  request.real_time = false;
  ASSERT_TRUE(window.openSource(request, 10)) << window.errorBanner().text().toStdString();
  EXPECT_FALSE(window.errorBanner().isVisible()) << window.errorBanner().text().toStdString();
  // The solvers' skeleton is clicked on the clip's person: a 1.75 m subject, not 1.0 m.
  EXPECT_NEAR(window.pipelineSkeleton().subject_height, 1.75, 0.08);
  // The map is in the field beside the BVH file, so reopening from the panel keeps it.
  EXPECT_EQ(window.controlPanel().sourceRequest().skeleton_map, clip.map);
  EXPECT_EQ(window.controlPanel().sourceRequest().path_a, clip.bvh);
  // Without the map the file still loads (CMU names, units auto), scaled from the standing
  // height rather than the lying rest pose.
  request.skeleton_map.clear();
  std::filesystem::remove(std::filesystem::path(clip.bvh).replace_extension(".map"));
  ASSERT_TRUE(window.openSource(request, 10)) << window.errorBanner().text().toStdString();
  EXPECT_NEAR(window.pipelineSkeleton().subject_height, 1.75, 0.08);
}

}  // namespace
}  // namespace reachlab::app
