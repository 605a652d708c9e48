// Grouping of 3D edge primitives for the reflex (docs/grasping.md "Grouping"; paper [A] §limiting
// the hypotheses): small groups are collinear neighbourhoods of 3D primitives, large groups the union
// of overlapping small groups, cut at curvature breaks.
//
// Input: 3D primitives (world frame) and candidate links between them, each a pair of 3D primitives
// whose 2D primitives are linked in BOTH images (perceptual grouping of each image; see
// LinksFromStereo in reflex.h). Only primitives that survived stereo take part, so a group can never
// bridge through a primitive without a 3D estimate.
//
//   link(i, j)  a candidate link whose two primitives are near in 3D, |v| <= max_link_distance
//               (v = X_j − X_i: a stereo mismatch puts a neighbour at another depth), and collinear in
//               3D: with α_k the angle between the line of t_k and v, col3 = 1 − |sin((α_i + α_j)/2)|
//               >= min_collinearity (0: off). A link thus needs collinearity in both images (the 2D
//               links) and in 3D, as the paper's small groups are collinear neighbourhoods of 3D
//               primitives; the default 0.7 was calibrated on the paper's grouped counts, on layouts
//               other than the reported ones too (docs/grasping.md "Grouping").
//   small group g(i) = {i} ∪ {j : link(i, j)}.
//   large groups: union–find over the links, visited in order of decreasing col3 (ties by index), where
//               a union is refused if the two groups together would hold two primitives whose lines
//               differ by more than max_turn (measured on `turn_directions` if given, e.g. the left
//               image's primitive orientations, else on t): a contour is cut where it has turned that far (a strong
//               inflexion or a corner cuts at once; a circle is cut into arcs of about max_turn).
//               A link whose own two lines differ by more than max_link_turn is never a union (a
//               corner cuts, however the rest of the contour turns).
//               The groups partition the primitives; an unlinked primitive is a group of one.
// Deterministic: the result depends only on the input (not on link order).
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace tb {

struct GraspGroupParams {
  double min_collinearity = 0.7;    // col3 of a link (0.7: mean angle to the joining line ≤ 17.5°); 0: off
  double max_link_distance = 0.03;  // m; links longer than this are not local
  // Defaults calibrated on paper [A]'s grouped hypothesis counts (docs/grasping.md "Grouping"): no
  // cumulative cut (a plate's rim stays one contour, as in the paper), corners cut at 20° per link.
  double max_turn_deg = 90.0;  // a large group's lines stay within this of each other (90: no cut)
  // A corner: a link whose two lines (on `turn_directions` if given) differ by more than this joins no
  // groups, wherever it lies (a local curvature break; a smooth arc turns little per link). 90: off.
  double max_link_turn_deg = 20.0;
  void ValidateOrThrow() const;  // throws std::invalid_argument naming GraspGroupParams.<field>
};

struct GraspGroups {
  std::vector<std::vector<int>> small;  // small[i]: the members of g(i) other than i, ascending
  std::vector<int> group;               // large-group id per primitive, 0..num_groups−1
  std::vector<int> group_size;
  int num_groups = 0;
  int links_kept = 0;      // candidate links that passed the 3D test
  int unions_refused = 0;  // links whose union max_turn refused
};

// 3D collinearity of two line elements (X, unit or non-unit t), in [0, 1]; 1 for coincident lines.
double Collinearity3D(const Eigen::Vector3d& Xi, const Eigen::Vector3d& ti, const Eigen::Vector3d& Xj,
                      const Eigen::Vector3d& tj);

// X[k], t[k]: the 3D primitives; candidates: index pairs (either order, duplicates allowed).
// Throws std::invalid_argument for an index out of range or sizes that differ.
GraspGroups GroupGraspPrimitives(const std::vector<Eigen::Vector3d>& X, const std::vector<Eigen::Vector3d>& t,
                                 const std::vector<std::pair<int, int>>& candidates,
                                 const GraspGroupParams& params = {},
                                 const std::vector<Eigen::Vector3d>* turn_directions = nullptr);

}  // namespace tb
