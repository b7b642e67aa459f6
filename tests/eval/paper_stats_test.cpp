// The statistics of the paper's Tables 1-3 against known answers (SciPy 1.10 on the same data:
// scipy.stats.ttest_ind(equal_var=False), and the two-factor ANOVA with replication by its sums of
// squares with scipy.stats.f for p and the critical F).
#include <gtest/gtest.h>

#include "plumbline/eval/paper_experiment.hpp"

namespace plumbline {
namespace {

TEST(PaperStats, WelchTTestMatchesScipy) {
  const WelchTest w = WelchTTest({1, 2, 3, 4, 5}, {2, 4, 6, 8, 10}, 0.01);
  EXPECT_NEAR(w.t, -1.8973665961010275, 1e-12);
  EXPECT_NEAR(w.df, 5.882352941176471, 1e-12);
  EXPECT_NEAR(w.p_two_tail, 0.10753119493062718, 1e-9);
  EXPECT_NEAR(w.t_critical, 3.738071955995587, 1e-9);
}

TEST(PaperStats, TwoFactorAnovaWithReplicationMatchesScipy) {
  ExperimentReport r;
  const double cells[2][2][3] = {{{1.0, 1.2, 0.9}, {2.0, 2.3, 2.1}},
                                 {{1.5, 1.4, 1.6}, {2.9, 3.1, 2.8}}};
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b)
      for (double v : cells[a][b])
        r.samples.push_back({a ? "plane" : "paper", "w", b == 0, v, 1.0});
  ComputeExperimentStatistics(r);
  ASSERT_EQ(r.anova.size(), 4u);
  EXPECT_NEAR(r.anova[0].ss, 1.203333333333334, 1e-12);
  EXPECT_NEAR(r.anova[0].f, 60.16666666666669, 1e-9);
  EXPECT_NEAR(r.anova[0].p, 5.450173443708863e-05, 1e-12);
  EXPECT_NEAR(r.anova[1].f, 240.66666666666657, 1e-9);
  EXPECT_NEAR(r.anova[1].p, 2.9676617538179997e-07, 1e-14);
  EXPECT_NEAR(r.anova[2].f, 4.166666666666675, 1e-9);
  EXPECT_NEAR(r.anova[2].p, 0.07552816710264491, 1e-9);
  EXPECT_NEAR(r.anova[0].f_critical, 11.258624143272643, 1e-9);
  EXPECT_DOUBLE_EQ(r.anova[3].df, 8);
}

TEST(PaperStats, MseAndStandardDeviations) {
  ExperimentReport r;
  // Errors +1 cm and -1 cm on widths, +2 cm on heights, for one method.
  r.samples = {{"plane", "a", true, 2.01, 2.00},
               {"plane", "a", true, 1.99, 2.00},
               {"plane", "a", false, 1.85, 1.83},
               {"plane", "b", false, 1.85, 1.83}};
  ComputeExperimentStatistics(r);
  EXPECT_NEAR(r.plane.mse_cm2, (1 + 1 + 4 + 4) / 4.0, 1e-9);
  EXPECT_NEAR(r.plane.mean_width_m, 2.00, 1e-12);
  EXPECT_NEAR(r.plane.std_width_cm, std::sqrt(2.0), 1e-9);  // errors +1, -1: sample std sqrt(2)
  EXPECT_NEAR(r.plane.std_height_cm, 0.0, 1e-9);
}

}  // namespace
}  // namespace plumbline
