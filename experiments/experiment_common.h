// Small helpers shared by the experiment implementations (not part of the public API).
#pragma once

#include <Eigen/Core>
#include <array>
#include <stdexcept>
#include <string>
#include <vector>

#include "devices/status.h"
#include "experiments/experiment_report.h"
#include "experiments/experiment_spec.h"
#include "experiments/tactile_rig.h"

namespace tb::experiments {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
// Height (world z) of the bench fixtures' contact surface when an experiment uses them.
constexpr double kBenchHeight = 0.2;

// Throws std::runtime_error "<what>: <status>" on a non-ok status; returns the value of a Result.
void Check(const Status& s, const std::string& what);
template <class T>
T Check(const Result<T>& r, const std::string& what) {
  Check(r.status, what);
  return r.value;
}

// The left pad's tip frame in world, measured on the simulated scene (the experimenter's knowledge).
struct PadFrame {
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // centre of the pad face
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();   // columns x_T (N), y_T (E), z_T (out of the pad)
  double half_ns = 0.015, half_ew = 0.010;           // m, half extents of the pad face along N and E
};
PadFrame LeftPadFrame(TactileRig& rig);
PadFrame PadFrameOf(TactileRig& rig, int tip);

// The current sample of tip `tip` (throws on a device fault).
QuadrantReading ReadTip(Robot& robot, int tip);

double Sum(const std::array<double, 4>& a);
double Mean(const std::vector<double>& v);
double Std(const std::vector<double>& v);  // sample std (n − 1); 0 for fewer than 2 values

std::string OutPath(const std::string& out_dir, const std::string& file);
ExperimentReport StartReport(const ExperimentSpec& spec, const std::string& out_dir);  // creates out_dir
std::string Heading(const ExperimentSpec& spec, const std::string& what);
void AddPlot(const std::string& out_dir, const std::string& stem, const std::string& script, ExperimentReport* rep);
void FinishReport(const std::string& out_dir, ExperimentReport* rep);  // plot note + Markdown file

// Signed paper tilt and roll → the unit lean direction of the surface normal in the tip's (N, E) plane and
// the unsigned tilt: β = 0 leans towards N, β = π/2 towards W; a negative tilt leans towards β + π.
struct Lean {
  double tilt = 0;                              // ≥ 0, rad
  Eigen::Vector2d dir = Eigen::Vector2d(1, 0);  // (north, east) components
};
Lean LeanOf(double signed_tilt, double roll);

}  // namespace tb::experiments
