// The worker-side digest of every frame: nothing is lost however far the GUI falls behind,
// gaps in the source's frame index are counted (a restart is not a gap), and what the window
// remembers between runs reads back as it was written.
#include <gtest/gtest.h>

#include <QSettings>
#include <QTemporaryDir>
#include <cmath>
#include <thread>

#include "gui/result_tap.h"
#include "gui/window_settings.h"

namespace reachlab::app {
namespace {

pipeline::FrameResult resultWithReach(std::int64_t index) {
  pipeline::FrameResult r;
  r.index = index;
  r.reach.analytic[0].valid = true;
  r.reach.analytic[0].frame = index;
  r.reach.numeric[1].valid = true;
  r.reach.numeric[1].frame = index;
  r.reach.numeric[1].tag = ik::ReachTag::Collision;
  return r;
}

TEST(ResultTap, EveryDigestReachesTheGuiInOrderPastTheReservedCapacity) {
  ResultTap tap(8);
  std::thread worker([&] {
    for (std::int64_t i = 0; i < 1000; ++i) tap.record(resultWithReach(i));
  });
  std::vector<FrameDigest> all, batch;
  while (all.size() < 1000) {
    tap.drain(batch);
    all.insert(all.end(), batch.begin(), batch.end());
  }
  worker.join();
  tap.drain(batch);
  EXPECT_TRUE(batch.empty());
  ASSERT_EQ(all.size(), 1000u);
  for (std::size_t i = 0; i < all.size(); ++i) {
    EXPECT_EQ(all[i].index, static_cast<std::int64_t>(i));
    EXPECT_TRUE(all[i].reach.analytic[0].valid);
    EXPECT_FALSE(all[i].reach.analytic[1].valid);
    EXPECT_EQ(all[i].reach.numeric[1].tag, ik::ReachTag::Collision);
    // No solver ran and no goals exist: nothing to chart.
    EXPECT_TRUE(std::isnan(all[i].error_mm[0]) && std::isnan(all[i].time_us[1]));
  }
  EXPECT_EQ(tap.sourceFramesMissing(), 0);
}

TEST(ResultTap, GapsInTheSourceIndexAreCountedButARestartIsNot) {
  ResultTap tap;
  for (std::int64_t index : {0, 1, 2, 5, 6, 0, 1, 3}) tap.record(resultWithReach(index));
  EXPECT_EQ(tap.sourceFramesMissing(), 2 + 1);
}

TEST(WindowSettings, WhatWasWrittenReadsBack) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  QSettings settings(dir.filePath("reachlab.ini"), QSettings::IniFormat);
  RememberedState state;
  state.scene_directory = "/data/scenes";
  state.view.side_by_side = true;
  state.view.overlay.truth = true;
  state.tuning.pik_steps = 12;
  state.tuning.pik_hierarchy = ik::PikHierarchy::Paper;
  state.tuning.pik_body = ik::BodyLayout::Pelvis;
  state.tuning.trunk_model = ik::AnalyticTrunkModel::Paper;
  widgets::SourceRequest source;
  source.kind = widgets::SourceKind::Bvh;
  source.path_a = "/data/clip.bvh";
  source.real_time = false;
  state.source = source;
  state.scene = "workbench";
  state.session = "/data/take1.h5";
  writeRememberedState(settings, state);
  settings.sync();

  QSettings again(dir.filePath("reachlab.ini"), QSettings::IniFormat);
  const RememberedState read = readRememberedState(again, {}, {});
  EXPECT_EQ(read.scene_directory, "/data/scenes");
  EXPECT_TRUE(read.view.side_by_side);
  EXPECT_TRUE(read.view.overlay.truth);
  EXPECT_EQ(read.tuning.pik_steps, 12);
  EXPECT_EQ(read.tuning.pik_hierarchy, ik::PikHierarchy::Paper);
  EXPECT_EQ(read.tuning.pik_body, ik::BodyLayout::Pelvis);
  EXPECT_EQ(read.tuning.trunk_model, ik::AnalyticTrunkModel::Paper);
  ASSERT_TRUE(read.source.has_value());
  EXPECT_EQ(read.source->kind, widgets::SourceKind::Bvh);
  EXPECT_EQ(read.source->path_a, "/data/clip.bvh");
  EXPECT_FALSE(read.source->real_time);
  EXPECT_EQ(read.scene, "workbench");
  EXPECT_EQ(read.session, "/data/take1.h5");
}

TEST(WindowSettings, NothingRememberedKeepsTheDefaultsAndAnUnknownVariantName) {
  QTemporaryDir dir;
  ASSERT_TRUE(dir.isValid());
  QSettings settings(dir.filePath("reachlab.ini"), QSettings::IniFormat);
  settings.setValue("solvers/pik_hierarchy", "no-such-hierarchy");
  settings.setValue("solvers/pik_body", "stilts");
  widgets::SolverTuning defaults;
  defaults.pik_steps = 7;
  const RememberedState read = readRememberedState(settings, {}, defaults);
  EXPECT_EQ(read.tuning.pik_steps, 7);
  EXPECT_EQ(read.tuning.pik_hierarchy, defaults.pik_hierarchy);
  EXPECT_EQ(read.tuning.pik_body, defaults.pik_body);
  EXPECT_FALSE(read.source.has_value());
  EXPECT_TRUE(read.scene.isEmpty());
}

}  // namespace
}  // namespace reachlab::app
