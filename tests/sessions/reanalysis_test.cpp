#include "reachlab/sessions/reanalysis.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <thread>

#include "reachlab/pipeline/bvh.h"
#include "reachlab/pipeline/synthetic_source.h"
#include "reachlab/sessions/errors.h"
#include "reachlab/sessions/session_exports.h"
#include "reachlab/sessions/session_frame_source.h"
#include "reachlab/sessions/session_report.h"
#include "reachlab/sessions/session_writer.h"
#include "session_fixtures.h"

namespace reachlab::sessions {
namespace {

using testing::tempPath;

// The synthetic performer's imaginary-box clip recorded with goals taken from its ground
// truth (head, wrists, CoM as CoG) and no postures: what reanalysis starts from.
std::string recordTruthGoals(const std::string& name, double seconds,
                             ImageStorage images = ImageStorage::None) {
  pipeline::SyntheticSourceOptions options;
  options.motion = "imaginary-box";
  options.seconds = seconds;
  options.rig.image_size = {160, 120};
  pipeline::SyntheticSource source(options);
  SessionMetadata meta;
  meta.source = source.describe();
  meta.frame_rate = source.frameRate();
  meta.calibration = source.rig();
  meta.skeleton = source.trueSkeleton();
  const std::string path = tempPath(name);
  SessionWriterOptions writer_options;
  writer_options.images = images;
  SessionWriter writer(path, meta, writer_options);
  pipeline::StereoFrame frame;
  while (source.next(frame).state == pipeline::SourceState::Ok) {
    auto r = std::make_shared<pipeline::FrameResult>();
    r->index = frame.index;
    r->t_s = frame.t_s;
    r->left = frame.left.clone();
    r->right = frame.right.clone();
    r->truth = frame.truth;
    r->goals.head_W = frame.truth->p_W[ik::index(ik::Joint::Head)];
    r->goals.wrist_left_W = frame.truth->p_W[ik::index(ik::Joint::WristLeft)];
    r->goals.wrist_right_W = frame.truth->p_W[ik::index(ik::Joint::WristRight)];
    r->goals.cog_W = frame.truth->com_W;
    while (!writer.push(r)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto stats = writer.close();
  EXPECT_EQ(stats.frames_dropped, 0);
  return path;
}

TEST(Reanalysis, WritesNamedAnalysisAndLeavesTheRecordingAlone) {
  const std::string path = recordTruthGoals("reanalysis.h5", 2.0);
  const FrameColumns original = SessionReader(path).frames();
  ReanalysisOptions options;
  options.name = "sweep";
  options.analytic = true;
  options.pik_steps = {1, 5};
  std::vector<double> progress;
  const ReanalysisResult result = reanalyze(path, options, [&](double f) {
    progress.push_back(f);
    return true;
  });
  ASSERT_FALSE(result.cancelled);
  ASSERT_FALSE(progress.empty());
  EXPECT_EQ(progress.back(), 1.0);
  EXPECT_TRUE(std::is_sorted(progress.begin(), progress.end()));

  {
    const SessionReader after(path);
    EXPECT_EQ(after.analysisNames(), std::vector<std::string>{"sweep"});
    const Analysis a = after.readAnalysis("sweep");
    ASSERT_EQ(a.tracks.size(), 3u);
    EXPECT_EQ(a.tracks[0].name, "analytic");
    for (const AnalysisTrack& t : a.tracks) {
      ASSERT_EQ(t.postures.size(), original.size());
      EXPECT_TRUE(t.postures.back().valid) << t.name;
    }
    // The recording is unchanged, field for field.
    EXPECT_EQ(after.frames().index, original.index);
    EXPECT_EQ(after.frames().t_s, original.t_s);
    for (std::size_t i = 0; i < original.size(); ++i) {
      EXPECT_EQ(after.frames().goals[i].wrist_left_W, original.goals[i].wrist_left_W);
      EXPECT_EQ(after.frames().numeric[i].valid, original.numeric[i].valid);
    }
  }  // the reader closes the file before it is written again
  // Same name again: refused, unless overwriting.
  EXPECT_THROW(reanalyze(path, options), std::invalid_argument);
  options.overwrite = true;
  options.pik_steps = {10};
  reanalyze(path, options);
  EXPECT_EQ(SessionReader(path).readAnalysis("sweep").tracks.size(), 2u);

  // Table 2 from the analysis: with truth goals, PIK 1 step is far worse than PIK 5 (paper).
  const SessionReport report = buildReport(SessionReader(path), std::string("sweep"));
  ASSERT_EQ(report.tracks.size(), 2u);
  EXPECT_TRUE(report.tracks[0].truth.has_value());
  const std::string json = reportJson(report);
  EXPECT_NE(json.find("\"table2\""), std::string::npos);
  EXPECT_NE(reportCsv(report).find("table2,sweep/pik_10,numeric,10,right_wrist"), std::string::npos);
}

TEST(Reanalysis, FewerPikStepsGiveLargerWristErrors) {
  const std::string path = recordTruthGoals("steps.h5", 3.0);
  ReanalysisOptions options;
  options.name = "steps";
  options.pik_steps = {1, 20};
  reanalyze(path, options);
  const SessionReport report = buildReport(SessionReader(path), std::string("steps"));
  ASSERT_EQ(report.tracks.size(), 2u);  // the recording has no valid postures of its own
  for (int side = 0; side < 2; ++side)
    EXPECT_GT(report.tracks[0].wrist_goal[side].mean, report.tracks[1].wrist_goal[side].mean);
}

TEST(Reanalysis, CancelWritesNothing) {
  const std::string path = recordTruthGoals("cancel.h5", 2.0);
  ReanalysisOptions options;
  options.name = "cancelled";
  options.pik_steps = {20};
  const auto result = reanalyze(path, options, [](double) { return false; });
  EXPECT_TRUE(result.cancelled);
  EXPECT_TRUE(SessionReader(path).analysisNames().empty());
}

TEST(Reanalysis, BadOptionsAreNamed) {
  const std::string path = recordTruthGoals("badopt.h5", 0.5);
  ReanalysisOptions options;
  options.name = "bad name";
  options.analytic = true;
  try {
    reanalyze(path, options);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'bad name'"), std::string::npos);
  }
  options.name = "ok";
  options.analytic = false;
  options.pik_steps = {0};
  EXPECT_THROW(reanalyze(path, options), std::invalid_argument);
}

// The BVH export re-read by our BVH reader gives the posture's joint positions within 1 mm.
TEST(SessionExports, BvhRoundTripWithinOneMillimetre) {
  const std::string path = recordTruthGoals("bvh.h5", 3.0);
  const SessionReader reader(path);
  ReanalysisOptions options;
  options.name = "bvh";
  options.analytic = true;
  options.pik_steps = {5};
  const auto result = computeIkReanalysis(reader, options);
  for (const AnalysisTrack& track : result.analysis.tracks) {
    const std::string bvh = tempPath("export_" + track.name + ".bvh");
    writePostureBvh(bvh, *reader.metadata().skeleton, track.postures, 1.0 / 30.0);
    // Read back with the project's BVH reader (pipeline/bvh.h): file units are centimetres.
    const pipeline::BvhClip theirs = pipeline::readBvh(bvh);
    ASSERT_EQ(theirs.frame_count, static_cast<int>(track.postures.size()));
    std::vector<Eigen::Vector3d> p;
    double worst_theirs = 0;
    for (int f = 0; f < theirs.frame_count; ++f) {
      if (!track.postures[static_cast<std::size_t>(f)].valid) continue;
      theirs.positions(f, p);
      for (std::size_t j = 0; j < ik::kJointCount; ++j) {
        const int k = theirs.find(std::string(ik::jointName(static_cast<ik::Joint>(j))));
        ASSERT_GE(k, 0);
        worst_theirs = std::max(worst_theirs, (p[static_cast<std::size_t>(k)] / 100.0 -
                                               track.postures[static_cast<std::size_t>(f)].p_W[j])
                                                  .norm());
      }
    }
    EXPECT_LT(worst_theirs, 1e-3) << track.name << ": worst joint position difference " << worst_theirs
                                  << " m";
    std::printf("[ bvh ] %s: worst joint difference %.4f mm\n", track.name.c_str(), worst_theirs * 1e3);
    RecordProperty(track.name + "_bvh_worst_mm", std::to_string(worst_theirs * 1e3));
  }
}

TEST(SessionExports, ReachCloudVtpReadsInVtkPlyAndCsvHaveEveryPoint) {
  std::vector<ik::ReachSample> samples;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  for (int i = 0; i < 57; ++i) {
    ik::ReachSample s;
    s.valid = i % 19 != 0;
    s.frame = i;
    s.tag = static_cast<ik::ReachTag>(i % 3);
    s.hand = static_cast<ik::Side>(i % 2);
    s.position_W = Eigen::Vector3d(u(rng), u(rng), 1 + u(rng));
    s.residual = 0.001 * i;
    samples.push_back(s);
  }
  const std::size_t valid = 54;
  const std::string vtp = tempPath("cloud.vtp"), ply = tempPath("cloud.ply"), csv = tempPath("cloud.csv");
  for (const auto& p : {vtp, ply, csv}) writeReachCloud(p, samples);
  const std::string command =
      "/usr/bin/python3 -c \"import vtk, sys; r = vtk.vtkXMLPolyDataReader(); r.SetFileName('" + vtp +
      "'); r.Update(); d = r.GetOutput(); "
      "sys.exit(0 if d.GetNumberOfPoints() == " +
      std::to_string(valid) + " and d.GetNumberOfVerts() == " + std::to_string(valid) +
      " and d.GetPointData().GetArray('tag').GetRange()[1] == 2 else 1)\"";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  std::ifstream in_ply(ply), in_csv(csv);
  std::string line;
  std::size_t lines = 0;
  while (std::getline(in_csv, line)) ++lines;
  EXPECT_EQ(lines, valid + 1);
  bool found = false;
  while (std::getline(in_ply, line)) found |= line == "element vertex " + std::to_string(valid);
  EXPECT_TRUE(found);
  EXPECT_THROW(writeReachCloud(tempPath("cloud.obj"), samples), std::invalid_argument);
}

TEST(SessionFrameSource, ReplaysFramesImagesAndTruth) {
  const std::string path = recordTruthGoals("replay.h5", 0.5, ImageStorage::Png);
  SessionFrameSource source(path);
  pipeline::StereoFrame frame;
  std::size_t count = 0;
  while (source.next(frame).state == pipeline::SourceState::Ok) {
    EXPECT_EQ(frame.index, static_cast<std::int64_t>(count));
    EXPECT_EQ(frame.left.size(), cv::Size(160, 120));
    EXPECT_TRUE(frame.truth.has_value());
    ++count;
  }
  EXPECT_EQ(count, source.reader().frameCount());
  EXPECT_TRUE(source.calibration().has_value());
  source.restart();
  EXPECT_EQ(source.next(frame).state, pipeline::SourceState::Ok);
  EXPECT_EQ(frame.index, 0);
}

TEST(SessionReport, PlotsArePngFiles) {
  const std::string path = recordTruthGoals("plots.h5", 1.0);
  ReanalysisOptions options;
  options.name = "plot";
  options.analytic = true;
  reanalyze(path, options);
  const SessionReport report = buildReport(SessionReader(path), std::string("plot"));
  const std::string dir = tempPath("plots");
  const auto files = writeErrorPlots(report, dir);
  ASSERT_EQ(files.size(), 1u);
  const cv::Mat image = cv::imread(files[0]);
  EXPECT_EQ(image.size(), cv::Size(1000, 400));
}

}  // namespace
}  // namespace reachlab::sessions
