// plumbline inspect's core (issue 5 item 6) against ground truth: on the tiny site (windows built
// ~18 cm wider than designed) every window a keyframe sees whole is measured and flagged, its
// width within 2 cm of the as-built truth; on the same site built to design nothing is flagged;
// windows no view shows are listed as not measured. The paper site too (the ctest fixture
// paper_site generates it).
#include "plumbline/metric/inspect.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "../common/damaged_images.hpp"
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

TEST(Inspect, OneThreadMeasuresWhatEveryCoreDoes) {
  // The windows are measured side by side and put in the model's order: one thread (threads = 1)
  // gives the same report, number for number.
  auto s = testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
  InspectOptions one;
  one.threads = 1;
  const InspectionReport a = InspectWindows(*s->db, one);
  const InspectionReport b = InspectWindows(*s->db, InspectOptions{});
  ASSERT_TRUE(a.ok && b.ok) << a.error << b.error;
  ASSERT_EQ(a.windows.size(), b.windows.size());
  EXPECT_GT(a.measured, 0);
  EXPECT_EQ(a.measured, b.measured);
  for (std::size_t i = 0; i < a.windows.size(); ++i) {
    EXPECT_EQ(a.windows[i].element, b.windows[i].element);
    EXPECT_EQ(a.windows[i].measured, b.windows[i].measured) << a.windows[i].element;
    EXPECT_EQ(a.windows[i].measured_width_m, b.windows[i].measured_width_m) << a.windows[i].element;
    EXPECT_EQ(a.windows[i].measured_height_m, b.windows[i].measured_height_m);
    EXPECT_EQ(a.windows[i].keyframes, b.windows[i].keyframes);
  }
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

// Measured on the tiny site: 4 windows measured from the intact images; the first one's best view
// is only its own (its neighbours' best views are others), so 1 fails and 3 are measured as before.
constexpr int kFailedWindows = 1;

TEST(Inspect, AWindowWhoseImageIsTruncatedFailsAndTheOthersAreMeasuredAsBefore) {
  auto s = testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
  const InspectionReport intact = InspectWindows(*s->db);
  ASSERT_TRUE(intact.ok) << intact.error;
  // The first measured window's best view, cut short.
  const auto& keyframes = s->db->project().map.keyframes;
  const auto first = std::find_if(intact.windows.begin(), intact.windows.end(),
                                  [](const WindowInspection& w) { return w.measured; });
  ASSERT_NE(first, intact.windows.end());
  const auto k = std::find_if(keyframes.begin(), keyframes.end(),
                              [&](const Keyframe& f) { return f.id == first->keyframe; });
  const auto copy = test::WithDamagedImage(*s->db, static_cast<std::size_t>(k - keyframes.begin()));
  const InspectionReport r = InspectWindows(*copy->db);
  ASSERT_TRUE(r.ok) << r.error;
  ASSERT_EQ(r.windows.size(), intact.windows.size());
  int failed = 0;
  for (std::size_t i = 0; i < r.windows.size(); ++i) {
    const WindowInspection &w = r.windows[i], &b = intact.windows[i];
    EXPECT_EQ(w.element, b.element);
    EXPECT_EQ(w.design_width_m, b.design_width_m);
    const bool used_it = std::count(b.keyframes.begin(), b.keyframes.end(), first->keyframe) > 0;
    if (w.reason.rfind("failed: ", 0) == 0) {
      ++failed;
      EXPECT_EQ(w.reason,
                "failed: " + copy->damaged.string() + ": truncated JPEG (no end-of-image marker)");
      EXPECT_FALSE(w.measured);
      EXPECT_FALSE(w.flagged);
      continue;
    }
    // A window measured in the damaged view fails; any other comes out as from intact images.
    EXPECT_FALSE(used_it) << w.element;
    EXPECT_EQ(w.measured, b.measured) << w.element;
    EXPECT_EQ(w.keyframes, b.keyframes) << w.element;
    EXPECT_EQ(w.measured_width_m, b.measured_width_m) << w.element;
    EXPECT_EQ(w.measured_height_m, b.measured_height_m) << w.element;
    EXPECT_EQ(w.flagged, b.flagged) << w.element;
  }
  EXPECT_EQ(failed, kFailedWindows);
  EXPECT_EQ(intact.measured, 4);
  EXPECT_EQ(r.measured, intact.measured - kFailedWindows);
}

TEST(Inspect, NoReadableImageFailsTheInspection) {
  auto s = testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
  ProjectData p = s->db->project();
  p.images_dir = (std::filesystem::temp_directory_path() / "plumbline-no-such-images").string();
  auto db = SpatialDatabase::FromData(std::move(p), s->db->cad());
  ASSERT_TRUE(db.ok()) << db.error().message;
  const InspectionReport r = InspectWindows(**db);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.error.find("no window could be inspected ("), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("plumbline-no-such-images/kf_"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find(": file not found"), std::string::npos) << r.error;
}

TEST(Inspect, PaperSite) {
  const char* dir = PAPER_SITE;  // generated by the ctest fixture paper_site (tests/synth)
  const Checked c = InspectSite(dir);
  ExpectAllSeenMeasured(c);
  EXPECT_EQ(c.report.flagged, c.report.measured);
  EXPECT_NEAR(c.report.mean_deviation_width_m, 0.18288, 0.01);
}

}  // namespace
}  // namespace plumbline
