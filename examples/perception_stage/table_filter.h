// Example perception stage (docs/developing.md): drops the 3D primitives that cannot be on an object
// standing on the table, before grouping and grasp planning.
//
// A stereo mismatch puts an edge at a wrong depth, often below the table (the table's own texture and
// reflections) or far above it. The robot knows the table it works on (its embodiment, like
// ReflexParams::floor_z), so a primitive whose world height above that plane is outside
// [min_height, max_height] is dropped. The stage works on a ReflexInput (world frame, after
// ReflexInputFromStereo) and keeps it consistent: links between kept primitives are renumbered,
// links to dropped ones removed, `source` and `image_direction` follow their primitives.
// Its signature fits EgaGraspSource::set_input_hook (campaign/ega_source.h) through a lambda.
#pragma once

#include "algorithms/grasping/reflex.h"

namespace tb::examples {

struct TableFilterParams {
  double table_z = 0.0;          // world height of the support plane [m]
  double min_height = 0.003;     // keep X.z >= table_z + min_height (edges on the table plane itself go)
  double max_height = 0.40;      // and X.z <= table_z + max_height [m]
  void ValidateOrThrow() const;  // std::invalid_argument naming TableFilterParams.<field>
};

// Filters *input in place; returns the number of primitives dropped.
int FilterByTableHeight(const TableFilterParams& params, ReflexInput* input);

}  // namespace tb::examples
