// Accumulation of a held object's 3D primitives under a known motion (docs/objectbirth.md).
// Each frame: every accumulated primitive is moved by the object's motion since the previous frame
// (given in the left camera frame C1), projected into both rectified images and confirmed iff each
// image holds an extracted 2D primitive within r_2d px and t_theta of the prediction, and (by default;
// ConfirmationParams::disparity_px) a left one has a stereo candidate at the prediction's disparity; its Bayes
// confidence (bayes_confidence.h) counts the first `window` frames it was predicted in view, then
// freezes, and a frozen primitive below `keep` is forgotten. The newly extracted 3D primitives whose
// left AND right 2D sources no confirmed prediction explained are added. Finally every primitive inside
// the gripper's three boxes (body, two fingers; TCP frame) is removed. Beyond the paper (default), a
// primitive that stays where it was born in both images while the object turns, and whose view rays
// are tangent to a circle about the turn axis, is kept as a contour generator (generator_min).
// Contract: the accumulator sees perception output and poses only (the caller derives the motion from
// the robot's own TCP readings); it never reads ground truth. Frames: everything in C1, metres.
#pragma once

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Geometry>

#include "algorithms/objectbirth/bayes_confidence.h"
#include "algorithms/perception/primitive3d.h"
#include "algorithms/perception/stereo_front_end.h"

namespace tb::objectbirth {

struct ConfirmationParams {
  // r_2D: "the size of the primitive itself"; we read it as the patch radius ρ/2 of the default
  // 11 px patch (docs/objectbirth.md, "Decisions").
  double r2d_px = 5.5;
  // t_Θ. Default 8° with the depth test below (docs/objectbirth.md, "Motion against stereo"); the
  // paper's rules as we read them used 15° (AccumulatorParams::Paper()).
  double t_theta_deg = 8.0;
  // Beyond the paper. > 0 [px] (default 4): a prediction confirmed by the 2D test must also agree in
  // depth with this frame's stereo: one of its left hits must have a stereo candidate of this frame
  // (StereoPerception::matches, every candidate, those the c_ext filter rejected too; or a 3D
  // primitive's pair) whose disparity is within this of the prediction's own (x_left − x_right of its
  // two projections). The 2D test alone accepts two unrelated hits, one per image, up to 2 r_2D apart
  // in disparity (docs/objectbirth.md, "Motion against stereo"). 0: the 2D test alone (the paper).
  double disparity_px = 4.0;
  void ValidateOrThrow() const;
};

// The gripper as three boxes in the TCP frame (z = approach, y = closing line, left finger at +y),
// from the gripper's drawing (models/gripper/README.md): the palm with its flange and fiducial, and one box per
// finger whose inner face is at ±width/2. `margin` grows every box on all sides.
struct GripperBoxes {
  Eigen::AlignedBox3d body{Eigen::Vector3d(-0.030, -0.075, -0.121), Eigen::Vector3d(0.030, 0.075, -0.045)};
  // A finger with its pad, relative to the inner face of the pad (y = 0 there, +y outwards).
  Eigen::AlignedBox3d finger{Eigen::Vector3d(-0.010, 0.0, -0.045), Eigen::Vector3d(0.010, 0.018, 0.015)};
  double margin = 0.012;
  // The three boxes at jaw width `width` [m], TCP frame: body, left finger (+y), right finger (−y).
  std::array<Eigen::AlignedBox3d, 3> AtWidth(double width) const;
  // True if a TCP-frame point lies in any of them.
  bool Contains(const Eigen::Vector3d& p_E, double width) const;
};

// eq. 12 with the paper's α, β, γ and n = 5, and the cut at 0.3: a primitive survives with 3 of its
// first 5 predictions confirmed (by the 2D and depth tests), where the paper's 4 of 5 is keep = 0.5
// (BayesParams' default).
BayesParams BirthBayesParams();

struct AccumulatorParams {
  BayesParams bayes = BirthBayesParams();
  ConfirmationParams confirm;
  GripperBoxes gripper;
  bool prune = true;  // false: nothing is forgotten (the "without Bayes pruning" baseline)
  // Beyond the paper (off by default): a confirmed primitive's position becomes the running mean of
  // its own and the positions of the new 3D primitives it explained (other views, so stereo depth
  // errors average out). Measured to help nothing on the box and to hurt on round objects, whose
  // occluding contours are re-observed elsewhere on the surface (docs/objectbirth.md). false: positions
  // are only moved by the motion (the paper).
  bool refine_positions = false;
  // New primitives whose depth stereo cannot fix (contours along the epipolar lines,
  // Primitive3D::depth_reliable) are not added, as the grasping reflex drops them.
  bool skip_unreliable_depth = true;
  bool remove_gripper = true;
  // Multiple stereo hypotheses (StereoFrontEndParams.hypotheses): false reads rank 0 only (one 3D
  // primitive per left primitive); true lets every kept hypothesis of a left primitive be born and
  // compete: a wrong one is not where the motion predicts it, is not confirmed and is forgotten by the
  // confidence like any other (docs/objectbirth.md).
  bool all_hypotheses = false;
  // Which new primitives a confirmed prediction explains (and keeps from being added). true (default): the
  // nearest 2D primitive within r_2D and t_Θ in each image only, so a second contour within r_2D of a
  // confirmed one (a box's parallel edges, a rim over the inside, a contour resampled beside the
  // prediction) is added as new. false (the reading before; `testbed birth --explain-all`): every 2D
  // primitive within r_2D and t_Θ. Measured on every scripted birth grasp: coverage up, precision not
  // lower (docs/objectbirth.md "Why coverage is low").
  bool explain_nearest_only = true;
  // Beyond the paper (off by default), for all_hypotheses: the hypotheses born from one left 2D
  // primitive in one frame (its "source") compete. Once one of them is frozen in the model, the best of
  // those frozen in the model is kept and every other one of that source is deleted. Best: the most
  // confirmations whose prediction's disparity agreed within depth_agree_px with a stereo
  // candidate of a left hit (m_depth; the motion's verdict on the depth), then the most confirmations,
  // then the lower stereo rank, then the older. false: every hypothesis lives or dies on its own
  // confidence.
  bool compete_hypotheses = false;
  // A confirmation is depth-consistent (counted in m_depth) if one of the prediction's left hits has a
  // stereo candidate of this frame within this of the prediction's disparity (the test of
  // ConfirmationParams::disparity_px, here only counted) [px]; 0: none is.
  double depth_agree_px = 1.5;
  // Beyond the paper (0, the default: off). k > 0: a frozen primitive below the cut still survives if
  // at least k of its first `window` confirmations (the 2D test) were depth-consistent: the motion moved
  // it to where this frame's stereo finds that depth. The paper's survivors (eq. 12 >= keep) all stay.
  int depth_rescue = 0;
  // With compete_hypotheses: a left 2D primitive whose hypothesis a confirmed prediction explained gets
  // none of its other hypotheses born this frame (its depth is already in the model).
  bool explain_siblings = true;
  // Beyond the paper (default 3 since 2026-12-25; docs/objectbirth.md "Contour generators"): the occluding contour
  // of a surface turning about its own axis stays where it is in the images while the surface slides
  // through it, so its primitives are never confirmed where the motion predicts them, and the paper
  // forgets them. Yet each was, at its birth, a true point of the surface: a "contour generator". A
  // primitive whose birth position still holds a 2D primitive in both images (r_2D, t_Θ, and the depth
  // test at its birth disparity) in at least `generator_min` of its first `window` frames is kept as such
  // a point if both its view rays are tangent to one circle about the turn axis (the axis of the robot's
  // own motion): its birth position within generator_ray_tol, along its left ray, of that point
  // (OffTangency). A static background edge, or a wrong stereo depth of the contour, lies elsewhere on
  // its ray. 0: off (the paper, AccumulatorParams::Paper()).
  int generator_min = 3;
  double generator_ray_tol = 0.004;  // [m]
  // With generator_min, in a frame whose motion turns (it has an axis): a confirmed prediction that is
  // still at its birth position in both images (it has not left the contour yet) does not explain the
  // 2D primitives there, so the contour gets a new
  // primitive in every frame, a new point of the surface, instead of every second or third frame. It
  // also re-adds fixed contours that look the same after the turn (a rim about its axis): more
  // primitives, the same edges. false: it explains them, as any confirmed prediction.
  bool generator_sweep = true;
  void ValidateOrThrow() const;
  // The defaults with the confirmation and the cut of the paper as read before the depth test:
  // t_Θ = 15°, no depth test, 4 of 5 confirmations (keep 0.5), no contour generators. `testbed birth
  // --paper-rules`.
  static AccumulatorParams Paper();
};

struct AccumulatedPrimitive {
  Primitive3D p;             // C1 frame of the current frame
  int64_t id = -1;           // unique, in order of birth
  int born = 0;              // frame of birth
  int n = 0, m = 0;          // predictions counted / confirmed, first `window` only
  int m_depth = 0;           // of the m, the depth-consistent ones (depth_agree_px)
  double confidence = 0.46;  // eq. 12 with (n, m)
  bool frozen = false;
  bool predicted = false;  // this frame: projected into both images (an update took place)
  bool confirmed = false;  // this frame: confirmed in both images
  int observations = 1;    // 3D positions averaged into p.X (refine_positions)
  int64_t source = -1;     // the hypotheses of one left 2D primitive born in one frame share it
  // Its birth view (generator_min): projections, image orientations and disparity, and how many of its
  // first `window` predictions found a 2D primitive still there in both images (m_static).
  cv::Point2d birth_left, birth_right;
  Eigen::Vector3d birth_X = Eigen::Vector3d::Zero();  // C1 of its birth frame (the camera is static)
  double birth_theta_left = 0, birth_theta_right = 0;
  int m_static = 0;
  bool generator = false;  // kept as a contour generator (set when it freezes)
};

struct FrameUpdate {
  int frame = 0;
  int extracted = 0;  // 3D primitives of this frame
  int predicted = 0;  // accumulated primitives predicted in view
  int confirmed = 0;  // of those, confirmed
  int explained = 0;  // extracted primitives explained by a confirmed prediction (not added)
  int added = 0;
  int forgotten = 0;   // frozen below keep, deleted
  int generators = 0;  // frozen this frame below keep, kept as contour generators (generator_min)
  int gripper_removed = 0;
  int size = 0;   // accumulated primitives after the update
  int model = 0;  // of those, frozen with confidence >= keep
  double ms = 0;  // wall time of Update()
};

class Accumulator {
 public:
  // geometry: the rectified rig (RectifiedGeometry::FromCalibration); image_size: for the in-view test.
  Accumulator(const RectifiedGeometry& geometry, cv::Size image_size, const AccumulatorParams& params);

  // One frame. motion_C: the held object's rigid motion from the previous frame to this one, C1 frame
  // (ignored on the first frame); X_C1E: the TCP in C1 now; width: the jaw opening now [m].
  FrameUpdate Update(const StereoPerception& perception, const Eigen::Isometry3d& motion_C,
                     const Eigen::Isometry3d& X_C1E, double width);

  const std::vector<AccumulatedPrimitive>& primitives() const { return prims_; }
  // The learnt object: frozen primitives with confidence >= keep (all of them if pruning is off and
  // all that are frozen).
  std::vector<AccumulatedPrimitive> Model() const;
  bool InModel(const AccumulatedPrimitive& a) const;
  // The ids born at the last Update() (for a referee that labels them).
  const std::vector<int64_t>& born_last() const { return born_last_; }
  int frames() const { return frame_; }
  const AccumulatorParams& params() const { return params_; }
  // The TCP pose in C1 and the jaw width given to the last Update() (where its gripper boxes were).
  const Eigen::Isometry3d& last_tcp() const { return X_C1E_; }
  double last_width() const { return width_; }

 private:
  // compete_hypotheses: deletes every member of a source other than its best one frozen in the model;
  // returns how many.
  int Compete(std::vector<AccumulatedPrimitive>* prims) const;
  // A frozen primitive stays: eq. 12 >= keep, or the depth rescue (depth_rescue).
  bool Survives(const AccumulatedPrimitive& a) const;

  RectifiedGeometry geometry_;
  cv::Size size_;
  AccumulatorParams params_;
  std::vector<AccumulatedPrimitive> prims_;
  std::vector<int64_t> born_last_;
  int64_t next_id_ = 0;
  int64_t next_source_ = 0;
  int frame_ = 0;
  Eigen::Isometry3d X_C1E_ = Eigen::Isometry3d::Identity();
  double width_ = 0;
};

// Orientation distance of two image orientations in [0, π): min(|a − b|, π − |a − b|).
double OrientationDistance(double a, double b);

// The rotation axis of a rigid motion: its unit direction and its point nearest the origin. False for a
// motion without rotation (no axis).
bool MotionAxis(const Eigen::Isometry3d& motion, Eigen::Vector3d* direction, Eigen::Vector3d* point);

// How far [m] X lies from where stereo puts an occluding contour of a surface of revolution about the
// axis line (axis_point + w axis_dir): the point whose two view rays (from the camera centres c_left,
// c_right) are both tangent to one circle about the axis, which lies at r / cos(β/2) from it (β the
// angle between the rays). The larger in magnitude of the offset along the left ray (first order) and
// the excess of X's distance from the axis over r / cos(β/2). 0 for such a contour; +inf for parallel
// rays or X at a camera centre.
double OffTangency(const Eigen::Vector3d& X, const Eigen::Vector3d& c_left, const Eigen::Vector3d& c_right,
                   const Eigen::Vector3d& axis_dir, const Eigen::Vector3d& axis_point);

}  // namespace tb::objectbirth
