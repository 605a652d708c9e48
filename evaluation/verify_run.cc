#include "evaluation/verify_run.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <memory>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "algorithms/haptics/touch_readout.h"
#include "algorithms/surfaces/front_end_adapter.h"
#include "algorithms/surfaces/monos.h"
#include "devices/motion.h"
#include "evaluation/scene_capture.h"
#include "sim/layout_randomiser.h"
#include "sim/sim_rig.h"
#include "sim/world.h"

namespace tb {
namespace {

using WallClock = std::chrono::steady_clock;
double Ms(WallClock::time_point a, WallClock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

// The probe cap of models/gripper/gripper_probe.xml: its tip frame in the TCP frame (the tool geometry
// the host knows): 65 mm along the approach axis, axes parallel to the TCP's.
Eigen::Isometry3d ProbeTipInTcp() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 0.065);
  return X;
}

// The probe gripper's collision boxes in the TCP frame (models/gripper/gripper_probe.xml, jaws 30 mm open):
// the palm, the two fingers with their pads, the stalk and the cap (the last two lead the approach).
std::vector<surfaces::ToolBox> ProbeToolBoxes() {
  auto box = [](const char* name, const Eigen::Vector3d& c, const Eigen::Vector3d& h, bool sensor) {
    surfaces::ToolBox b;
    b.name = name;
    b.centre = c;
    b.half = h;
    b.sensor = sensor;
    return b;
  };
  return {box("palm", {0, 0, -0.065}, {0.03, 0.075, 0.02}, false),
          box("left finger", {0, 0.024, -0.015}, {0.01, 0.009, 0.03}, false),
          box("right finger", {0, -0.024, -0.015}, {0.01, 0.009, 0.03}, false),
          box("probe stalk", {0, 0, 0.007}, {0.004, 0.004, 0.052}, true),
          box("probe cap", {0, 0, 0.062}, {0.01, 0.01, 0.003}, true)};
}

void Check(const Status& s, const std::string& what) {
  if (!s.ok()) throw std::runtime_error(what + ": " + s.ToString());
}

}  // namespace

surfaces::ProbeParams EffectiveProbeParams(const SurfaceRunOptions& options) {
  surfaces::ProbeParams pp = options.probe_params;
  pp.X_ET = ProbeTipInTcp();
  if (options.plan_probes) pp.tool = ProbeToolBoxes();
  return pp;
}

SurfaceRun RunSurfaceVerification(const SurfaceRunOptions& options) {
  SurfaceRun run;
  run.scene_path = ResolveScenePath(options.scene);
  SimRigOptions ro;
  ro.fingertips = options.fingertips;
  SimRig rig(run.scene_path, ro);
  if (options.layout_seed) {
    std::vector<ObjectRandomisation> spec = options.randomise.empty()
                                                ? DefaultRandomisation(rig.world(), 0.03, 3.14159265358979, false)
                                                : options.randomise;
    LayoutRandomiser layout(&rig.world(), spec);
    rig.world().Reset();
    layout.Apply(*options.layout_seed);
    Check(rig.Resync(), run.scene_path + ": resync after the layout");
  }
  Robot& robot = rig.robot();
  // Jaws 30 mm open: the pads (±15 mm) clear the 20 mm probe cap, the fingers stay close to the probe
  // axis; then let the scene settle.
  GripperCommand open;
  open.width = 0.03;
  open.speed = 0.1;
  Check(GripperMoveAndWait(robot, open).status, run.scene_path + ": opening the jaws");
  // The probe would reach into the top of the view from the parked pose: lift the tool 0.1 m first.
  {
    Result<EndEffectorState> st = robot.arm->Read();
    Check(st.status, run.scene_path + ": arm");
    Pose up = st.value.setpoint;
    up.translation().z() += 0.1;
    Guard free;
    free.max_force = 0;
    free.max_touch = 0;
    const MoveResult m = MoveLinear(robot, up, 0.1, free);
    if (m.stop != MoveStop::kReached)
      throw std::runtime_error(run.scene_path + ": lifting the tool: " + ToString(m.stop));
  }
  Check(Wait(robot, options.settle_time), run.scene_path + ": settling");

  // Vision.
  SimStereoCamera camera(rig.world(), options.camera);
  Check(camera.Configure(), run.scene_path + ": camera");
  Check(camera.Activate(), run.scene_path + ": camera");
  Result<StereoFrame> frame = camera.Capture();
  Check(frame.status, run.scene_path + ": capture");
  Result<StereoTruth> truth = camera.RenderTruth();
  Check(truth.status, run.scene_path + ": ground truth");
  run.calibration = camera.calibration();
  run.left = frame.value.left;
  const auto t0 = WallClock::now();
  StereoFrontEnd fe(run.calibration, options.front_end);
  const StereoPerception per = fe.Process(frame.value.left, frame.value.right);
  const auto t1 = WallClock::now();
  run.edge_positions = surfaces::EdgePositions(per);
  const surfaces::MonoGrid grid = surfaces::ExtractMonos(frame.value.left, run.edge_positions, options.monos);
  const std::vector<surfaces::VotingEdge> edges = surfaces::EdgesFromPerception(per);
  run.prediction =
      surfaces::PredictSurfaces(grid, edges, surfaces::LeftCameraProjection(run.calibration), options.voting);
  const auto t2 = WallClock::now();
  run.front_end_ms = Ms(t0, t1);
  run.surfaces_ms = Ms(t1, t2);
  run.truths = MonoTruths(run.prediction, truth.value, run.calibration, rig.world().model(), rig.world().data());
  (void)camera.Cleanup();
  {
    const mjModel* m = rig.world().model();
    for (const MonoTruth& t : run.truths) {
      if (!t.valid || run.class_names.count(t.surface_class)) continue;
      const int g = t.surface_class / 8, face = t.surface_class % 8;
      const char* name = g >= 0 && g < m->ngeom ? mj_id2name(m, mjOBJ_GEOM, g) : nullptr;
      std::string label = name ? name : ("geom" + std::to_string(g));
      if (g >= 0 && g < m->ngeom && m->geom_type[g] == mjGEOM_BOX) {
        label += std::string("/") + ((face % 2) ? "+" : "-") + "xyz"[face / 2];
      } else if (g >= 0 && g < m->ngeom && m->geom_type[g] == mjGEOM_CYLINDER) {
        label += face == 0 ? "/side" : face == 1 ? "/top" : "/bottom";
      }
      run.class_names[t.surface_class] = label;
    }
  }

  // Touch: surfaces largest first, candidates by ProbeOrder, in the world frame.
  const Eigen::Isometry3d& X_WC = run.calibration.X_WC1;
  std::vector<int> order;
  for (const auto& s : run.prediction.surfaces) order.push_back(s.id);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return run.prediction.surfaces[static_cast<size_t>(a)].members.size() >
           run.prediction.surfaces[static_cast<size_t>(b)].members.size();
  });
  if (static_cast<int>(order.size()) > options.max_surfaces) order.resize(static_cast<size_t>(options.max_surfaces));
  run.probed_surfaces = order;
  run.accepted.assign(run.prediction.surfaces.size(), 0);
  if (options.probe) {
    std::vector<surfaces::SurfaceToProbe> todo;
    for (int id : order) {
      const surfaces::PredictedSurface& s = run.prediction.surfaces[static_cast<size_t>(id)];
      // Clearance: grid steps (4-neighbour BFS) from each member to the nearest cell not on this surface.
      std::vector<Eigen::Vector3d> pts;
      std::vector<int> clearance;
      const auto cell = [&grid](int r, int c) {
        return static_cast<size_t>(r) * static_cast<size_t>(grid.cols) + static_cast<size_t>(c);
      };
      std::vector<int> dist(static_cast<size_t>(grid.rows) * static_cast<size_t>(grid.cols), -1);
      std::vector<int> queue;
      for (int r = 0; r < grid.rows; ++r)
        for (int c = 0; c < grid.cols; ++c) {
          const int j = grid.at(r, c);
          if (j < 0 || run.prediction.monos[static_cast<size_t>(j)].surface != id) {
            dist[cell(r, c)] = 0;
            queue.push_back(r * grid.cols + c);
          }
        }
      for (size_t q = 0; q < queue.size(); ++q) {
        const int r = queue[q] / grid.cols, c = queue[q] % grid.cols;
        const int nb[4][2] = {{0, 1}, {1, 0}, {0, -1}, {-1, 0}};
        for (const auto& d : nb) {
          const int rr = r + d[0], cc = c + d[1];
          if (rr < 0 || cc < 0 || rr >= grid.rows || cc >= grid.cols) continue;
          int& v = dist[cell(rr, cc)];
          if (v >= 0) continue;
          v = dist[static_cast<size_t>(queue[q])] + 1;
          queue.push_back(rr * grid.cols + cc);
        }
      }
      for (int m : s.members) {
        const surfaces::Mono3D& o = run.prediction.monos[static_cast<size_t>(m)];
        pts.push_back(X_WC * o.X);
        clearance.push_back(dist[cell(o.mono.row, o.mono.col)]);
      }
      surfaces::SurfaceToProbe t;
      t.id = id;
      for (int k : surfaces::ProbeOrder(pts, clearance)) {
        const surfaces::Mono3D& o = run.prediction.monos[static_cast<size_t>(s.members[static_cast<size_t>(k)])];
        haptics::VisualMono vm;
        vm.M = X_WC * o.X;
        vm.n = X_WC.linear() * o.n;
        vm.c = Eigen::Vector3d(o.mono.c[0], o.mono.c[1], o.mono.c[2]);
        t.mono_ids.push_back(s.members[static_cast<size_t>(k)]);
        t.monos.push_back(vm);
      }
      todo.push_back(std::move(t));
    }
    const surfaces::ProbeParams pp = EffectiveProbeParams(options);
    // Planning: what vision saw — the stereo 3D edges, world frame — and the table top the robot stands on
    // (the zero calibration's reference surface).
    surfaces::ProbeScene scene;
    if (options.plan_probes) {
      scene.floor_z = options.calibration_point.z();
      for (const surfaces::VotingEdge& e : edges)
        if (e.has_3d) {
          scene.points.push_back(X_WC * e.X);
          scene.point_surface.push_back(-1);
        }
      if (options.plan_with_monos)
        for (const surfaces::Mono3D& o : run.prediction.monos)
          if (o.predicted) {
            scene.points.push_back(X_WC * o.X);
            scene.point_surface.push_back(o.surface);
          }
    }
    surfaces::ProbeTip tip;
    tip.model = options.fingertips == "micronav" ? haptics::TipResponseModel::MicroNav()
                                                 : haptics::TipResponseModel::MicroJoystick();
    const haptics::FsrTouchReadout readout(tip.readout, {tip.calibration, tip.calibration});
    // (tip.p0 is set by the zero calibration below, before any surface is probed.)
    if (options.zero_calibration) {
      run.p0_calibrated = surfaces::CalibrateZeroDirection(robot, readout, tip, options.calibration_point,
                                                           Eigen::Vector3d::UnitZ(), pp, 3, &tip.p0);
      run.p0 = tip.p0;
    }
    const auto p0 = WallClock::now();
    run.verification = surfaces::VerifySurfaces(robot, readout, tip, todo, pp, options.plan_probes ? &scene : nullptr);
    run.probe_wall_ms = Ms(p0, WallClock::now());
    for (const auto& v : run.verification.surfaces)
      if (v.verdict == surfaces::SurfaceVerdict::kValidated) run.accepted[static_cast<size_t>(v.surface)] = 1;
    // Normals against the truth at the probed monos (world frame).
    for (size_t i = 0; i < run.verification.probes.size(); ++i) {
      const surfaces::ProbeRecord& r = run.verification.probes[i];
      if (r.outcome != surfaces::ProbeOutcome::kContact) continue;
      const MonoTruth& t = run.truths[static_cast<size_t>(r.mono)];
      if (!t.valid || t.n.norm() == 0) continue;
      const Eigen::Vector3d n_true = X_WC.linear() * t.n;
      ProbeNormalScore ns;
      ns.probe = static_cast<int>(i);
      ns.surface = r.surface;
      ns.visual_deg = NormalErrorDeg(r.visual.n, n_true);
      ns.tactile_deg = NormalErrorDeg(r.ms.tactile->n, n_true);
      ns.dead_zone = r.ms.tactile->normal_from_dead_zone;
      ns.contact_offset_mm = 1000 * std::abs(n_true.normalized().dot(r.ms.tactile->X - X_WC * t.X));
      run.normals.push_back(ns);
    }
    for (const auto& v : run.verification.surfaces) {
      if (v.tactile_normal_source == surfaces::TactileNormalSource::kNone) continue;
      const surfaces::PredictedSurface& s = run.prediction.surfaces[static_cast<size_t>(v.surface)];
      // Truth: the normal under the first contact's mono; visual: the mean error over the surface's monos
      // on the same true surface.
      const surfaces::ProbeRecord* first = nullptr;
      for (int i : v.probes)
        if (first == nullptr &&
            run.verification.probes[static_cast<size_t>(i)].outcome == surfaces::ProbeOutcome::kContact)
          first = &run.verification.probes[static_cast<size_t>(i)];
      if (first == nullptr) continue;
      const MonoTruth& t = run.truths[static_cast<size_t>(first->mono)];
      if (!t.valid || t.n.norm() == 0) continue;
      double vis = 0;
      int nv = 0;
      for (int m : s.members) {
        const MonoTruth& tm = run.truths[static_cast<size_t>(m)];
        if (!tm.valid || tm.n.norm() == 0 || tm.surface_class != t.surface_class) continue;
        vis += NormalErrorDeg(run.prediction.monos[static_cast<size_t>(m)].n, tm.n);
        ++nv;
      }
      if (nv == 0) continue;
      const Eigen::Vector3d n_true = X_WC.linear() * t.n;
      const double nan = std::numeric_limits<double>::quiet_NaN();
      SurfaceNormalScore sn;
      sn.surface = v.surface;
      sn.visual_deg = vis / nv;
      sn.source = v.tactile_normal_source;
      sn.tactile_deg = NormalErrorDeg(v.tactile_normal, n_true);
      sn.contact_plane_deg = v.contact_plane_normal.norm() > 0 ? NormalErrorDeg(v.contact_plane_normal, n_true) : nan;
      sn.p_vector_deg = NormalErrorDeg(v.p_vector_normal, n_true);
      run.surface_normals.push_back(sn);
    }
  }
  run.before = ScoreSurfaces(run.prediction, run.truths, options.scoring);
  run.after = ScoreSurfaces(run.prediction, run.truths, options.scoring, &run.accepted);
  return run;
}

std::string SurfaceRun::SurfaceName(int id) const {
  for (const SurfaceScore& sc : before.surfaces) {
    if (sc.id != id) continue;
    if (!sc.is_true) return "false";
    auto it = class_names.find(sc.true_class);
    return it == class_names.end() ? "class " + std::to_string(sc.true_class) : it->second;
  }
  return "?";
}

namespace {
cv::Scalar SurfaceColour(int id) {
  static const cv::Scalar kPalette[] = {{255, 80, 80}, {80, 200, 80},   {80, 80, 255}, {0, 200, 255},
                                        {255, 0, 255}, {255, 255, 0},   {0, 128, 255}, {128, 0, 255},
                                        {128, 255, 0}, {255, 128, 128}, {0, 255, 128}, {200, 200, 0}};
  return kPalette[static_cast<size_t>(id) % (sizeof(kPalette) / sizeof(kPalette[0]))];
}

bool ProjectWorld(const SurfaceRun& run, const Eigen::Vector3d& X_W, cv::Point2d* px) {
  const Eigen::Matrix<double, 3, 4> P = surfaces::LeftCameraProjection(run.calibration);
  const Eigen::Vector3d X_C = run.calibration.X_WC1.inverse() * X_W;
  const Eigen::Vector3d x = P * X_C.homogeneous();
  if (!(x.z() > 0)) return false;
  *px = cv::Point2d(x.x() / x.z(), x.y() / x.z());
  return true;
}
}  // namespace

cv::Mat DrawSurfaceOverlay(const SurfaceRun& run) {
  cv::Mat img;
  run.left.copyTo(img);
  img = img * 0.6;
  for (const cv::Point2d& e : run.edge_positions) cv::circle(img, e, 1, cv::Scalar(90, 90, 90), cv::FILLED);
  for (const surfaces::Mono3D& o : run.prediction.monos) {
    const cv::Point c(static_cast<int>(o.mono.x.x), static_cast<int>(o.mono.x.y));
    if (o.surface < 0) {
      cv::circle(img, c, 1, o.predicted ? cv::Scalar(160, 160, 160) : cv::Scalar(70, 70, 70), cv::FILLED);
      continue;
    }
    const bool rejected = !run.verification.surfaces.empty() && run.accepted[static_cast<size_t>(o.surface)] == 0;
    cv::Scalar col = SurfaceColour(o.surface);
    if (rejected) col = col * 0.4;
    cv::rectangle(img, c - cv::Point(3, 3), c + cv::Point(3, 3), col, rejected ? 1 : cv::FILLED);
  }
  for (const surfaces::PredictedSurface& s : run.prediction.surfaces) {
    cv::Point2d px(0, 0);
    for (int m : s.members) px += run.prediction.monos[static_cast<size_t>(m)].mono.x;
    px /= static_cast<double>(s.members.size());
    std::string label = "S" + std::to_string(s.id);
    for (const auto& v : run.verification.surfaces)
      if (v.surface == s.id) label += std::string(" ") + surfaces::ToString(v.verdict);
    cv::putText(img, label, px + cv::Point2d(-20, -8), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 3);
    cv::putText(img, label, px + cv::Point2d(-20, -8), cv::FONT_HERSHEY_SIMPLEX, 0.45, SurfaceColour(s.id), 1);
  }
  for (const surfaces::ProbeRecord& r : run.verification.probes) {
    cv::Point2d a, b;
    if (!ProjectWorld(run, r.start, &a) || !ProjectWorld(run, r.end, &b)) continue;
    const cv::Scalar col = r.outcome == surfaces::ProbeOutcome::kContact     ? cv::Scalar(0, 255, 0)
                           : r.outcome == surfaces::ProbeOutcome::kNoContact ? cv::Scalar(0, 0, 255)
                                                                             : cv::Scalar(0, 255, 255);
    cv::line(img, a, b, col, 1, cv::LINE_AA);
    cv::circle(img, a, 3, col, 1, cv::LINE_AA);
    if (r.outcome != surfaces::ProbeOutcome::kContact || !r.ms.tactile) continue;
    cv::Point2d x, xn;
    if (!ProjectWorld(run, r.ms.tactile->X, &x) || !ProjectWorld(run, r.ms.tactile->X + 0.04 * r.ms.tactile->n, &xn))
      continue;
    cv::rectangle(img, x - cv::Point2d(4, 4), x + cv::Point2d(4, 4), cv::Scalar(0, 0, 255), cv::FILLED);
    cv::arrowedLine(img, x, xn, cv::Scalar(0, 255, 0), 2, cv::LINE_AA, 0, 0.2);
  }
  return img;
}

std::vector<VerifyRow> RunVerifyRows(const VerifyOptions& options, const std::vector<std::string>& scenes) {
  std::vector<VerifyRow> rows;
  for (size_t i = 0; i < scenes.size(); ++i) {
    const bool held = i >= options.scenes.size();
    const int n = std::max(1, options.layouts);
    for (int k = 0; k < n; ++k) {
      SurfaceRunOptions ro = options.run;
      ro.scene = scenes[i];
      ro.fingertips = options.fingertips;
      if (options.layouts > 0) ro.layout_seed = options.seed + static_cast<uint64_t>(k);
      VerifyRow row;
      row.scene = std::filesystem::path(scenes[i]).stem().string();
      row.seed = ro.layout_seed;
      row.held_out = held;
      row.run = RunSurfaceVerification(ro);
      std::fprintf(stderr, "verify %s seed %s: %d surfaces (%d true) -> %d accepted (%d true), %zu probes\n",
                   row.scene.c_str(), row.seed ? std::to_string(*row.seed).c_str() : "-", row.run.before.predicted,
                   row.run.before.predicted_true, row.run.after.predicted, row.run.after.predicted_true,
                   row.run.verification.probes.size());
      rows.push_back(std::move(row));
    }
  }
  return rows;
}

}  // namespace tb
