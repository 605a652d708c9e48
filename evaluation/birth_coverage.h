// Coverage of a birth model's true edges (docs/objectbirth.md "Scoring", "Why coverage is low"):
// the point reading (a true edge point is covered iff a model primitive's centre lies within the
// tolerance), the segment reading (iff the primitive's local line segment, centre ± half-length
// along its 3D orientation, does), and the decomposition of the uncovered true edge points into
// causes along the chain 2D extraction → stereo → depth reliability → depth → accumulation →
// confidence. Evaluation only: every point set here is built by the referee from ground truth.
// Frames and units: any one frame (the referee uses the object's), metres.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace tb {

// A primitive as a 3D line segment: centre ± half_length along the unit `direction`
// (half_length 0: the point reading).
struct EdgeSegment {
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();
  double half_length = 0;
};

// Distance from p to the segment.
double SegmentDistance(const EdgeSegment& s, const Eigen::Vector3d& p);

// Segments hashed in cells of `tolerance` (each one in every cell its bounding box touches, grown by
// the tolerance; a long one, spanning more than 32 cells, kept apart and tested against every query):
// which query points lie within `tolerance` of any of them (exact distances). A segment with a
// non-finite centre or length covers nothing.
class SegmentIndex {
 public:
  explicit SegmentIndex(double tolerance);
  void Add(const EdgeSegment& s);
  void AddPoint(const Eigen::Vector3d& p) { Add(EdgeSegment{p, Eigen::Vector3d::UnitX(), 0.0}); }
  bool Covers(const Eigen::Vector3d& q) const;
  size_t size() const { return segments_.size(); }

 private:
  static constexpr double kMaxCells = 32;  // a segment spanning more cells than this in an axis is "long"
  double tol_;
  std::vector<EdgeSegment> segments_;
  std::vector<int> long_;  // tested against every query instead of hashed
  std::unordered_map<uint64_t, std::vector<int>> cells_;
};

// Why a true edge point is not covered, in the order they are tested: the first failing stage of
// the chain names it. kCovered: the model covers it.
enum class CoverageCause : int {
  kCovered = 0,
  kGripperHole,      // inside the gripper's boxes (where the accumulator deletes everything)
  kNo2D,             // no extracted left 2D primitive on it (backprojected at the true depth)
  kNoStereo,         // 2D primitives on it, none with a stereo match (rank-0 3D primitive)
  kUnreliableDepth,  // matched, but only as depth_reliable == false (never added)
  kWrongDepth,       // reliable 3D primitives exist, none reconstructed within the tolerance of it
  kNotAccumulated,   // reconstructed right, never in the no-pruning accumulation (explained/removed)
  kUndecided,        // in the accumulation only by primitives born too late to be decided
  kForgotten,        // only by decided primitives, which the Bayes pruning forgot
  kCount
};
const char* ToString(CoverageCause c);

// The stages' coverage of each true edge point (one flag per point and stage), in the order of the
// causes above; `covered` is the model's.
struct CoverageStages {
  std::vector<bool> covered, gripper_hole, oracle_2d, oracle_stereo, oracle_reliable, reconstructed, accumulated,
      accumulated_decided;
};
// The cause of each point; throws std::invalid_argument if the flag vectors differ in length.
std::vector<CoverageCause> ClassifyCoverage(const CoverageStages& stages);

struct CoverageBreakdown {
  int points = 0;
  std::array<int, static_cast<int>(CoverageCause::kCount)> count{};  // per cause
  double Fraction(CoverageCause c) const {
    return points > 0 ? static_cast<double>(count[static_cast<int>(c)]) / points : 0.0;
  }
};
// Counts the causes of the points where `select` is true (empty select: all).
CoverageBreakdown CountCauses(const std::vector<CoverageCause>& causes, const std::vector<bool>& select = {});

}  // namespace tb
