// ToString / ParseOutcome for tb::Outcome (declared in campaign/trial_record.h). The names are the
// ones stored in the results database and printed in reports; changing one breaks old databases.
#include <string>

#include "campaign/trial_record.h"

namespace tb {

const char* ToString(Outcome outcome) {
  switch (outcome) {
    case Outcome::kSuccess:
      return "success";
    case Outcome::kEarlyContact:
      return "early_contact";
    case Outcome::kClosedEmpty:
      return "closed_empty";
    case Outcome::kTooWide:
      return "too_wide";
    case Outcome::kOpenedNoContact:
      return "opened_no_contact";
    case Outcome::kNoSideContact:
      return "no_side_contact";
    case Outcome::kLost:
      return "lost";
    case Outcome::kUnreachable:
      return "unreachable";
    case Outcome::kSimError:
      return "sim_error";
    case Outcome::kHardwareFault:
      return "hardware_fault";
  }
  return "unknown";
}

bool ParseOutcome(const std::string& text, Outcome* outcome) {
  for (const Outcome o :
       {Outcome::kSuccess, Outcome::kEarlyContact, Outcome::kClosedEmpty, Outcome::kTooWide, Outcome::kOpenedNoContact,
        Outcome::kNoSideContact, Outcome::kLost, Outcome::kUnreachable, Outcome::kSimError, Outcome::kHardwareFault}) {
    if (text == ToString(o)) {
      *outcome = o;
      return true;
    }
  }
  return false;
}

}  // namespace tb
