#include "reachlab/sessions/reanalysis.h"

#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <random>
#include <thread>

#include "reachlab/ik/analytic_solver.h"
#include "reachlab/ik/pik_solver.h"
#include "reachlab/pipeline/performer/bvh.h"
#include "reachlab/pipeline/performer/synthetic_source.h"
#include "reachlab/pipeline/settings/solver_settings_json.h"
#include "reachlab/sessions/errors.h"
#include "reachlab/sessions/session_exports.h"
#include "reachlab/sessions/session_report.h"
#include "reachlab/sessions/session_writer.h"
#include "session_fixtures.h"
#include "session_frame_source.h"

namespace reachlab::sessions {
namespace {

using testing::syntheticMetadata;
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
  SessionMetadata meta = syntheticMetadata(source);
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

// The observed elbow swung about the shoulder–wrist axis by `angle` from the true one: a
// goal the solvers follow (their own swivel choice differs), so it decides the posture.
Eigen::Vector3d sweptElbow(const pipeline::GroundTruth& truth, ik::Side side, double angle) {
  const bool left = side == ik::Side::Left;
  const Eigen::Vector3d s = truth.p_W[ik::index(left ? ik::Joint::ShoulderLeft : ik::Joint::ShoulderRight)];
  const Eigen::Vector3d w = truth.p_W[ik::index(left ? ik::Joint::WristLeft : ik::Joint::WristRight)];
  const Eigen::Vector3d e = truth.p_W[ik::index(left ? ik::Joint::ElbowLeft : ik::Joint::ElbowRight)];
  return s + Eigen::AngleAxisd(angle, (w - s).normalized()) * (e - s);
}

// A session with swept elbow goals (imaginary-box clip), recorded as live: truth wrists/head/CoG plus
// observed elbows swept ±0.7 rad about their true swivel with confidences 0.2..1 (and absent on some frames),
// solved frame by frame by the analytic solver and PIK with default settings, which are
// stored in /settings as the live recorder does.
std::string recordElbowSweep(const std::string& name, double seconds) {
  pipeline::SyntheticSourceOptions options;
  options.motion = "imaginary-box";
  options.seconds = seconds;
  options.rig.image_size = {160, 120};
  pipeline::SyntheticSource source(options);
  SessionMetadata meta = syntheticMetadata(source);
  const ik::AnalyticSettings analytic_settings;
  const ik::PikSettings pik_settings;
  meta.settings_json["analytic"] = pipeline::analyticSettingsToJson(analytic_settings);
  meta.settings_json["pik"] = pipeline::pikSettingsToJson(pik_settings);
  ik::AnalyticSolver analytic(*meta.skeleton, analytic_settings);
  ik::PikSolver pik(*meta.skeleton, pik_settings);
  const std::string path = tempPath(name);
  SessionWriter writer(path, meta, SessionWriterOptions{});
  pipeline::StereoFrame frame;
  while (source.next(frame).state == pipeline::SourceState::Ok) {
    auto r = std::make_shared<pipeline::FrameResult>();
    const pipeline::GroundTruth& truth = *frame.truth;
    r->index = frame.index;
    r->t_s = frame.t_s;
    r->truth = truth;
    r->goals.head_W = truth.p_W[ik::index(ik::Joint::Head)];
    r->goals.wrist_left_W = truth.p_W[ik::index(ik::Joint::WristLeft)];
    r->goals.wrist_right_W = truth.p_W[ik::index(ik::Joint::WristRight)];
    r->goals.cog_W = truth.com_W;
    const double phase = 2.0 * M_PI * frame.t_s / 1.5;
    const double confidence = 0.6 + 0.4 * std::sin(0.7 * phase);
    if (frame.index % 9 != 4)
      r->goals.elbow_left =
          ik::ElbowGoal{sweptElbow(truth, ik::Side::Left, 0.7 * std::sin(phase)), confidence};
    if (frame.index % 11 != 7)
      r->goals.elbow_right =
          ik::ElbowGoal{sweptElbow(truth, ik::Side::Right, -0.7 * std::cos(phase)), 1.2 - confidence};
    // Foot goals at the true ankles: the left one absent on some frames, the right one lifted on
    // others and on its ball (heel raised) on others again (the analytic solver stands on them,
    // so a replay without them differs).
    for (int s = 0; s < 2; ++s) {
      if (s == 0 && frame.index % 7 == 3) continue;
      const bool planted = !(s == 1 && frame.index % 5 == 1);
      (s == 0 ? r->goals.foot_left : r->goals.foot_right) =
          ik::FootGoal{truth.p_W[ik::index(ik::ankleOf(static_cast<ik::Side>(s)))], planted, std::nullopt,
                       s == 1 && planted && frame.index % 4 == 2 ? 0.3 : 0.0};
    }
    // A measured pelvis 3 cm ahead of the true one, absent every third frame.
    if (frame.index % 3 != 0)
      r->goals.pelvis_W =
          0.5 * (truth.p_W[ik::index(ik::Joint::HipLeft)] + truth.p_W[ik::index(ik::Joint::HipRight)]) +
          Eigen::Vector3d(0.03, 0.0, 0.0);
    r->analytic = analytic.solve(r->goals);
    r->numeric = pik.solve(r->goals);
    while (!writer.push(r)) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  const auto stats = writer.close();
  EXPECT_EQ(stats.frames_dropped, 0);
  return path;
}

// Largest joint position difference (m) between two posture tracks, valid postures only
// (a validity mismatch counts as infinite).
double worstJointDifference(const std::vector<ik::Posture>& a, const std::vector<ik::Posture>& b) {
  EXPECT_EQ(a.size(), b.size());
  double worst = 0;
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i].valid != b[i].valid) return INFINITY;
    if (!a[i].valid) continue;
    for (std::size_t j = 0; j < ik::kJointCount; ++j)
      worst = std::max(worst, (a[i].p_W[j] - b[i].p_W[j]).norm());
  }
  return worst;
}

// IK-only reanalysis with the recorded settings reproduces the live postures of an
// elbow-sweep session only if the elbow goals are stored and fed back to the solvers.
TEST(Reanalysis, IkOnlyReproducesLivePosturesWithElbowGoals) {
  const std::string path = recordElbowSweep("elbow_sweep.h5", 3.0);
  const SessionReader reader(path);
  const FrameColumns& f = reader.frames();
  ASSERT_GT(f.size(), 60u);
  std::size_t left = 0, right = 0;
  for (const ik::EffectorGoals& g : f.goals) {
    left += g.elbow_left.has_value();
    right += g.elbow_right.has_value();
  }
  EXPECT_EQ(left, f.size() - (f.size() + 4) / 9);  // absent rows read back absent
  EXPECT_EQ(right, f.size() - (f.size() + 3) / 11);
  std::size_t left_feet = 0, lifted_right = 0, raised_right = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    const ik::EffectorGoals& g = f.goals[i];
    left_feet += g.foot_left.has_value();
    ASSERT_TRUE(g.foot_right.has_value()) << i;
    lifted_right += !g.foot_right->planted;
    raised_right += g.foot_right->heel_lift == 0.3;
    EXPECT_TRUE(g.foot_right->heel_lift == 0.0 || g.foot_right->heel_lift == 0.3) << i;
    if (g.foot_left) {
      EXPECT_TRUE(g.foot_left->planted);
    }
  }
  EXPECT_EQ(left_feet, f.size() - (f.size() + 3) / 7);
  std::size_t pelvis = 0;
  for (std::size_t i = 0; i < f.size(); ++i) {
    pelvis += f.goals[i].pelvis_W.has_value();
    EXPECT_EQ(f.goals[i].pelvis_W.has_value(), f.index[i] % 3 != 0) << i;
  }
  EXPECT_EQ(pelvis, f.size() - (f.size() + 2) / 3);
  EXPECT_EQ(lifted_right, (f.size() + 3) / 5);
  EXPECT_GT(raised_right, f.size() / 8);  // every 4th frame, but not the lifted ones
  ReanalysisOptions options = recordedReanalysisOptions(reader);
  options.name = "replay";
  options.analytic = true;
  options.pik_steps = {options.pik_settings.steps};
  const ReanalysisResult result = computeIkReanalysis(reader, options);
  ASSERT_EQ(result.analysis.tracks.size(), 2u);
  const double analytic = worstJointDifference(result.analysis.tracks[0].postures, f.analytic);
  const double pik = worstJointDifference(result.analysis.tracks[1].postures, f.numeric);
  EXPECT_LT(analytic, 1e-9) << "analytic: worst joint difference to the live postures, m";
  EXPECT_LT(pik, 1e-9) << "PIK: worst joint difference to the live postures, m";

  // The same goals without the elbows (what the reader gave before they were stored) do
  // not reproduce the live postures: the check above can fail.
  FrameColumns stripped = f;
  for (ik::EffectorGoals& g : stripped.goals) {
    g.elbow_left = g.elbow_right = std::nullopt;
    g.pelvis_W = std::nullopt;
  }
  ik::AnalyticSolver a(*reader.metadata().skeleton, options.analytic_settings);
  ik::PikSolver p(*reader.metadata().skeleton, options.pik_settings);
  std::vector<ik::Posture> without_a, without_p;
  for (const ik::EffectorGoals& g : stripped.goals) {
    without_a.push_back(a.solve(g));
    without_p.push_back(p.solve(g));
  }
  const double analytic_without = worstJointDifference(without_a, f.analytic);
  const double pik_without = worstJointDifference(without_p, f.numeric);
  EXPECT_GT(analytic_without, 0.02);
  EXPECT_GT(pik_without, 0.02);
  std::printf(
      "[ elbow ] worst joint difference to live: with elbow goals analytic %.3g m, PIK %.3g m; "
      "without: analytic %.1f mm, PIK %.1f mm (%zu frames)\n",
      analytic, pik, analytic_without * 1e3, pik_without * 1e3, f.size());
  RecordProperty("analytic_with_elbows_m", std::to_string(analytic));
  RecordProperty("pik_with_elbows_m", std::to_string(pik));
  RecordProperty("analytic_without_elbows_mm", std::to_string(analytic_without * 1e3));
  RecordProperty("pik_without_elbows_mm", std::to_string(pik_without * 1e3));
}

// Runs a Python h5py edit on `path` (a third-party client rewriting the layout).
void editWithH5py(const std::string& path, const std::string& edit) {
  const std::string command =
      "/usr/bin/python3 -c \"import h5py; f = h5py.File('" + path + "', 'r+'); " + edit + "; f.close()\"";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;
}

// A file of the layout before the elbow and foot cues (no elbow or foot datasets, the same format_version)
// still reads, with those goals absent; half an elbow or foot goal, a bad confidence, planted flag or heel
// lift is named; a file from before the heel lift reads with the heels flat.
TEST(SessionReader, OlderLayoutWithoutElbowGoalsReads) {
  const std::string path = recordElbowSweep("elbow_old_layout.h5", 0.5);
  const std::size_t rows = SessionReader(path).frameCount();
  editWithH5py(path,
               "g = f['frames/goals']; [g.__delitem__(n) for n in ('elbow_left_W', 'elbow_right_W', "
               "'elbow_left_confidence', 'elbow_right_confidence', 'foot_left_W', 'foot_right_W', "
               "'foot_left_planted', 'foot_right_planted', 'foot_left_heel_lift', 'foot_right_heel_lift', "
               "'pelvis_W')]");
  {
    const SessionReader reader(path);
    EXPECT_EQ(reader.formatVersion(), kSessionFormatVersion);
    ASSERT_EQ(reader.frameCount(), rows);
    for (const ik::EffectorGoals& g : reader.frames().goals) {
      EXPECT_FALSE(g.elbow_left.has_value());
      EXPECT_FALSE(g.elbow_right.has_value());
      EXPECT_FALSE(g.foot_left.has_value());
      EXPECT_FALSE(g.foot_right.has_value());
      EXPECT_FALSE(g.pelvis_W.has_value());
      EXPECT_TRUE(g.wrist_left_W.has_value());
    }
  }
  const auto formatError = [](const std::string& p) -> std::string {
    try {
      SessionReader reader(p);
    } catch (const FormatError& e) {
      return e.what();
    }
    return "no error";
  };
  const std::string half = recordElbowSweep("elbow_half.h5", 0.5);
  editWithH5py(half, "del f['frames/goals/elbow_right_confidence']");
  std::string message = formatError(half);
  EXPECT_NE(message.find("/frames/goals has elbow_right_W without elbow_right_confidence"), std::string::npos)
      << message;
  const std::string bad = recordElbowSweep("elbow_bad.h5", 0.5);
  editWithH5py(bad, "f['frames/goals/elbow_left_confidence'][2] = 1.5");
  message = formatError(bad);
  EXPECT_NE(message.find("/frames/goals/elbow_left_confidence row 2"), std::string::npos) << message;
  const std::string half_foot = recordElbowSweep("foot_half.h5", 0.5);
  editWithH5py(half_foot, "del f['frames/goals/foot_right_planted']");
  message = formatError(half_foot);
  EXPECT_NE(message.find("/frames/goals has foot_right_W without foot_right_planted"), std::string::npos)
      << message;
  const std::string bad_foot = recordElbowSweep("foot_bad.h5", 0.5);
  editWithH5py(bad_foot, "f['frames/goals/foot_left_planted'][1] = 0.5");
  message = formatError(bad_foot);
  EXPECT_NE(message.find("/frames/goals/foot_left_W row 1 is not a valid foot goal"), std::string::npos)
      << message;
  const std::string bad_heel = recordElbowSweep("heel_bad.h5", 0.5);
  editWithH5py(bad_heel, "f['frames/goals/foot_right_heel_lift'][2] = 2.0");
  message = formatError(bad_heel);
  EXPECT_NE(message.find("/frames/goals/foot_right_heel_lift row 2 is 2.0"), std::string::npos) << message;
  const std::string bad_pelvis = recordElbowSweep("pelvis_bad.h5", 0.5);
  editWithH5py(bad_pelvis, "f['frames/goals/pelvis_W'][1] = [float('nan'), 0.0, 1.0]");
  message = formatError(bad_pelvis);
  EXPECT_NE(message.find("/frames/goals/pelvis_W row 1 is not a position"), std::string::npos) << message;
  // Written before the heel lift (the feet, no heel datasets): the heels read flat.
  const std::string no_heels = recordElbowSweep("heel_old_layout.h5", 0.5);
  editWithH5py(no_heels,
               "del f['frames/goals/foot_left_heel_lift']; del f['frames/goals/foot_right_heel_lift']");
  for (const ik::EffectorGoals& g : SessionReader(no_heels).frames().goals) {
    ASSERT_TRUE(g.foot_right.has_value());
    EXPECT_EQ(g.foot_right->heel_lift, 0.0);
  }
}

TEST(Reanalysis, FewerPikStepsGiveLargerWristErrors) {
  const std::string path = recordTruthGoals("steps.h5", 3.0);
  ReanalysisOptions options;
  options.name = "steps";
  options.pik_steps = {1, 20};
  // Every budget from the calibration posture on the first frame (the paper's protocol): with
  // the default 30-step cold start both tracks converge on frame 0 and then track this slow
  // clip to the same 0.11 mm.
  options.pik_settings.cold_start_steps = 1;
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
// Both PIK bodies: the legged one (layout pelvis) moves the back joint on bending knees while its
// foot joint stays on the floor, which the export's fixed foot-to-back offset missed by 12.9 mm.
TEST(SessionExports, BvhRoundTripWithinOneMillimetre) {
  const std::string path = recordTruthGoals("bvh.h5", 3.0);
  const SessionReader reader(path);
  for (const ik::BodyLayout layout : {ik::BodyLayout::VirtualFoot, ik::BodyLayout::Pelvis}) {
    ReanalysisOptions options;
    options.name = "bvh";
    options.analytic = layout == ik::BodyLayout::VirtualFoot;
    options.pik_steps = {5};
    options.pik_settings.body.layout = layout;
    const auto result = computeIkReanalysis(reader, options);
    for (const AnalysisTrack& track : result.analysis.tracks) {
      SCOPED_TRACE(std::string(ik::layoutName(layout)));
      const std::string bvh =
          tempPath("export_" + track.name + "_" + std::string(ik::layoutName(layout)) + ".bvh");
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
      std::printf("[ bvh ] %s (PIK body %s): worst joint difference %.4f mm\n", track.name.c_str(),
                  std::string(ik::layoutName(layout)).c_str(), worst_theirs * 1e3);
      RecordProperty(track.name + "_" + std::string(ik::layoutName(layout)) + "_bvh_worst_mm",
                     std::to_string(worst_theirs * 1e3));
    }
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
