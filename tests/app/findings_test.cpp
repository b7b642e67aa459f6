// The window's findings parts without a window (issue 14): the deviation colour scale and the
// classes it gives inspected windows, the element browser's grouping, filter and search, a BCF
// camera taken into the CAD frame and the view camera put there, the shared BCF 2.1 example read
// as the window reads it, and the script commands' parsing.
#include <gtest/gtest.h>

#include <cmath>

#include <glm/glm.hpp>

#include "bcf_view.hpp"
#include "element_browser.hpp"
#include "inspection_view.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/ifc_text.hpp"
#include "script.hpp"
#include "view_camera.hpp"

namespace plumbline::app {
namespace {

CadElement Element(const std::string& type, const std::string& name, const std::string& guid) {
  CadElement e;
  e.type = type;
  e.name = type + "_" + name + (guid.empty() ? "" : "_" + guid);
  e.guid = guid;
  return e;
}

// Three windows (one within, one over, one not measured) and a wall.
struct Fixture {
  CadModel cad;
  InspectionReport report;
  Fixture() {
    cad.elements = {Element("IfcWindow", "N1-01", "0aaaaaaaaaaaaaaaaaaaaa"),
                    Element("IfcWallStandardCase", "South", "0bbbbbbbbbbbbbbbbbbbbb"),
                    Element("IfcWindow", "N1-02", "0ccccccccccccccccccccc"),
                    Element("IfcWindow", "S1-01", "0ddddddddddddddddddddd")};
    report.ok = true;
    report.tolerance_m = 0.02;
    WindowInspection within, over, unseen;
    within.element = cad.elements[0].name;
    within.measured = true;
    within.deviation_width_m = 0.005;
    within.deviation_height_m = -0.012;
    over.element = cad.elements[2].name;
    over.measured = over.flagged = true;
    over.deviation_width_m = 0.182;
    unseen.element = "renamed";
    unseen.guid = cad.elements[3].guid;  // found by GlobalId
    unseen.reason = "no keyframe sees it whole";
    report.windows = {within, over, unseen};
    report.measured = 2;
    report.flagged = 1;
  }
};

TEST(DeviationScale, RunsGreenToYellowWithinThenRedToPurple) {
  const Rgb zero = DeviationColor(0, 0.02), edge = DeviationColor(0.02, 0.02);
  for (int i = 0; i < 3; ++i) {
    EXPECT_FLOAT_EQ(zero[i], kWithinZeroRgb[i]);
    EXPECT_FLOAT_EQ(edge[i], kWithinEdgeRgb[i]);
    EXPECT_NEAR(DeviationColor(0.0200001, 0.02)[i], kOverEdgeRgb[i], 1e-5) << i;
    EXPECT_FLOAT_EQ(DeviationColor(0.06, 0.02)[i], kOverFarRgb[i]);
    EXPECT_FLOAT_EQ(DeviationColor(5, 0.02)[i], kOverFarRgb[i]);  // clamped beyond
  }
  const Rgb half = DeviationColor(0.01, 0.02);
  EXPECT_NEAR(half[0], 0.5f * (kWithinZeroRgb[0] + kWithinEdgeRgb[0]), 1e-6);
}

TEST(ColourInspection, ClassesFollowTheFlagsAndFindElementsByNameOrGuid) {
  const Fixture f;
  const InspectionColouring k = ColourInspection(f.cad, f.report);
  ASSERT_EQ(k.windows.size(), 3u);
  EXPECT_EQ(k.within, 1);
  EXPECT_EQ(k.over, 1);
  EXPECT_EQ(k.not_measured, 1);
  EXPECT_EQ(k.windows[0].element, 0);
  EXPECT_EQ(k.windows[1].element, 2);
  EXPECT_EQ(k.windows[2].element, 3);
  EXPECT_STREQ(DeviationClassName(k.windows[1].cls), "over");
  EXPECT_DOUBLE_EQ(k.windows[0].deviation_m, 0.012);
  EXPECT_DOUBLE_EQ(k.max_deviation_m, 0.182);
  EXPECT_EQ(k.windows[2].rgb, kNotMeasuredRgb);
  EXPECT_EQ(FindWindowColour(k, 2), &k.windows[1]);
  EXPECT_EQ(FindWindowColour(k, 1), nullptr);  // the wall
  const std::vector<std::string> lines = WindowFigures(f.report.windows[1]);
  ASSERT_GE(lines.size(), 4u);
  EXPECT_EQ(lines[2], "width  +18.2 +- 0.0 cm");
  EXPECT_EQ(WindowFigures(f.report.windows[2]).back(), "not measured: no keyframe sees it whole");
}

TEST(ElementBrowser, GroupsByStoreyThenTypeAndSearchesAnyPart) {
  const Fixture f;
  const std::map<std::string, std::string> storeys = {{"0aaaaaaaaaaaaaaaaaaaaa", "Level 1"},
                                                      {"0bbbbbbbbbbbbbbbbbbbbb", "Level 0"},
                                                      {"0ccccccccccccccccccccc", "Level 1"}};
  const std::vector<std::string> order = {"Level 0", "Level 1"};
  std::vector<ElementGroup> g =
      GroupElements(f.cad, storeys, order, nullptr, ElementFilter::kAll, "");
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].storey, "Level 0");
  EXPECT_EQ(g[0].type, "IfcWallStandardCase");
  EXPECT_EQ(g[1].storey, "Level 1");
  EXPECT_EQ(g[1].elements, (std::vector<int>{0, 2}));
  EXPECT_EQ(g[2].storey, kNoStorey);  // S1-01 has no storey
  // Any part, any case, of a name or of a GlobalId.
  g = GroupElements(f.cad, storeys, order, nullptr, ElementFilter::kAll, "n1-0");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].elements.size(), 2u);
  g = GroupElements(f.cad, {}, {}, nullptr, ElementFilter::kAll, "DDDD");
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].elements, std::vector<int>{3});
  EXPECT_EQ(g[0].storey, kNoStorey);  // no storeys: one group per type
  EXPECT_TRUE(GroupElements(f.cad, {}, {}, nullptr, ElementFilter::kAll, "zzz").empty());
}

TEST(ElementBrowser, FiltersByTheInspection) {
  const Fixture f;
  const InspectionColouring k = ColourInspection(f.cad, f.report);
  auto only = [&](ElementFilter filter) {
    std::vector<int> out;
    for (const ElementGroup& g : GroupElements(f.cad, {}, {}, &k, filter, ""))
      out.insert(out.end(), g.elements.begin(), g.elements.end());
    return out;
  };
  EXPECT_EQ(only(ElementFilter::kFlagged), std::vector<int>{2});
  EXPECT_EQ(only(ElementFilter::kMeasured), (std::vector<int>{0, 2}));
  EXPECT_EQ(only(ElementFilter::kNotSeen), std::vector<int>{3});
  EXPECT_EQ(only(ElementFilter::kAll).size(), 4u);
  // Before Inspect all the inspection's filters pass nothing.
  EXPECT_TRUE(GroupElements(f.cad, {}, {}, nullptr, ElementFilter::kFlagged, "").empty());
  EXPECT_EQ(ElementFilterFromName("not_seen"), ElementFilter::kNotSeen);
  EXPECT_FALSE(ElementFilterFromName("seen").has_value());
}

// A real IFC file (the duplex): every element in the storey its IFC text says contains it, the
// storeys lowest first, nothing lost.
TEST(ElementBrowser, GroupsTheDuplexByItsBuildingStoreys) {
  const char* path = PLUMBLINE_SHARED_DIR "/data/ifc/duplex.ifc";
  Result<CadModel> cad = LoadCadModel(path);
  ASSERT_TRUE(cad.ok()) << cad.error().message;
  Result<IfcTextFacts> facts = ReadIfcText(path);
  ASSERT_TRUE(facts.ok()) << facts.error().message;
  const ElementStoreys storeys = StoreysOf(*facts);
  ASSERT_GE(storeys.order.size(), 2u);
  const std::vector<ElementGroup> groups =
      GroupElements(*cad, storeys.by_guid, storeys.order, nullptr, ElementFilter::kAll, "");
  std::size_t listed = 0, in_storeys = 0, rank = 0;
  for (const ElementGroup& g : groups) {
    // Storeys come in the file's order (then kNoStorey last).
    while (rank < storeys.order.size() && storeys.order[rank] != g.storey) ++rank;
    if (g.storey != kNoStorey) EXPECT_LT(rank, storeys.order.size()) << g.storey;
    for (int e : g.elements) {
      const CadElement& element = cad->elements[e];
      const auto it = facts->products.find(element.guid);
      const std::string want = it == facts->products.end() || it->second.storey.empty()
                                   ? std::string(kNoStorey)
                                   : it->second.storey;
      EXPECT_EQ(g.storey, want) << element.name;
      EXPECT_EQ(g.type, element.type.empty() ? "untyped" : element.type);
      in_storeys += g.storey != kNoStorey;
    }
    listed += g.elements.size();
  }
  EXPECT_EQ(listed, cad->elements.size());
  EXPECT_GT(in_storeys, cad->elements.size() / 2);
}

TEST(BcfView, CameraGoesIntoTheCadFrameAndTheViewSitsThere) {
  CadModel yup;  // assimp's IFC, glTF and the synthetic site: Y up
  const Eigen::Matrix3d ifc_from_cad = IfcFromCad(yup);
  BcfPerspectiveCamera c;
  c.viewpoint = {3, -10, 2};  // IFC: 10 m south of the origin, 2 m up
  c.direction = Eigen::Vector3d(0, 2, -0.2);
  c.up = Eigen::Vector3d::UnitZ();
  c.field_of_view_deg = 50;
  const CadViewPose pose = CadViewFromBcf(c, ifc_from_cad);
  EXPECT_TRUE(pose.eye_in_cad.isApprox(Eigen::Vector3d(3, 2, 10), 1e-12)) << pose.eye_in_cad;
  EXPECT_TRUE(pose.forward_in_cad.isApprox(Eigen::Vector3d(0, -0.2, -2).normalized(), 1e-12));
  EXPECT_TRUE(pose.up_in_cad.isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  EXPECT_NEAR(pose.fov_y_rad, 50 * M_PI / 180, 1e-12);
  EXPECT_TRUE((ifc_from_cad * pose.eye_in_cad).isApprox(c.viewpoint, 1e-12));

  ViewCamera view;
  view.SetUp(glm::dvec3(0, 1, 0));
  const glm::dvec3 eye(3, 2, 10), forward(0, -0.2, -2);
  view.SetPose(eye, forward, pose.fov_y_rad, 7.5);
  EXPECT_LT(glm::length(view.Eye() - eye), 1e-9);
  EXPECT_LT(glm::length(glm::normalize(view.target() - view.Eye()) - glm::normalize(forward)),
            1e-9);
  EXPECT_NEAR(view.distance(), 7.5, 1e-12);
  EXPECT_NEAR(view.fov_y_rad(), pose.fov_y_rad, 1e-12);
}

TEST(BcfView, TheSharedExampleReadsAsTheWindowReadsIt) {
  const std::filesystem::path folder =
      PLUMBLINE_SHARED_DIR "/data/bcf/examples/2.1-component-selection";
  EXPECT_TRUE(IsBcfPath(folder));
  EXPECT_TRUE(IsBcfPath("x/site.BCFZIP"));
  EXPECT_FALSE(IsBcfPath("x/site.plumbline"));
  EXPECT_FALSE(IsBcfPath(folder / "5ed97d64-f1be-487e-9f80-5ad19576f51a"));
  Result<BcfArchive> a = ReadBcf(folder);
  ASSERT_TRUE(a.ok()) << a.error().message;
  ASSERT_EQ(a->topics.size(), 1u);
  const BcfViewpoint* v = MainViewpoint(a->topics[0]);
  ASSERT_NE(v, nullptr);
  ASSERT_TRUE(v->camera.has_value());
  ASSERT_EQ(v->selection.size(), 3u);
  EXPECT_EQ(v->selection[0], "1GU8BMEqHBQxVAbwRD$4Jj");
  // None of its GUIDs is in another model: nothing selected, and the window says so.
  CadModel other;
  other.elements = {Element("IfcWindow", "W", "3fk360iVDEdvsphxoNSy5M")};
  EXPECT_FALSE(FindBcfSelection(other, v->selection).element.has_value());
  other.elements.push_back(Element("IfcSlab", "S", "0AQJSsoeDDvwVqSNcwjy55"));
  const BcfSelection second = FindBcfSelection(other, v->selection);
  EXPECT_EQ(second.element, std::optional<std::size_t>(1));
  EXPECT_EQ(second.guid, "0AQJSsoeDDvwVqSNcwjy55");
}

TEST(FindingsScript, CommandsParseAndBadArgumentsFailEarly) {
  Result<std::vector<ScriptCommand>> ok = ParseScript(
      "inspect_all 0.005\ninspect_all\nexport_bcf all\nexport_bcf\nexport_report\n"
      "open_bcf /a b/site.bcfzip\ndrop /x/p.plumbline\nbcf_topic 2\nelements_search n1 0\n"
      "elements_clear\nelements_filter not_seen\nelements_choose IfcWindow_N1-01\n"
      "browse open /tmp\ntoggle deviation off\n",
      "s.txt");
  ASSERT_TRUE(ok.ok()) << ok.error().message;
  EXPECT_EQ((*ok)[5].args[0], "/a b/site.bcfzip");
  EXPECT_EQ((*ok)[8].args[0], "n1 0");
  const std::pair<const char*, const char*> bad[] = {
      {"inspect_all 2\n", "tolerance is in metres"},
      {"export_bcf some\n", "is not 'all'"},
      {"bcf_topic -1\n", "whole number"},
      {"elements_filter seen\n", "not all, flagged"},
      {"browse opened\n", "locate_images or open"},
  };
  for (const auto& [text, why] : bad) {
    Result<std::vector<ScriptCommand>> r = ParseScript(text, "s.txt");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.error().message.find(why), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace plumbline::app
