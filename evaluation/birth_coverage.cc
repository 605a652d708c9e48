#include "evaluation/birth_coverage.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace tb {
namespace {

int64_t Cell(double v, double cell) { return static_cast<int64_t>(std::floor(v / cell)); }

uint64_t Key(int64_t x, int64_t y, int64_t z) {
  auto c = [](int64_t v) { return static_cast<uint64_t>(v + (1 << 20)) & 0x1fffff; };
  return (c(x) << 42) | (c(y) << 21) | c(z);
}

}  // namespace

double SegmentDistance(const EdgeSegment& s, const Eigen::Vector3d& p) {
  const double t = std::clamp((p - s.centre).dot(s.direction), -s.half_length, s.half_length);
  return (p - (s.centre + t * s.direction)).norm();
}

SegmentIndex::SegmentIndex(double tolerance) : tol_(tolerance) {
  if (!(tolerance > 0.0)) throw std::invalid_argument("SegmentIndex: expected a tolerance > 0 m");
}

void SegmentIndex::Add(const EdgeSegment& s0) {
  EdgeSegment s = s0;
  const double n = s.direction.norm();
  if (!(n > 0.0) || !std::isfinite(n)) {
    s.direction = Eigen::Vector3d::UnitX();
    s.half_length = 0;
  } else {
    s.direction /= n;
  }
  s.half_length = std::max(0.0, s.half_length);
  if (!s.centre.allFinite() || !std::isfinite(s.half_length)) return;  // covers nothing
  const int id = static_cast<int>(segments_.size());
  segments_.push_back(s);
  const Eigen::Vector3d a = s.centre - s.half_length * s.direction, b = s.centre + s.half_length * s.direction;
  const Eigen::Vector3d lo = a.cwiseMin(b).array() - tol_, hi = a.cwiseMax(b).array() + tol_;
  if (((hi - lo) / tol_).maxCoeff() > kMaxCells) {
    // A long one (a far wrong stereo match has a long segment): tested against every query.
    long_.push_back(id);
    return;
  }
  for (int64_t x = Cell(lo.x(), tol_); x <= Cell(hi.x(), tol_); ++x)
    for (int64_t y = Cell(lo.y(), tol_); y <= Cell(hi.y(), tol_); ++y)
      for (int64_t z = Cell(lo.z(), tol_); z <= Cell(hi.z(), tol_); ++z) cells_[Key(x, y, z)].push_back(id);
}

bool SegmentIndex::Covers(const Eigen::Vector3d& q) const {
  for (int i : long_) {
    if (SegmentDistance(segments_[static_cast<size_t>(i)], q) <= tol_) return true;
  }
  auto it = cells_.find(Key(Cell(q.x(), tol_), Cell(q.y(), tol_), Cell(q.z(), tol_)));
  if (it == cells_.end()) return false;
  for (int i : it->second) {
    if (SegmentDistance(segments_[static_cast<size_t>(i)], q) <= tol_) return true;
  }
  return false;
}

const char* ToString(CoverageCause c) {
  switch (c) {
    case CoverageCause::kCovered:
      return "covered";
    case CoverageCause::kGripperHole:
      return "gripper_hole";
    case CoverageCause::kNo2D:
      return "no_2d_primitive";
    case CoverageCause::kNoStereo:
      return "no_stereo_match";
    case CoverageCause::kUnreliableDepth:
      return "unreliable_depth";
    case CoverageCause::kWrongDepth:
      return "wrong_depth";
    case CoverageCause::kNotAccumulated:
      return "not_accumulated";
    case CoverageCause::kUndecided:
      return "born_too_late";
    case CoverageCause::kForgotten:
      return "forgotten";
    default:
      return "?";
  }
}

std::vector<CoverageCause> ClassifyCoverage(const CoverageStages& s) {
  const size_t n = s.covered.size();
  for (const std::vector<bool>* v : {&s.gripper_hole, &s.oracle_2d, &s.oracle_stereo, &s.oracle_reliable,
                                     &s.reconstructed, &s.accumulated, &s.accumulated_decided}) {
    if (v->size() != n) throw std::invalid_argument("ClassifyCoverage: the stages' flags differ in length");
  }
  std::vector<CoverageCause> out(n);
  for (size_t i = 0; i < n; ++i) {
    CoverageCause c = CoverageCause::kForgotten;
    if (s.covered[i])
      c = CoverageCause::kCovered;
    else if (s.gripper_hole[i])
      c = CoverageCause::kGripperHole;
    else if (!s.oracle_2d[i])
      c = CoverageCause::kNo2D;
    else if (!s.oracle_stereo[i])
      c = CoverageCause::kNoStereo;
    else if (!s.oracle_reliable[i])
      c = CoverageCause::kUnreliableDepth;
    else if (!s.reconstructed[i])
      c = CoverageCause::kWrongDepth;
    else if (!s.accumulated[i])
      c = CoverageCause::kNotAccumulated;
    else if (!s.accumulated_decided[i])
      c = CoverageCause::kUndecided;
    out[i] = c;
  }
  return out;
}

CoverageBreakdown CountCauses(const std::vector<CoverageCause>& causes, const std::vector<bool>& select) {
  if (!select.empty() && select.size() != causes.size())
    throw std::invalid_argument("CountCauses: select differs in length from the causes");
  CoverageBreakdown b;
  for (size_t i = 0; i < causes.size(); ++i) {
    if (!select.empty() && !select[i]) continue;
    ++b.points;
    ++b.count[static_cast<int>(causes[i])];
  }
  return b;
}

}  // namespace tb
