#include "experiments/experiment_common.h"

#include <cmath>
#include <cstddef>
#include <filesystem>
#include <iostream>
#include <numeric>
#include <sstream>

namespace tb::experiments {

namespace fs = std::filesystem;

void Check(const Status& s, const std::string& what) {
  if (!s.ok()) throw std::runtime_error(what + ": " + s.ToString());
}

PadFrame PadFrameOf(TactileRig& rig, int tip) {
  SimWorld& w = rig.world();
  const std::string name = tip == 0 ? "gripper_pad_left" : "gripper_pad_right";
  const int site = w.RequireId(mjOBJ_SITE, name);
  const int geom = w.RequireId(mjOBJ_GEOM, name);
  const mjData* d = w.data();
  const mjModel* m = w.model();
  PadFrame f;
  const mjtNum* site_xpos = d->site_xpos + 3 * static_cast<std::ptrdiff_t>(site);
  f.origin = Eigen::Vector3d(site_xpos[0], site_xpos[1], site_xpos[2]);
  f.R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->site_xmat +
                                                                       9 * static_cast<std::ptrdiff_t>(site));
  // The pad box's half sizes along the tip axes: project the box axes onto x_T and y_T.
  const Eigen::Matrix3d R_geom = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(
      d->geom_xmat + 9 * static_cast<std::ptrdiff_t>(geom));
  const mjtNum* size = m->geom_size + 3 * static_cast<std::ptrdiff_t>(geom);
  const Eigen::Vector3d half(size[0], size[1], size[2]);
  f.half_ns = (R_geom.transpose() * f.R.col(0)).cwiseAbs().dot(half);
  f.half_ew = (R_geom.transpose() * f.R.col(1)).cwiseAbs().dot(half);
  return f;
}

PadFrame LeftPadFrame(TactileRig& rig) { return PadFrameOf(rig, 0); }

QuadrantReading ReadTip(Robot& robot, int tip) {
  const TactileFrame f = Check(robot.tactile->Read(), "fingertip read");
  return f.tips.at(static_cast<size_t>(tip));
}

double Sum(const std::array<double, 4>& a) { return a[0] + a[1] + a[2] + a[3]; }

double Mean(const std::vector<double>& v) {
  if (v.empty()) return NAN;
  return std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

double Std(const std::vector<double>& v) {
  if (v.size() < 2) return 0.0;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return std::sqrt(s / static_cast<double>(v.size() - 1));
}

std::string OutPath(const std::string& out_dir, const std::string& file) { return (fs::path(out_dir) / file).string(); }

ExperimentReport StartReport(const ExperimentSpec& spec, const std::string& out_dir) {
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (!fs::is_directory(out_dir)) throw std::runtime_error(out_dir + ": cannot create the output directory");
  ExperimentReport rep;
  rep.name = spec.name;
  rep.kind = ToString(spec.kind);
  return rep;
}

std::string Heading(const ExperimentSpec& spec, const std::string& what) {
  std::ostringstream os;
  os << "# " << (spec.title.empty() ? what : spec.title) << "\n\n";
  os << "Experiment `" << spec.name << "` (kind `" << ToString(spec.kind) << "`), scenario `"
     << (spec.file.empty() ? std::string("(built in code)") : fs::path(spec.file).filename().string()) << "`, scene `"
     << fs::path(spec.scene).filename().string() << "`, sensor `" << spec.sensor.preset
     << "`. Paper numbers: the tactile report [F] (docs/tactile_model.md). Plot: `" << spec.name << ".png`; data: `"
     << spec.name << ".csv`.\n\n";
  return os.str();
}

void AddPlot(const std::string& out_dir, const std::string& stem, const std::string& script, ExperimentReport* rep) {
  std::string note;
  const bool ok = WriteAndPlot(out_dir, stem, script, &note);
  rep->files.push_back(OutPath(out_dir, stem + ".gp"));
  if (ok) {
    rep->files.push_back(OutPath(out_dir, stem + ".png"));
  } else {
    std::cerr << "experiment " << rep->name << ": " << note << "\n";
  }
  rep->plot_ok = rep->plot_ok || ok;
}

void FinishReport(const std::string& out_dir, ExperimentReport* rep) {
  std::ostringstream os;
  os << "\n## Headline numbers\n\n";
  MarkdownTable t;
  t.header = {"metric", "value"};
  for (const auto& [k, v] : rep->metrics) t.rows.push_back({"`" + k + "`", Num(v, 4)});
  os << t.Render();
  rep->markdown += os.str();
  WriteMarkdown(out_dir, rep);
}

Lean LeanOf(double signed_tilt, double roll) {
  Lean l;
  l.tilt = std::abs(signed_tilt);
  const double b = signed_tilt < 0 ? roll + kPi : roll;
  // β from north towards west; east = −west.
  l.dir = Eigen::Vector2d(std::cos(b), -std::sin(b));
  return l;
}

}  // namespace tb::experiments
