// The IFC text facts of two real files (shared/data/README.md), and the check that plumbline's
// CAD frame (assimp's, Y up) maps back onto the IFC world frame the files were authored in.
#include "plumbline/cad/ifc_text.hpp"

#include <gtest/gtest.h>

#include "plumbline/cad/cad_io.hpp"

namespace plumbline {
namespace {

constexpr char kDuplex[] = PLUMBLINE_SHARED_DIR "/data/ifc/duplex.ifc";
constexpr char kArchitectural[] = PLUMBLINE_SHARED_DIR "/data/bcf/examples/Architectural.ifc";

// The element's bounding box in the IFC world frame (metres), through IfcFromCad.
Eigen::AlignedBox3d IfcBox(const CadModel& model, const CadElement& e) {
  const Eigen::Matrix3d ifc_from_cad = IfcFromCad(model);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : e.vertices) box.extend(ifc_from_cad * v);
  return box;
}

// How many windows' IFC placement origins lie within `slack_m` of their geometry's box, with the
// CAD frame taken to IFC by `ifc_from_cad`.
int WindowsOnTheirGeometry(const CadModel& model, const IfcTextFacts& facts,
                           const Eigen::Matrix3d& ifc_from_cad, double slack_m, int* windows,
                           bool plan_only = false) {
  int on = 0;
  *windows = 0;
  for (const CadElement& e : model.elements) {
    if (e.type != "IfcWindow") continue;
    ++*windows;
    const auto it = facts.products.find(e.guid);
    if (it == facts.products.end() || !it->second.placed) continue;
    Eigen::AlignedBox3d box;
    for (const Eigen::Vector3d& v : e.vertices) box.extend(ifc_from_cad * v);
    const Eigen::Vector3d origin = it->second.world_from_product.translation();
    const double miss = plan_only ? Eigen::AlignedBox2d(box.min().head<2>(), box.max().head<2>())
                                        .exteriorDistance(origin.head<2>())
                                  : box.exteriorDistance(origin);
    if (miss > slack_m && ifc_from_cad.isApprox(IfcFromCad(model)))
      std::printf("%s: placement %.3f m from its geometry\n", e.name.c_str(), miss);
    on += miss <= slack_m;
  }
  return on;
}

TEST(IfcText, DuplexUnitsProjectStoreysAndWindows) {
  const Result<IfcTextFacts> facts = ReadIfcText(kDuplex);
  ASSERT_TRUE(facts.ok()) << facts.error().message;
  EXPECT_EQ(facts->length_unit, "METRE");
  EXPECT_EQ(facts->metres_per_unit, 1.0);
  EXPECT_EQ(facts->project_guid.size(), 22u);
  ASSERT_EQ(facts->storeys.size(), 4u);  // Level 1, Level 2, T/FDN, Roof
  EXPECT_EQ(facts->storeys[0].name, "T/FDN");
  EXPECT_DOUBLE_EQ(facts->storeys[0].elevation_m, -1.25);
  EXPECT_EQ(facts->storeys[1].name, "Level 1");
  EXPECT_EQ(facts->storeys[2].name, "Level 2");
  int windows = 0;
  for (const auto& [guid, p] : facts->products) {
    if (p.type != "IFCWINDOW") continue;
    ++windows;
    EXPECT_TRUE(p.placed) << guid;
    EXPECT_FALSE(p.storey.empty()) << guid;
  }
  EXPECT_EQ(windows, 24);
  const IfcProduct& w = facts->products.at("1hOSvn6df7F8_7GcBWlR72");  // #6426
  EXPECT_EQ(w.name, "M_Fixed:4835mm x 2420mm:4835mm x 2420mm:145788");
}

TEST(IfcText, CadFrameMapsBackOntoTheDuplexPlacements) {
  const Result<CadModel> model = LoadCadModel(kDuplex);
  ASSERT_TRUE(model.ok()) << model.error().message;
  const Result<IfcTextFacts> facts = ReadIfcText(kDuplex);
  ASSERT_TRUE(facts.ok());
  int windows = 0;
  // Every wall window's placement origin, composed from the IFC text alone, lies on its own
  // geometry (within 2 cm) once assimp's Y-up frame is taken back to the file's Z up. The two
  // roof skylights are placed relative to the roof with their origin 4.1 m below their geometry
  // (#23159: z = -3.6576 in the roof's frame), so for all 24 the origin lies within the
  // geometry's plan (x, y).
  EXPECT_EQ(WindowsOnTheirGeometry(*model, *facts, IfcFromCad(*model), 0.02, &windows), 22);
  EXPECT_EQ(windows, 24);
  EXPECT_EQ(WindowsOnTheirGeometry(*model, *facts, IfcFromCad(*model), 0.02, &windows, true), 24);
  // The test can fail: without undoing assimp's rotation, or with it undone the wrong way round
  // (y = +z), the placements miss their windows.
  EXPECT_LT(WindowsOnTheirGeometry(*model, *facts, Eigen::Matrix3d::Identity(), 0.02, &windows), 6);
  Eigen::Matrix3d flipped;
  flipped << 1, 0, 0, 0, 0, 1, 0, 1, 0;
  EXPECT_LT(WindowsOnTheirGeometry(*model, *facts, flipped, 0.02, &windows), 6);
  EXPECT_LT(WindowsOnTheirGeometry(*model, *facts, flipped, 0.02, &windows, true), 6);
  // The window's width runs along its placement's local x axis (IFC windows are placed so), and
  // its box there is OverallWidth (4.835 m) by OverallHeight (2.42 m).
  const CadElement& e = model->elements[*model->FindElement("1hOSvn6df7F8_7GcBWlR72")];
  const IfcProduct& p = facts->products.at(e.guid);
  const Eigen::AlignedBox3d box = IfcBox(*model, e);
  Eigen::AlignedBox3d local;
  for (const Eigen::Vector3d& v : e.vertices)
    local.extend(p.world_from_product.inverse() * (IfcFromCad(*model) * v));
  EXPECT_NEAR(local.sizes().x(), 4.835, 0.01);
  EXPECT_NEAR(local.sizes().z(), 2.42, 0.01);
  EXPECT_NEAR(box.sizes().z(), 2.42, 0.01);  // Z up in the IFC frame
}

TEST(IfcText, ArchitecturalIsInMillimetres) {
  const Result<IfcTextFacts> facts = ReadIfcText(kArchitectural);
  ASSERT_TRUE(facts.ok()) << facts.error().message;
  EXPECT_EQ(facts->length_unit, "MILLI METRE");
  EXPECT_DOUBLE_EQ(facts->metres_per_unit, 0.001);
  ASSERT_TRUE(facts->products.count("3fk360iVDEdvsphxoNSy5M"));
  const IfcProduct& w = facts->products.at("3fk360iVDEdvsphxoNSy5M");
  EXPECT_EQ(w.type, "IFCWINDOW");
  EXPECT_TRUE(w.placed);
  // In metres: a building of a few tens of metres, not kilometres.
  EXPECT_LT(w.world_from_product.translation().norm(), 200);
}

TEST(IfcText, NotStepTextGetsAMessage) {
  EXPECT_FALSE(ParseIfcText("solid x\nendsolid\n", "a.ifc").ok());
  const Result<IfcTextFacts> cut =
      ParseIfcText("ISO-10303-21;\nHEADER;ENDSEC;\nDATA;\n#1=IFCX(('", "b.ifc");
  // An unterminated string leaves no complete statement: nothing is read, nothing crashes.
  EXPECT_TRUE(cut.ok() || cut.error().message.find("b.ifc") != std::string::npos);
  const Result<IfcTextFacts> broken =
      ParseIfcText("ISO-10303-21;\nDATA;\n#1=IFCCARTESIANPOINT((1.,2.,;\nENDSEC;\n", "c.ifc");
  ASSERT_FALSE(broken.ok());
  EXPECT_NE(broken.error().message.find("c.ifc: entity #1"), std::string::npos)
      << broken.error().message;
}

// Found by fuzz_ifc_text: lists nested deeper than any export (here 100 000 levels) overflowed the
// stack; now the entity is refused by name (input kept in tests/fuzz/corpus/ifc_text).
TEST(IfcText, ListsNestedTooDeepAreRefusedNotAStackOverflow) {
  const std::string deep = std::string(100000, '(') + std::string(100000, ')');
  const Result<IfcTextFacts> r =
      ParseIfcText("ISO-10303-21;\nDATA;\n#7=IFCCARTESIANPOINT(" + deep + ");\nENDSEC;\n", "d.ifc");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("d.ifc: entity #7"), std::string::npos) << r.error().message;
  // 64 levels, as deep as the parser goes, still read.
  const std::string ok = std::string(63, '(') + "1." + std::string(63, ')');
  EXPECT_TRUE(
      ParseIfcText("ISO-10303-21;\nDATA;\n#7=IFCCARTESIANPOINT(" + ok + ");\nENDSEC;\n", "e.ifc")
          .ok());
}

}  // namespace
}  // namespace plumbline
