// What a campaign says a target was lost to (campaign.csv not_measured_why,
// summary.json not_measured_why / runs_ended_by): a report row's status and
// reason classed by failure code and step, so that 149 targets never flown
// after a contact runaway read as one line, not 149 messages.
#include "campaign/judge.hpp"

#include <gtest/gtest.h>

namespace aerondt::campaign {
namespace {

TEST(CampaignJudge, ANotMeasuredRowIsClassedByItsCodeAndStep) {
  struct Row {
    const char* status;
    const char* reason;
    const char* cls;
  };
  const Row rows[] = {
      {"failed",
       "<Measure>: supervisor: contact_runaway: tilt 12.9 deg (> 12.5 deg) while pressing with 3.0 N: the "
       "vehicle turns about the pinned probe",
       "contact_runaway in Measure"},
      {"failed", "<MoveForward>: no_contact: reached the goal depth without contact", "no_contact in MoveForward"},
      {"failed", "<Measure>: timeout: Measure exceeded 20.500000 s", "timeout in Measure"},
      {"unreachable",
       "infeasible: cage at the contact pose (probe compressed 0.02 m) is 0.01 m into the target's own surface",
       "infeasible"},
      // Never reached: what ended the mission, once.
      {"skipped", "not flown: supervisor: held_probe: probe held: tip 0.006 m off the surface",
       "not flown (after held_probe)"},
      {"skipped", "not flown: ", "not flown (after the mission ended)"},
      // Measured, even when a later step failed: not a loss.
      {"measured", "", ""},
      {"measured", "measured; then <Detach>: supervisor: tracking: tracking error", ""},
      // No code to read: the status stands for it.
      {"failed", "", "failed"},
      {"failed", "a reason with no colon that goes on for far more than forty characters", "failed"},
  };
  for (const Row& r : rows) EXPECT_EQ(notMeasuredClass(r.status, r.reason), r.cls) << r.reason;
}

}  // namespace
}  // namespace aerondt::campaign
