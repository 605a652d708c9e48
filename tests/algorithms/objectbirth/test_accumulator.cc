// The accumulator on a synthetic rig: a wire-frame cube turns 5° per frame about its vertical axis in
// front of a static random background. Closed-form expectations: the cube's primitives move as the
// given motion predicts and survive; the background does not and is forgotten; a wrong motion kills
// the cube too; the gripper boxes remove what lies inside them.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "algorithms/objectbirth/accumulator.h"

using namespace tb;
using namespace tb::objectbirth;

namespace {

constexpr double kF = 580, kCx = 320, kCy = 240, kB = 0.12;

StereoCalibration Rig() {
  StereoCalibration c;
  c.image_size = cv::Size(640, 480);
  c.P1 = (cv::Mat_<double>(3, 4) << kF, 0, kCx, 0, 0, kF, kCy, 0, 0, 0, 1, 0);
  c.P2 = (cv::Mat_<double>(3, 4) << kF, 0, kCx, -kF * kB, 0, kF, kCy, 0, 0, 0, 1, 0);
  return c;
}

struct Feature {
  Eigen::Vector3d X, t;
  bool object;
};

// Cube of side 6 cm centred at c: its 12 edges sampled every 5 mm (the object), and a static plane of
// random short edges 0.35 m behind it (the background).
std::vector<Feature> Scene(const Eigen::Vector3d& c, std::mt19937* rng) {
  std::vector<Feature> f;
  const double h = 0.03;
  for (int axis = 0; axis < 3; ++axis) {
    for (int s1 = -1; s1 <= 1; s1 += 2) {
      for (int s2 = -1; s2 <= 1; s2 += 2) {
        for (double u = -h + 0.0025; u < h; u += 0.005) {
          Eigen::Vector3d p, t = Eigen::Vector3d::Zero();
          p(axis) = u;
          p((axis + 1) % 3) = s1 * h;
          p((axis + 2) % 3) = s2 * h;
          t(axis) = 1;
          f.push_back({c + p, t, true});
        }
      }
    }
  }
  std::uniform_real_distribution<double> ux(-0.25, 0.25), uy(-0.18, 0.18), ang(0, M_PI);
  for (int i = 0; i < 300; ++i) {
    const double a = ang(*rng);
    f.push_back(
        {Eigen::Vector3d(ux(*rng), uy(*rng), c.z() + 0.35), Eigen::Vector3d(std::cos(a), std::sin(a), 0), false});
  }
  return f;
}

// "Perception" of the current features: both projections as 2D primitives, the 3D primitive itself
// (with a small slide along the contour: views resample contours at shifted points).
// alias_px > 0: every vertical cube edge primitive also gets a wrong stereo hypothesis (rank 1) that pairs
// its left primitive with a right primitive alias_px further left (a repeated contour of the object,
// moving with it), triangulated in closed form: z = f B / (d + alias_px) on the same left ray.
StereoPerception Perceive(const std::vector<Feature>& feats, const RectifiedGeometry& g, std::mt19937* rng,
                          std::vector<bool>* is_object, double depth_noise = 0.0, double alias_px = 0.0,
                          int* aliases = nullptr) {
  StereoPerception s;
  std::uniform_real_distribution<double> slide(-0.0015, 0.0015);
  std::normal_distribution<double> along_ray(0.0, 1.0);
  is_object->clear();
  for (const Feature& f : feats) {
    Primitive3D p;
    p.X = f.X + slide(*rng) * f.t;
    p.t = f.t;
    cv::Point2d pl, pr;
    double tl, tr;
    if (!ProjectPrimitive(p, g, 0, &pl, &tl) || !ProjectPrimitive(p, g, 1, &pr, &tr)) continue;
    if (pl.x < 0 || pl.x > 639 || pl.y < 0 || pl.y > 479 || pr.x < 0 || pr.x > 639 || pr.y < 0 || pr.y > 479) continue;
    Primitive2D l, r;
    l.pos = pl, l.theta = tl, r.pos = pr, r.theta = tr;
    // Stereo depth error: along the line of sight, after the projections were taken.
    if (depth_noise > 0) p.X += depth_noise * along_ray(*rng) * p.X.normalized();
    p.left = static_cast<int>(s.left.size());
    p.right = static_cast<int>(s.right.size());
    p.left_pos = pl;  // the stereo pair (the depth test reads its disparity)
    p.right_pos = pr;
    s.left.push_back(l);
    s.right.push_back(r);
    s.primitives.push_back(p);
    is_object->push_back(f.object);
  }
  if (aliases != nullptr) *aliases = 0;
  const size_t n = s.primitives.size();
  for (size_t k = 0; alias_px > 0 && k < n; ++k) {
    if (!(*is_object)[k] || std::abs(s.primitives[k].t.y()) < 0.99) continue;
    const Primitive2D& l = s.left[static_cast<size_t>(s.primitives[k].left)];
    Primitive2D r = s.right[static_cast<size_t>(s.primitives[k].right)];
    r.pos.x -= alias_px;
    const double d = l.pos.x - r.pos.x, z = kF * kB / d;
    Primitive3D q = s.primitives[k];
    q.X = Eigen::Vector3d((l.pos.x - kCx) * z / kF, (l.pos.y - kCy) * z / kF, z);
    q.right = static_cast<int>(s.right.size());
    q.right_pos = r.pos;
    q.hypothesis_rank = 1;
    s.right.push_back(r);
    s.primitives.push_back(q);
    is_object->push_back(false);  // not a point of the cube
    if (aliases != nullptr) ++*aliases;
  }
  return s;
}

struct Run {
  std::unique_ptr<Accumulator> acc;
  int model_object = 0, model_background = 0, extracted_object = 0;
  double mean_edge_distance = 0;  // of the model primitives [m]
  std::vector<FrameUpdate> updates;
  int aliases_first = 0;  // wrong hypotheses offered in frame 0
};

// `wrong_motion`: the accumulator is told the cube stands still.
Run Simulate(int frames, bool wrong_motion, const AccumulatorParams& params, const Eigen::Isometry3d& X_C1E,
             double width, double depth_noise = 0.0, double alias_px = 0.0) {
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(Rig());
  Run out;
  out.acc = std::make_unique<Accumulator>(g, cv::Size(640, 480), params);
  Accumulator* acc = out.acc.get();
  std::mt19937 rng(7);
  const Eigen::Vector3d c(0, 0, 0.5);
  std::vector<Feature> feats = Scene(c, &rng);
  // Turn about the vertical (camera −y) axis through the cube centre.
  Eigen::Isometry3d step =
      Eigen::Translation3d(c) * Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()) * Eigen::Translation3d(-c);
  std::vector<bool> is_object;
  for (int f = 0; f < frames; ++f) {
    if (f > 0) {
      for (Feature& ft : feats) {
        if (ft.object) ft.X = step * ft.X, ft.t = step.linear() * ft.t;
      }
    }
    int aliases = 0;
    const StereoPerception s = Perceive(feats, g, &rng, &is_object, depth_noise, alias_px, &aliases);
    if (f == 0) out.aliases_first = aliases;
    out.updates.push_back(acc->Update(s, wrong_motion ? Eigen::Isometry3d::Identity() : step, X_C1E, width));
  }
  out.extracted_object = 0;
  for (bool o : is_object) out.extracted_object += o ? 1 : 0;  // aliases are marked false
  // Label the model by its distance to the cube's current edges (closed form: an axis-aligned cube
  // in the cube's own frame).
  const Eigen::Isometry3d to_cube = Eigen::Translation3d(c) *
                                    Eigen::AngleAxisd(5 * M_PI / 180 * (frames - 1), Eigen::Vector3d::UnitY()) *
                                    Eigen::Translation3d(-c);
  for (const AccumulatedPrimitive& a : acc->Model()) {
    const Eigen::Vector3d q = to_cube.inverse() * a.p.X - c;
    // Distance to the nearest cube edge: two coordinates at ±h, one within [−h, h].
    Eigen::Vector3d d = (q.cwiseAbs() - Eigen::Vector3d::Constant(0.03)).cwiseAbs();
    std::sort(d.data(), d.data() + 3);
    const bool on_edge = std::hypot(d(0), d(1)) < 0.002;
    (on_edge ? out.model_object : out.model_background)++;
    out.mean_edge_distance += std::hypot(d(0), d(1));
  }
  if (out.model_object + out.model_background > 0) out.mean_edge_distance /= out.model_object + out.model_background;
  return out;
}

}  // namespace

TEST_CASE("the turning cube is kept and the static background forgotten", "[objectbirth]") {
  AccumulatorParams p;
  p.remove_gripper = false;
  const Run r = Simulate(12, false, p, Eigen::Isometry3d::Identity(), 0.05);
  INFO("model: object " << r.model_object << ", background " << r.model_background << "; extracted object "
                        << r.extracted_object);
  CHECK(r.model_background <= r.model_object / 50);  // precision >= 98 %
  CHECK(r.model_object >= r.extracted_object * 8 / 10);
  // Nothing is explained twice: the cube is not re-added each frame, the background is.
  CHECK(r.updates.back().explained >= r.extracted_object * 8 / 10);
  CHECK(r.updates.back().forgotten > 100);
}

TEST_CASE("multiple hypotheses: a wrong alternative is born, not confirmed and forgotten, rank 0 only by default",
          "[objectbirth][hypotheses]") {
  AccumulatorParams p;
  p.remove_gripper = false;
  const Run one = Simulate(12, false, p, Eigen::Isometry3d::Identity(), 0.05, 0.0, 40.0);
  p.all_hypotheses = true;
  const Run all = Simulate(12, false, p, Eigen::Isometry3d::Identity(), 0.05, 0.0, 40.0);
  REQUIRE(all.aliases_first == 4 * 12);  // the 4 vertical edges, sampled every 5 mm over 6 cm
  // Frame 0 adds everything offered: rank 0 only by default, rank 0 and the aliases with all_hypotheses.
  CHECK(all.updates[0].added == one.updates[0].added + all.aliases_first);
  CHECK(one.updates[0].extracted + all.aliases_first == all.updates[0].extracted);
  INFO("K=1 model: object " << one.model_object << ", other " << one.model_background << "; all hypotheses: object "
                            << all.model_object << ", other " << all.model_background);
  // The aliases lie 11 cm in front of the cube: after the turn they are off the cube's edges, so the
  // eq. 12 confidence forgets them and the model's precision stays that of rank 0 alone.
  CHECK(all.model_background <= all.model_object / 50);
  CHECK(all.model_object >= one.model_object * 95 / 100);
}

TEST_CASE("a wrong motion prediction confirms nothing on the moving object", "[objectbirth]") {
  AccumulatorParams p;
  p.remove_gripper = false;
  const Run r = Simulate(12, true, p, Eigen::Isometry3d::Identity(), 0.05);
  INFO("model: object " << r.model_object << ", background " << r.model_background);
  // Told "no motion", the static background is what survives, and the cube's off-axis edges die.
  CHECK(r.model_background > 200);
  CHECK(r.model_object < r.extracted_object / 2);
}

TEST_CASE("without pruning nothing is forgotten and everything is in the model", "[objectbirth]") {
  AccumulatorParams p;
  p.remove_gripper = false;
  p.prune = false;
  const Run r = Simulate(8, false, p, Eigen::Isometry3d::Identity(), 0.05);
  for (const FrameUpdate& u : r.updates) CHECK(u.forgotten == 0);
  CHECK(r.model_background > 300 * 6);  // the background is re-added every frame
}

TEST_CASE("primitives inside the gripper's boxes are removed", "[objectbirth]") {
  AccumulatorParams p;
  // The TCP at the cube's top face centre, approach (z) pointing down into the cube (camera +y).
  Eigen::Isometry3d X_C1E = Eigen::Isometry3d::Identity();
  X_C1E.linear() << 1, 0, 0, 0, 0, 1, 0, -1, 0;  // columns: x = (1,0,0), y = (0,0,-1), z = (0,1,0)
  X_C1E.translation() = Eigen::Vector3d(0, -0.03, 0.5);
  const Run r = Simulate(2, false, p, X_C1E, 0.05);
  CHECK(r.updates[0].gripper_removed > 0);
  for (const AccumulatedPrimitive& a : r.acc->primitives()) {
    CHECK_FALSE(p.gripper.Contains(X_C1E.inverse() * a.p.X, 0.05));
  }
}

TEST_CASE("gripper boxes follow the jaw width, orientation distance wraps at pi", "[objectbirth]") {
  GripperBoxes b;
  b.margin = 0;
  CHECK(b.Contains(Eigen::Vector3d(0, 0.04 + 0.009, 0), 0.08));   // inside the left finger at 8 cm
  CHECK_FALSE(b.Contains(Eigen::Vector3d(0, 0.02, 0), 0.08));     // between the jaws: the object
  CHECK(b.Contains(Eigen::Vector3d(0, -0.02 - 0.009, 0), 0.04));  // right finger at 4 cm
  CHECK(b.Contains(Eigen::Vector3d(0, 0.07, -0.08), 0.04));       // the palm
  CHECK(OrientationDistance(0.05, M_PI - 0.05) == Approx(0.1));
  CHECK(OrientationDistance(1.0, 1.2) == Approx(0.2));
}

TEST_CASE("averaging positions over confirming views reduces stereo depth noise on a rigid object", "[objectbirth]") {
  AccumulatorParams p = AccumulatorParams::Paper();  // measured under the paper's confirmation
  p.remove_gripper = false;
  p.refine_positions = false;
  // Under the integration that lets every hit be explained: with explain_nearest_only the cube's other
  // samples within r_2D of a confirmed prediction are born anew each frame, with fewer views to average,
  // and the mean distance no longer falls (refine_positions is off by default either way).
  p.explain_nearest_only = false;
  const Run plain = Simulate(14, false, p, Eigen::Isometry3d::Identity(), 0.05, 0.002);
  p.refine_positions = true;
  const Run refined = Simulate(14, false, p, Eigen::Isometry3d::Identity(), 0.05, 0.002);
  INFO("mean distance to the cube's edges: plain " << plain.mean_edge_distance << " m, refined "
                                                   << refined.mean_edge_distance << " m");
  // Background primitives are far (> 1 cm) from the cube's edges: keep the comparison to cube-like models.
  REQUIRE(plain.model_object > 50);
  CHECK(refined.mean_edge_distance < 0.8 * plain.mean_edge_distance);
}

TEST_CASE("a confirmed prediction explains only its nearest 2D primitive: a parallel contour beside it is added",
          "[objectbirth]") {
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(Rig());
  // A vertical contour at 0.5 m on the optical axis, and a second one 3 px to its right at the same depth
  // (within r_2D = 5.5 px of the first one's prediction, same orientation).
  const double z = 0.5, dx = 3.0 * z / kF;
  auto perceive = [&](bool second) {
    StereoPerception s;
    for (int k = 0; k < (second ? 2 : 1); ++k) {
      Primitive3D p;
      p.X = Eigen::Vector3d(k * dx, 0, z);
      p.t = Eigen::Vector3d::UnitY();
      Primitive2D l, r;
      REQUIRE(ProjectPrimitive(p, g, 0, &l.pos, &l.theta));
      REQUIRE(ProjectPrimitive(p, g, 1, &r.pos, &r.theta));
      p.left_pos = l.pos;
      p.right_pos = r.pos;
      p.left = static_cast<int>(s.left.size());
      p.right = static_cast<int>(s.right.size());
      s.left.push_back(l);
      s.right.push_back(r);
      s.primitives.push_back(p);
    }
    return s;
  };
  for (bool nearest : {true, false}) {
    AccumulatorParams p;
    p.remove_gripper = false;
    p.explain_nearest_only = nearest;
    Accumulator acc(g, cv::Size(640, 480), p);
    acc.Update(perceive(false), Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), 0.05);
    const FrameUpdate u =
        acc.Update(perceive(true), Eigen::Isometry3d::Identity(), Eigen::Isometry3d::Identity(), 0.05);
    INFO("explain_nearest_only " << nearest);
    CHECK(u.confirmed == 1);
    // The first contour's own observation is explained either way; the second one only if every hit is.
    CHECK(u.explained == (nearest ? 1 : 2));
    CHECK(u.added == (nearest ? 1 : 0));
    CHECK(acc.primitives().size() == (nearest ? 2u : 1u));
  }
}

namespace {

// One vertical contour A at depth z on the optical axis, seen without motion. Its true right image is at
// disparity d = f B / z. A second right-image primitive C lies `gap_px` further left on the same rows
// (some other contour's right image). Frame 0 offers A twice: the true pair (rank 0) and a wrong
// hypothesis (rank 1) pairing A with C, triangulated in closed form at z' = f B / (d + gap). The
// candidates of A in every frame are the matcher's list: the true pair only from frame 1 on, so the
// wrong hypothesis's prediction lands on A in the left image and on C in the right one (both within
// r_2D) while its disparity d + gap is no candidate of A.
// wrong_first: the wrong hypothesis is the rank-0 one (the matcher preferred it) and the true one rank 1.
StereoPerception ContourWithDistractor(const RectifiedGeometry& g, double z, double gap_px, bool first,
                                       bool wrong_first = false) {
  StereoPerception s;
  Primitive3D p;
  p.X = Eigen::Vector3d(0, 0, z);
  p.t = Eigen::Vector3d::UnitY();
  Primitive2D l, r, c;
  REQUIRE(ProjectPrimitive(p, g, 0, &l.pos, &l.theta));
  REQUIRE(ProjectPrimitive(p, g, 1, &r.pos, &r.theta));
  c = r;
  c.pos.x -= gap_px;
  s.left = {l};
  s.right = {r, c};
  p.left = 0;
  p.right = 0;
  p.left_pos = l.pos;
  p.right_pos = r.pos;
  s.primitives.push_back(p);
  StereoHypothesis h;
  h.left = 0;
  h.right = 0;
  h.disparity = l.pos.x - r.pos.x;
  h.right_point = r.pos;
  s.matches.hypotheses.push_back(h);
  if (first) {
    const double d = l.pos.x - c.pos.x, zw = kF * kB / d;
    Primitive3D q = p;
    q.X = Eigen::Vector3d((l.pos.x - kCx) * zw / kF, (l.pos.y - kCy) * zw / kF, zw);
    q.right = 1;
    q.right_pos = c.pos;
    q.hypothesis_rank = 1;
    s.primitives.push_back(q);
    h.right = 1;
    h.disparity = d;
    h.right_point = c.pos;
    s.matches.hypotheses.push_back(h);
    if (wrong_first) {
      std::swap(s.primitives[0].hypothesis_rank, s.primitives[1].hypothesis_rank);
      std::swap(s.primitives[0], s.primitives[1]);  // rank 0 first, as the front end orders them
      std::swap(s.matches.hypotheses[0], s.matches.hypotheses[1]);
    }
  }
  s.matches.first = {0, static_cast<int>(s.matches.hypotheses.size())};
  s.matches.best = {0};
  return s;
}

}  // namespace

TEST_CASE("the depth test rejects a wrong hypothesis whose two projections each land on an unrelated contour",
          "[objectbirth][hypotheses]") {
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(Rig());
  const double z = 0.5, gap = 4.0;  // d = 580 · 0.12 / 0.5 = 139.2 px; the wrong one at 143.2 px, z' = 0.486 m
  for (double tol : {0.0, 1.5}) {
    AccumulatorParams p;
    p.remove_gripper = false;
    p.all_hypotheses = true;
    p.confirm.disparity_px = tol;
    Accumulator acc(g, cv::Size(640, 480), p);
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    for (int f = 0; f < 6; ++f) acc.Update(ContourWithDistractor(g, z, gap, f == 0), I, I, 0.05);
    INFO("disparity_px " << tol);
    std::vector<double> depths;
    for (const AccumulatedPrimitive& a : acc.Model()) depths.push_back(a.p.X.z());
    std::sort(depths.begin(), depths.end());
    if (tol == 0.0) {
      // The 2D test alone: A in the left image and C (4 px < r_2D) in the right one confirm the wrong
      // depth every frame, and it joins the model beside the right one.
      REQUIRE(depths.size() == 2u);
      CHECK(depths[0] == Approx(kF * kB / (kF * kB / z + gap)).margin(1e-9));
      CHECK(depths[1] == Approx(z).margin(1e-9));
    } else {
      // With the depth test the wrong one (disparity off by 4 px > 1.5 px) is never confirmed, m = 0 of 5.
      REQUIRE(depths.size() == 1u);
      CHECK(depths[0] == Approx(z).margin(1e-9));
    }
  }
}

TEST_CASE("competing hypotheses of one 2D primitive: only the best-confirmed survives, no sibling is reborn",
          "[objectbirth][hypotheses]") {
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(Rig());
  // Without motion both hypotheses are genuinely ambiguous: both are confirmed 5 of 5 times (the 2D
  // test). Competing, the tie goes to rank 0, and the sibling is deleted once it is decided.
  for (bool compete : {false, true}) {
    AccumulatorParams p;
    p.remove_gripper = false;
    p.all_hypotheses = true;
    p.compete_hypotheses = compete;
    Accumulator acc(g, cv::Size(640, 480), p);
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    std::vector<FrameUpdate> us;
    // The wrong pair stays a candidate (and a 3D primitive) in every frame here.
    for (int f = 0; f < 7; ++f) {
      StereoPerception s = ContourWithDistractor(g, 0.5, 4.0, true);
      us.push_back(acc.Update(s, I, I, 0.05));
    }
    INFO("compete " << compete);
    // Frames 1 to 6: both predictions confirmed; each explains its own pair, nothing is added.
    for (size_t f = 1; f < us.size(); ++f) CHECK(us[f].added == 0);
    const std::vector<AccumulatedPrimitive> model = acc.Model();
    if (!compete) {
      CHECK(model.size() == 2u);
    } else {
      REQUIRE(model.size() == 1u);
      CHECK(model[0].p.hypothesis_rank == 0);
      CHECK(model[0].p.X.z() == Approx(0.5).margin(1e-9));
      CHECK(us[5].forgotten == 1);  // decided at its 5th prediction (frame 5)
    }
  }
  // The sibling rule: once the true pair's prediction is confirmed and explains A, a new wrong
  // hypothesis of A (a third right primitive, never seen before) is not born when competing.
  for (bool compete : {false, true}) {
    AccumulatorParams p;
    p.remove_gripper = false;
    p.all_hypotheses = true;
    p.compete_hypotheses = compete;
    Accumulator acc(g, cv::Size(640, 480), p);
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    acc.Update(ContourWithDistractor(g, 0.5, 4.0, false), I, I, 0.05);
    StereoPerception s = ContourWithDistractor(g, 0.5, 20.0, true);  // the new alternative 20 px off
    const FrameUpdate u = acc.Update(s, I, I, 0.05);
    INFO("compete " << compete);
    CHECK(u.confirmed == 1);
    CHECK(u.added == (compete ? 0 : 1));
  }
}

TEST_CASE("competing hypotheses: the motion's depth verdict beats the stereo rank", "[objectbirth][hypotheses]") {
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(Rig());
  // Frame 0: the matcher ranks the wrong pair (A with C, 4 px off) first and the true pair second. From
  // frame 1 on, A's only stereo candidate is the true pair, while C stays in the right image within
  // r_2D of the wrong hypothesis's prediction. The 2D test confirms both 5 of 5 times; only the true
  // one's predicted disparity agrees with a candidate of A, so it wins on depth-consistent confirmations
  // (m_depth 5 against 0). Ranked by confirmations alone (depth_agree_px = 0) the tie goes to the
  // stereo rank: the wrong one.
  for (double tol : {1.5, 0.0}) {
    AccumulatorParams p = AccumulatorParams::Paper();  // the 2D test confirms both
    p.remove_gripper = false;
    p.all_hypotheses = true;
    p.compete_hypotheses = true;
    p.depth_agree_px = tol;
    Accumulator acc(g, cv::Size(640, 480), p);
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    for (int f = 0; f < 6; ++f) acc.Update(ContourWithDistractor(g, 0.5, 4.0, f == 0, true), I, I, 0.05);
    INFO("depth_agree_px " << tol);
    const std::vector<AccumulatedPrimitive> model = acc.Model();
    REQUIRE(model.size() == 1u);
    CHECK(model[0].m == 5);
    const double z_wrong = kF * kB / (kF * kB / 0.5 + 4.0);
    if (tol > 0) {
      CHECK(model[0].m_depth == 5);
      CHECK(model[0].p.hypothesis_rank == 1);
      CHECK(model[0].p.X.z() == Approx(0.5).margin(1e-9));
    } else {
      CHECK(model[0].p.hypothesis_rank == 0);
      CHECK(model[0].p.X.z() == Approx(z_wrong).margin(1e-9));
    }
  }
}

TEST_CASE("the depth rescue keeps a 3-of-5 primitive whose confirmations agree in depth, not a wrong one",
          "[objectbirth][hypotheses]") {
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(Rig());
  // Frames 1 to 5: the contour is extracted in frames 1, 3 and 5 only (m = 3 of 5: eq. 12 gives 0.37 <
  // 0.5, forgotten by the paper's rule). The true hypothesis's three confirmations agree with A's stereo
  // candidate (m_depth 3); the wrong one (A with C, 4 px off, a candidate in frame 0 only) is confirmed
  // by the 2D test in the same frames with m_depth 0.
  REQUIRE(BayesPosterior(5, 3, AccumulatorParams::Paper().bayes) < AccumulatorParams::Paper().bayes.keep);
  for (int rescue : {0, 3}) {
    AccumulatorParams p = AccumulatorParams::Paper();  // the 2D test, 4 of 5
    p.remove_gripper = false;
    p.all_hypotheses = true;
    p.depth_rescue = rescue;
    p.depth_agree_px = 1.5;
    Accumulator acc(g, cv::Size(640, 480), p);
    const Eigen::Isometry3d I = Eigen::Isometry3d::Identity();
    for (int f = 0; f < 6; ++f) {
      const bool seen = f == 0 || f % 2 == 1;
      acc.Update(seen ? ContourWithDistractor(g, 0.5, 4.0, f == 0) : StereoPerception(), I, I, 0.05);
    }
    INFO("depth_rescue " << rescue);
    const std::vector<AccumulatedPrimitive> model = acc.Model();
    if (rescue == 0) {
      CHECK(model.empty());
    } else {
      REQUIRE(model.size() == 1u);
      CHECK(model[0].m == 3);
      CHECK(model[0].m_depth == 3);
      CHECK(model[0].p.X.z() == Approx(0.5).margin(1e-9));
    }
  }
}

TEST_CASE("the default confirmation: depth test and 3 of 5, the paper's rules reachable", "[objectbirth]") {
  const AccumulatorParams d, paper = AccumulatorParams::Paper();
  CHECK(d.confirm.disparity_px == 4.0);
  CHECK(d.confirm.t_theta_deg == 8.0);
  CHECK(paper.confirm.disparity_px == 0.0);
  CHECK(paper.confirm.t_theta_deg == 15.0);
  CHECK(d.confirm.r2d_px == paper.confirm.r2d_px);
  CHECK(d.generator_min == 3);  // contour generators, beyond the paper
  CHECK(paper.generator_min == 0);
  // eq. 12 in closed form with alpha 0.46, beta 0.83, gamma 0.41 at n = 5: m = 2 gives 0.077, m = 3
  // 0.370, m = 4 0.805; the default cut 0.3 keeps m >= 3, the paper's 0.5 m >= 4.
  auto post = [](int m) {
    const double a = 0.46, b = 0.83, g = 0.41;
    const double r = std::pow(b, m) * std::pow(1 - b, 5 - m) * a, w = std::pow(g, m) * std::pow(1 - g, 5 - m) * (1 - a);
    return r / (r + w);
  };
  for (int m = 0; m <= 5; ++m) {
    CHECK(BayesPosterior(5, m, d.bayes) == Approx(post(m)));
    CHECK((BayesPosterior(5, m, d.bayes) >= d.bayes.keep) == (m >= 3));
    CHECK((BayesPosterior(5, m, paper.bayes) >= paper.bayes.keep) == (m >= 4));
  }
}

namespace {
// The 2D (x, z) intersection of the two lines from cameras at (cl, 0) and (cr, 0) tangent to the
// circle of radius R about (ox, oz), on the side of larger x of each camera's view of it.
Eigen::Vector3d StereoContourPoint(double cl, double cr, double ox, double oz, double R) {
  auto tangent_dir = [&](double cx) {
    const double phi = std::atan2(ox - cx, oz) + std::asin(R / std::hypot(ox - cx, oz));
    return Eigen::Vector2d(std::sin(phi), std::cos(phi));  // (x, z)
  };
  const Eigen::Vector2d dl = tangent_dir(cl), dr = tangent_dir(cr);
  // cl + s dl = cr + t dr
  Eigen::Matrix2d A;
  A << dl, -dr;
  const Eigen::Vector2d st = A.colPivHouseholderQr().solve(Eigen::Vector2d(cr - cl, 0));
  const Eigen::Vector2d p = Eigen::Vector2d(cl, 0) + st(0) * dl;
  return Eigen::Vector3d(p(0), 0, p(1));
}
}  // namespace

namespace {
// A cylinder (the bottle's radius 32.5 mm, 8 cm tall, axis along camera y through (0, 0, 0.38), where
// the birth presents a held object) turning 5° per frame about its own axis, in front of a static plane
// of random short edges 0.35 m behind it. Its two rims
// are fixed curves on it (sampled every 10°, resampled at a random phase each frame, as views resample
// contours); its occluding contours are not: as it turns about its axis they stay where they are in
// the camera frame (sampled every 5 mm where stereo puts them, the two cameras' tangents meeting),
// while the surface slides through them. Returns the model after `frames` frames, sorted by kind:
// on a rim, on the side wall away from the rims (contour generators), elsewhere.
struct CylinderModel {
  int rim = 0, wall = 0, other = 0, generators = 0;
};
CylinderModel TurnCylinder(const AccumulatorParams& params, int frames) {
  const RectifiedGeometry g = RectifiedGeometry::FromCalibration(Rig());
  Accumulator acc(g, cv::Size(640, 480), params);
  const Eigen::Vector3d c(0, 0, 0.38);
  const double R = 0.0325, h = 0.04;
  const Eigen::Isometry3d step =
      Eigen::Translation3d(c) * Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()) * Eigen::Translation3d(-c);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> phase(0, 10 * M_PI / 180), ux(-0.25, 0.25), uy(-0.18, 0.18), ang(0, M_PI);
  std::vector<Feature> background;
  for (int i = 0; i < 300; ++i) {
    const double a = ang(rng);
    background.push_back(
        {Eigen::Vector3d(ux(rng), uy(rng), c.z() + 0.35), Eigen::Vector3d(std::cos(a), std::sin(a), 0), false});
  }
  CylinderModel out;
  for (int f = 0; f < frames; ++f) {
    std::vector<Feature> feats = background;
    const double ph = phase(rng);
    for (double y : {-h, h}) {
      for (double a = ph; a < 2 * M_PI; a += 10 * M_PI / 180) {
        feats.push_back({c + Eigen::Vector3d(R * std::cos(a), y, R * std::sin(a)),
                         Eigen::Vector3d(-std::sin(a), 0, std::cos(a)), true});
      }
    }
    for (double sx : {1.0, -1.0}) {
      // Where stereo puts the contour: the two cameras' tangents meet (mirrored for the other side).
      Eigen::Vector3d foot = StereoContourPoint(sx > 0 ? 0 : -kB, sx > 0 ? kB : 0, sx * c.x(), c.z(), R);
      foot.x() *= sx;
      for (double y = -h + 0.005; y < h - 0.004; y += 0.005)
        feats.push_back({foot + Eigen::Vector3d(0, y, 0), Eigen::Vector3d::UnitY(), true});
    }
    std::vector<bool> is_object;
    const StereoPerception s = Perceive(feats, g, &rng, &is_object);
    out.generators += acc.Update(s, step, Eigen::Isometry3d::Identity(), 0.05).generators;
  }
  // The model in the cylinder's frame now (undo the turn so far).
  const Eigen::Isometry3d back = Eigen::Translation3d(c) *
                                 Eigen::AngleAxisd(-5 * M_PI / 180 * (frames - 1), Eigen::Vector3d::UnitY()) *
                                 Eigen::Translation3d(-c);
  for (const AccumulatedPrimitive& a : acc.Model()) {
    const Eigen::Vector3d q = back * a.p.X - c;
    const double radial = std::hypot(q.x(), q.z());
    if (std::abs(radial - R) > 0.002 || std::abs(q.y()) > h + 0.002)
      ++out.other;
    else if (std::abs(q.y()) > h - 0.003)
      ++out.rim;
    else
      ++out.wall;
  }
  return out;
}
}  // namespace

TEST_CASE(
    "contour generators: a turning cylinder's occluding contours are kept as surface points, the background "
    "is not",
    "[objectbirth]") {
  AccumulatorParams p;
  p.remove_gripper = false;
  p.generator_min = 0;
  const CylinderModel paper = TurnCylinder(p, 16);
  p.generator_min = 3;
  p.generator_sweep = false;
  const CylinderModel gen = TurnCylinder(p, 16);
  p.generator_sweep = true;  // the default
  const CylinderModel sweep = TurnCylinder(p, 16);
  INFO("without: rim " << paper.rim << " wall " << paper.wall << " other " << paper.other << "; with: rim " << gen.rim
                       << " wall " << gen.wall << " other " << gen.other << " generators " << gen.generators
                       << "; sweeping: rim " << sweep.rim << " wall " << sweep.wall << " other " << sweep.other);
  // The rims move as predicted and are kept either way; the static background is forgotten either way.
  CHECK(paper.rim > 40);
  CHECK(gen.rim >= paper.rim);
  CHECK(paper.other == 0);
  CHECK(gen.other == 0);
  // The paper's rule forgets the occluding contours: a prediction slides along the view ray, about
  // 1.4 px of disparity per frame here, and fails the 4 px depth test from the third frame on. As contour
  // generators they stay, on the wall: the 2 lines x 15 samples of frame 0, and again whenever no
  // confirmed prediction explains the contour (every third frame or so; 11 of the 16 frames can freeze).
  CHECK(paper.wall <= 5);
  CHECK(gen.wall >= 2 * 15 * 2);
  CHECK(gen.generators >= gen.wall - paper.wall);
  // Sweeping: a new primitive on each contour in every frame that can still freeze (frames 0-10 of 16),
  // up to 2 x 15 per frame, and still no background.
  CHECK(sweep.wall >= 2 * 15 * 8);
  CHECK(sweep.other == 0);
}

TEST_CASE("contour generator parameters are validated", "[objectbirth]") {
  AccumulatorParams p;
  p.generator_min = 6;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("generator_min"));
  p.generator_min = 3;
  p.generator_ray_tol = 0;
  CHECK_THROWS_WITH(p.ValidateOrThrow(), Catch::Contains("generator_ray_tol"));
}

TEST_CASE("the motion's axis and the stereo tangency of an occluding contour, in closed form", "[objectbirth]") {
  // A turn of 5° about the vertical line through (0.02, 0, 0.4).
  const Eigen::Vector3d q(0.02, 0, 0.4);
  const Eigen::Isometry3d m =
      Eigen::Translation3d(q) * Eigen::AngleAxisd(5 * M_PI / 180, Eigen::Vector3d::UnitY()) * Eigen::Translation3d(-q);
  Eigen::Vector3d u, a;
  REQUIRE(MotionAxis(m, &u, &a));
  CHECK(std::abs(u.dot(Eigen::Vector3d::UnitY())) == Approx(1.0));
  CHECK((a - Eigen::Vector3d(0.02, 0, 0.4)).norm() < 1e-9);  // the axis point nearest the origin
  CHECK_FALSE(MotionAxis(Eigen::Isometry3d(Eigen::Translation3d(0.01, 0, 0)), &u, &a));
  // Both cameras' tangents to the circle of radius R about the axis meet at X: where stereo puts the
  // contour (outside the circle by R (1 / cos(β/2) − 1)).
  const double R = 0.0325;
  const Eigen::Vector3d cl(0, 0, 0), cr(kB, 0, 0);
  const Eigen::Vector3d X = StereoContourPoint(0, kB, q.x(), q.z(), R);
  const Eigen::Vector3d vl = X.normalized(), vr = (X - cr).normalized();
  const double beta = std::acos(vl.dot(vr));
  CHECK((X - q).norm() == Approx(R / std::cos(beta / 2)).epsilon(1e-9));
  CHECK(OffTangency(X, cl, cr, u, a) == Approx(0.0).margin(1e-9));
  // Along the left ray: first order in the offset.
  CHECK(OffTangency(X + 0.002 * vl, cl, cr, u, a) == Approx(0.002).epsilon(0.1));
  CHECK(OffTangency(X - 0.002 * vl, cl, cr, u, a) == Approx(-0.002).epsilon(0.1));
  // The axis is vertical and so is a silhouette line: a point above X on it is a contour point too.
  const Eigen::Vector3d above = X + Eigen::Vector3d(0, 0.05, 0);
  CHECK(OffTangency(above, cl, cr, u, a) == Approx(0.0).margin(1e-9));
  // A static background point 0.3 m behind the axis on the same left ray is far off.
  CHECK(std::abs(OffTangency(X + 0.3 * vl, cl, cr, u, a)) > 0.1);
  CHECK(std::isinf(OffTangency(cl, cl, cr, u, a)));
}
