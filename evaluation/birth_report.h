// Stage 3 of the birth stack (birth_spec.h → birth_run.h → birth_report.h), and the command `testbed birth
// SCENARIO` itself: RunBirth() = ValidateBirthOptions → RunBirthGrasps → out_dir/birth.json and out_dir/birth.md
// (the report section) beside each grasp's files (birth_run.h), then birth_runs rows in the results database.
// All-or-nothing: bad options throw before anything is written, and the files are committed only when every run
// finished (a failed grasp is a recorded outcome, not an error).
#pragma once

#include "evaluation/birth_spec.h"

namespace tb {

// Runs everything; returns the process exit code (0: every run finished, whatever the grasps did).
// Throws std::runtime_error / std::invalid_argument naming the option or file on bad input.
int RunBirth(const BirthOptions& options);

}  // namespace tb
