// Every tunable number of the per-frame pipeline, one typed struct per stage, with the
// defaults of ALGORITHMS.md §2; saved as JSON with every session so it can be reanalysed.
#pragma once

#include <array>
#include <stdexcept>
#include <string>

#include "reachlab/ik/collision.h"
#include "reachlab/ik/reach.h"

namespace reachlab::pipeline {

// How the silhouette is separated from the background: a chroma-key studio, OpenCV's adaptive
// MOG2 model (no empty-scene step; absorbs a subject who stands still), or a model of the empty
// scene learned before the subject steps in (an ordinary room, scene_background.h).
enum class SegmentationMethod : int { ChromaKey = 0, BackgroundModel = 1, EmptyScene = 2 };

// Chroma key in HSV: hue and saturation do not change when the light gets brighter or
// darker, value does, so the key ignores value above a floor.
struct SegmentationSettings {
  SegmentationMethod method = SegmentationMethod::ChromaKey;
  double key_hue_deg = 120.0;           // key colour hue (learned from background frames)
  double key_hue_tolerance_deg = 30.0;  // |hue - key| below this (and saturated) is background
  double key_min_saturation = 0.30;     // less saturated pixels are never background (grey, white)
  double key_min_value = 0.12;          // darker pixels: too noisy for hue, counted as subject
  int open_radius_px = 1;               // morphological opening (speckle removal), 0: off
  int close_radius_px = 2;              // morphological closing (holes), 0: off
  double min_part_fraction = 0.2;       // silhouette keeps components >= this x the largest
  // Background-model fallback (MOG2).
  int mog2_history = 200;
  double mog2_var_threshold = 16.0;
  double mog2_learning_rate = -1.0;  // -1: OpenCV's automatic rate
  // Empty-scene model (scene_background.h). A pixel is subject when its colour leaves the
  // learned one's direction by more than the noise and a fraction of its magnitude (a shadow
  // or more light scales a colour, it does not turn it), or when it is darker than a shadow
  // or brighter than a highlight; brightness is relative to the scene's global gain.
  double scene_noise_sigmas = 4.0;      // colour distortion above this many noise sigmas ...
  double scene_chroma_fraction = 0.08;  // ... and this fraction of the colour's magnitude
  double scene_shadow_min = 0.45;       // brightness ratio below this: too dark for a shadow
  double scene_highlight_max = 1.35;    // brightness ratio above this: too bright for a highlight
  double scene_min_spread = 2.0;        // grey levels: floor of the learned per-pixel noise
  // Hysteresis: next to pixels that pass the test, a pixel is subject too when it passes a weaker
  // one, whose chroma fraction and highlight excess (scene_highlight_max - 1) are this fraction
  // of the test's: skin before wood or cardboard of nearly its colour, which noise otherwise
  // leaves as speckle for the opening to erase. 1: no hysteresis.
  double scene_weak_fraction = 0.5;
  // The model follows slow changes of the scene outside the subject's box (never under the
  // subject) at this rate per frame; 0 keeps the learned scene.
  double scene_update_rate = 0.02;
};

// Skin model: a Gaussian in normalised rg chromaticity (r = R/(R+G+B), g = G/(R+G+B)),
// which brightness does not move; pixels within the Mahalanobis radius are skin.
struct SkinSettings {
  std::array<double, 2> mean_rg = {0.44, 0.315};             // default: light to medium skin tones
  std::array<double, 3> cov_rg = {0.0012, -0.0002, 0.0004};  // rr, rg, gg
  double max_mahalanobis = 3.0;
  // R+G+B below 3x this is not skin: dark hair has the chromaticity of dark skin, and dark
  // pixels' chromaticity is noise. Very dark skin needs training (which lowers it).
  int min_intensity = 65;
};

struct BlobSettings {
  double min_area_fraction = 0.0004;  // of the image area (123 px at 640x480, 31 px at 320x240)
  int max_blobs = 8;                  // largest blobs kept per image
};

// 2D labelling (after Varona et al. 2005): hypotheses predicted from previous frames.
struct Tracking2DSettings {
  double gate_px_fraction = 0.12;  // association gate radius, fraction of the image width
  double merge_area_ratio = 1.35;  // a blob this much larger than the hypothesis may hold two
  double size_weight = 1.0;        // weight of the relative area change in the cost
};

struct Tracking3DSettings {
  double process_noise_accel = 30.0;   // white acceleration spectral density, (m/s^2)^2 * s
  double measurement_noise_m = 0.006;  // triangulated blob centre, standard deviation
  double gate_mahalanobis = 4.0;       // accept a measurement within this many sigma
  double max_ray_gap_m = 0.04;         // stereo pairings with rays further apart are rejected
  int lost_after_frames = 10;          // predicted for up to this many frames, then lost
  double reacquire_radius_m = 0.35;    // a lost effector is re-acquired near its last position
};

// Wrist on the hand's long axis (paper §4, in 3D): the axis comes from the two views' hand
// ellipses (the planes their major axes span with the cameras, or the viewing ray of a hand
// seen end-on), completed by the last direction and the IK elbow; the wrist lies half the
// hand's learned length plus joint_inset_m from the hand centre. Without use_major_axis only
// the priors (last direction, elbow) give the axis.
struct WristSettings {
  bool enabled = true;
  bool use_major_axis = true;
  double min_elongation = 1.3;  // major/minor ratio below which a view's ellipse is ignored
  double joint_inset_m = 0.02;  // visible skin edge to wrist joint centre, metres
};

// The silhouette elbow cue (elbow_cue.h): the elbow on its circle about the shoulder–wrist
// axis that the silhouettes of both views support, handed to the solvers as a soft goal.
struct ElbowCueSettings {
  bool enabled = true;
  // How far outside the elbow joint centre, away from the shoulder–wrist axis, the cue expects
  // background: the elbow's radius (sleeve included) plus a margin, metres.
  double probe_m = 0.075;
  double min_confidence = 0.25;  // below this no elbow goal is given
  // Weight of the new measurement in the exponential smoothing of the 3D elbow (1 = none).
  double smoothing = 0.6;
};

// The silhouette foot cue (foot_cue.h): foot goals for the legged PIK (the other bodies ignore
// them).
struct FootCueSettings {
  bool enabled = true;
  double search_half_width_m = 0.15;  // half the window about a foot's last place, metres
  // The toe's front edge ahead of the ankle, share of the stature. Anthropometric, not fitted:
  // foot length ~0.15 of stature (ANSUR II means: men 270 / 1756 mm, women 245 / 1629 mm), the
  // ankle joint about a fifth of the foot's length in front of the heel.
  double toe_to_ankle = 0.117;
  double planted_height_m = 0.04;  // a toe edge lower than this stands on the floor
  double max_ray_gap_m = 0.03;     // the two views' toe rays must pass this close
  double smoothing = 0.6;          // weight of the new ankle in its exponential smoothing
  double step_dead_band_m = 0.04;  // a planted foot seen closer than this to its place stays
  int hold_frames = 5;             // a foot unseen this long keeps its last place
  // The heels are up (tiptoe on the planted toes) when the head goal stands this far above the
  // highest the skeleton reaches on flat feet with straight legs; 0 = never. Chosen on the
  // tuning subset: see docs/results.md "Heel lift".
  double heel_rise_threshold_m = 0.03;
};

// The silhouette hip band (hip_band_cue.h): the pelvis's depth, which both solvers balance by.
inline constexpr int kMaxHipBandRows = 32;
struct HipBandSettings {
  bool enabled = true;
  int rows = 16;               // image rows sampled in the band (at most kMaxHipBandRows)
  double band_height = 0.046;  // the band from the hip joints up, share of the stature (8 cm at 1.75 m)
  // A row whose width between the sides is off the learned hip width by more than this share has
  // an arm or a thigh in it.
  double width_tolerance = 0.06;
  int min_rows = 6;       // fewer accepted rows: no goal this frame
  int learn_frames = 10;  // frames after a reset whose rows' median widths give the hip width
  // A row where an arm passes this close to an edge (metres: the arm's radius and a sleeve's
  // slack) is left out; 0: the arms are not checked.
  double arm_clearance_m = 0.06;
  // A band with too few rows (an arm swinging past the hips) keeps the last pelvis this long.
  int hold_frames = 5;
};

struct CogSettings {
  bool enabled = true;
  // Take off the measured CoG the area-weighting bias of the last posture's arms
  // (SilhouetteCentroidModel): the solvers balance on a mass centre, not an image centroid. An
  // arm raised sideways is light but large in the image. Chosen on the tuning subset (worst
  // CoM 25.9 -> 23.4, pelvis 44.3 -> 38.2, shoulders 37.0 -> 36.6 mm; docs/results-history.md).
  bool area_correction = true;
  // With area_correction, also take off the whole posture's bias along the cameras' line of
  // sight, the centroid's depth (CentroidBiasParts::ArmsAcrossAndBodyDepth): a squat or a bow
  // moves the silhouette centroid 20 cm ahead of the CoM. On, chosen on the tuning subset (ten
  // click seeds, mean of the nine RMS columns: analytic 18.11 -> 16.73 mm, PIK5 18.31 -> 18.20;
  // docs/results-history.md, "The PIK's shoulder girdle; ...").
  // Off in settings written before it existed (a reanalysis repeats what was recorded).
  bool depth_correction = true;
};

enum class SolverMode : int { None = 0, Analytic = 1, Numeric = 2, Both = 3 };

struct SolverSettings {
  SolverMode mode = SolverMode::Both;  // which PostureSolver(s) run on the goals
};

// The post-IK stages' thresholds are the ik structs themselves (JSON "collision" and "reach"):
// collision.near_miss_distance (m), reach.residual_threshold (m, wrist IK residual above it:
// unreachable), reach.voxel_size (m, envelope voxel edge), reach.target_tolerance (m). They
// are saved with every session and honoured by reanalysis.
struct PipelineSettings {
  SegmentationSettings segmentation;
  SkinSettings skin;
  BlobSettings blobs;
  Tracking2DSettings tracking2d;
  Tracking3DSettings tracking3d;
  WristSettings wrists;
  ElbowCueSettings elbows;
  FootCueSettings feet;
  HipBandSettings hips;
  CogSettings cog;
  SolverSettings solvers;
  ik::CollisionSettings collision;
  ik::ReachSettings reach;
};

// Bad settings JSON: the message names the field path (e.g. "tracking3d.lost_after_frames")
// and what was expected.
class SettingsError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Pretty-printed JSON with every field. Never throws.
std::string settingsToJson(const PipelineSettings& settings);
// Fields absent from the JSON keep their defaults; unknown fields, wrong types and values
// out of range throw SettingsError naming the field.
PipelineSettings settingsFromJson(const std::string& json);
// Throws SettingsError naming the first field out of range.
void validateSettings(const PipelineSettings& settings);

}  // namespace reachlab::pipeline
