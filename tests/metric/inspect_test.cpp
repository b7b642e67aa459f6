// plumbline inspect's core (issue 5 item 6) against ground truth: on the tiny site (windows built
// ~18 cm wider than designed) every window a keyframe sees whole is measured and flagged, its
// width within 2 cm of the as-built truth; on the same site built to design nothing is flagged;
// windows no view shows are listed as not measured. The paper site when PLUMBLINE_PAPER_SITE is
// set.
#include "plumbline/metric/inspect.hpp"

#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>

#include <nlohmann/json.hpp>

#include "../common/registered_site.hpp"
#include "plumbline/eval/site_truth.hpp"

namespace plumbline {
namespace {

struct Checked {
  InspectionReport report;
  InspectionCheck check;
};

Checked InspectSite(const std::string& dir) {
  auto s = testing::RegisterSite(dir, /*fit_planes=*/true);
  Checked c;
  c.report = InspectWindows(*s->db);
  EXPECT_TRUE(c.report.ok) << c.report.error;
  auto seen = WindowsSeenWhole(s->site);
  EXPECT_TRUE(seen.ok());
  std::vector<InspectionTruth> truth;
  for (std::size_t i = 0; i < s->site.windows.size(); ++i)
    truth.push_back({s->site.windows[i].element, s->site.windows[i].asbuilt_width_m,
                     s->site.windows[i].asbuilt_height_m, (*seen)[i]});
  c.check = CheckInspection(c.report, truth);
  return c;
}

void ExpectAllSeenMeasured(const Checked& c) {
  EXPECT_GT(c.check.seen_whole, 0);
  EXPECT_EQ(c.check.seen_whole_measured, c.check.seen_whole);
  EXPECT_TRUE(c.check.missed.empty()) << c.check.missed.front();
  EXPECT_EQ(c.check.false_flags, 0);
  EXPECT_EQ(c.check.missed_flags, 0);
  EXPECT_LT(c.check.max_abs_width_error_m, 0.02);
  EXPECT_LT(c.check.max_abs_height_error_m, 0.02);
  for (const WindowInspection& w : c.report.windows) {
    if (w.measured) continue;
    EXPECT_FALSE(w.reason.empty()) << w.element;
    EXPECT_FALSE(w.flagged) << w.element;
  }
}

TEST(Inspect, TinySiteFlagsEveryWindowSeenWholeAsWider) {
  const Checked c = InspectSite(TINY_SITE);
  ExpectAllSeenMeasured(c);
  EXPECT_EQ(c.check.truly_deviating, c.check.measured);
  EXPECT_EQ(c.report.flagged, c.report.measured);
  // Designed 1.8288 m, built 2.01168 m (paper section 6) with a 1 cm per-window deviation.
  EXPECT_NEAR(c.report.mean_deviation_width_m, 0.18288, 0.02);
  EXPECT_NEAR(c.report.mean_deviation_height_m, 0.0, 0.02);
  // The tiny flight passes one facade: the other windows are listed, not guessed.
  EXPECT_LT(c.report.measured, static_cast<int>(c.report.windows.size()));
}

TEST(Inspect, SiteBuiltToDesignHasNoFlag) {
  const Checked c = InspectSite(TINY_SITE_ASDESIGNED);
  ExpectAllSeenMeasured(c);
  EXPECT_EQ(c.check.truly_deviating, 0);
  EXPECT_EQ(c.report.flagged, 0);
  EXPECT_NEAR(c.report.mean_deviation_width_m, 0.0, 0.01);
}

TEST(Inspect, WritesTheContractJsonAndCsv) {
  const Checked c = InspectSite(TINY_SITE);
  const std::filesystem::path dir =
      std::filesystem::path(PLUMBLINE_BINARY_DIR) / "test-scratch" / "inspect";
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(WriteInspection(c.report, dir).ok());
  std::ifstream in(dir / "inspection.json");
  const auto j = nlohmann::json::parse(in);
  ASSERT_EQ(j["windows"].size(), c.report.windows.size());
  int measured = 0;
  for (const auto& w : j["windows"]) {
    for (const char* key :
         {"element", "keyframe", "design_width_m", "design_height_m", "measured_width_m",
          "measured_height_m", "deviation_width_m", "deviation_height_m", "flagged"})
      EXPECT_TRUE(w.contains(key)) << key;
    if (w["measured"].get<bool>()) {
      ++measured;
      EXPECT_NEAR(w["measured_width_m"].get<double>() - w["design_width_m"].get<double>(),
                  w["deviation_width_m"].get<double>(), 1e-12);
    } else {
      EXPECT_TRUE(w["measured_width_m"].is_null());
      EXPECT_FALSE(w["reason"].get<std::string>().empty());
    }
  }
  EXPECT_EQ(measured, c.report.measured);
  std::ifstream csv(dir / "inspection.csv");
  int lines = 0;
  for (std::string line; std::getline(csv, line);) ++lines;
  EXPECT_EQ(lines, static_cast<int>(c.report.windows.size()) + 1);
}

TEST(Inspect, PaperSite) {
  const char* dir = std::getenv("PLUMBLINE_PAPER_SITE");
  if (!dir) GTEST_SKIP() << "set PLUMBLINE_PAPER_SITE to a paper-preset site";
  const Checked c = InspectSite(dir);
  ExpectAllSeenMeasured(c);
  EXPECT_EQ(c.report.flagged, c.report.measured);
  EXPECT_NEAR(c.report.mean_deviation_width_m, 0.18288, 0.01);
}

}  // namespace
}  // namespace plumbline
