// Issue 15 item 6's measurement on the paper preset (fixture paper_site, tests/synth): with one
// click swapped, the CAD corners in another order, a click on the neighbouring window, collinear
// pixels or a keyframe that does not see the window, no wrong alignment gets through, and the
// true clicks still register within the docs' accuracy. docs/registration.md, "Faulty clicks".
#include <gtest/gtest.h>

#include <cstdio>

#include "plumbline/eval/click_faults.hpp"

namespace plumbline {
namespace {

TEST(ClickFaults, PaperSiteLetsNoWrongAlignmentThrough) {
  auto site = LoadSite(PAPER_SITE);
  ASSERT_TRUE(site) << site.error().message;
  ClickFaultOptions o;
  o.keyframes = 4;
  o.true_draws = 2;
  const Result<ClickFaultReport> r = EvaluateClickFaults(*site, o);
  ASSERT_TRUE(r) << r.error().message;
  for (const ClickFaultCase& c : r->cases)
    std::printf("kf %lld %-44s %-7s %s\n", static_cast<long long>(c.keyframe), c.name.c_str(),
                ClickFaultOutcomeName(c.outcome), c.message.c_str());
  const ClickFaultCounts faulty = CountClickFaults(*r, "faulty");
  const ClickFaultCounts truth = CountClickFaults(*r, "true");
  EXPECT_GE(faulty.cases, 60);
  EXPECT_EQ(faulty.wrong, 0);
  // Every true click set the checks let through is right (< 0.1 deg, < 3 cm); keyframe 72's are
  // refused as before these checks (its window's corner 1 has no NCC match in its neighbours).
  EXPECT_EQ(truth.wrong, 0);
  for (const ClickFaultCase& c : r->cases)
    if (c.kind == "true" && c.outcome == ClickFaultOutcome::kRefused)
      EXPECT_NE(c.message.find("no second keyframe gave four matches"), std::string::npos)
          << "kf " << c.keyframe << ": " << c.message;
  EXPECT_GE(truth.right, 6);
  // The site's own clicks at the accuracy docs/registration.md gives for them.
  ASSERT_EQ(r->cases.front().name, "true clicks, draw 0");
  EXPECT_LT(r->cases.front().errors.rotation_error_deg, 0.05);
  EXPECT_LT(r->cases.front().errors.center_error_m, 0.02);
}

}  // namespace
}  // namespace plumbline
