#include "plumbline/synth/building.hpp"

#include <gtest/gtest.h>

#include <map>

#include "plumbline/cad/ray_caster.hpp"

namespace plumbline {
namespace {

SiteConfig Config() {
  SiteConfig c;
  c.storeys = 3;
  c.bays = 4;
  c.bays_side = 2;
  return c;
}

TEST(ProceduralBuilding, ElementsAreSeparateAndNamedByType) {
  std::mt19937_64 rng(1);
  const SynthBuilding b = BuildProceduralBuilding(Config(), rng);
  // Windows on all four facades: 3 storeys x (4 + 2 + 4 + 2) bays.
  EXPECT_EQ(b.windows.size(), 36u);
  std::map<std::string, int> by_type;
  for (const auto& [type, n] : b.design.CountByType()) by_type[type] = static_cast<int>(n);
  EXPECT_EQ(by_type["IfcWindow"], 36);
  EXPECT_EQ(by_type["IfcWallStandardCase"], 12);  // one per facade per storey
  EXPECT_EQ(by_type["IfcSlab"], 3);
  EXPECT_EQ(by_type["IfcColumn"], 12);
  for (const CadElement& e : b.design.elements) {
    EXPECT_EQ(e.guid.size(), 22u) << e.name;
    EXPECT_FALSE(e.triangles.empty()) << e.name;
  }
  // The as-built adds the ground and nothing else.
  EXPECT_EQ(b.asbuilt.elements.size(), b.design.elements.size() + 1);
}

TEST(ProceduralBuilding, WindowsAreDesignedAndBuiltAsThePaperFound) {
  std::mt19937_64 rng(3);
  const SiteConfig c = Config();
  const SynthBuilding b = BuildProceduralBuilding(c, rng);
  double sum_w = 0, sum_h = 0;
  for (const WindowTruth& w : b.windows) {
    EXPECT_NEAR(w.design_width_m, 1.8288, 1e-12);
    EXPECT_NEAR(w.design_height_m, 1.8288, 1e-12);
    // Corners TL, TR, BR, BL seen from outside: TR is to the right of TL, where right = -n x up.
    const Eigen::Vector3d right = (-w.normal).cross(Eigen::Vector3d::UnitY());
    for (const auto& corners : {w.design_corners, w.asbuilt_corners}) {
      EXPECT_GT((corners[1] - corners[0]).dot(right), 1.0);
      EXPECT_GT(corners[0].y(), corners[3].y() + 1.0);
      EXPECT_NEAR((corners[1] - corners[0]).norm(), (corners[2] - corners[3]).norm(), 1e-12);
    }
    EXPECT_NEAR((w.asbuilt_corners[1] - w.asbuilt_corners[0]).norm(), w.asbuilt_width_m, 1e-12);
    EXPECT_NEAR((w.asbuilt_corners[0] - w.asbuilt_corners[3]).norm(), w.asbuilt_height_m, 1e-12);
    sum_w += w.asbuilt_width_m;
    sum_h += w.asbuilt_height_m;
  }
  const double n = static_cast<double>(b.windows.size());
  // Mean of 36 draws with sigma 1 cm: within 5 sigma / sqrt(36) of the built size.
  EXPECT_NEAR(sum_w / n, 2.01168, 5 * 0.01 / 6);
  EXPECT_NEAR(sum_h / n, 1.8288, 5 * 0.01 / 6);
}

TEST(ProceduralBuilding, OpeningsFitTheirWindows) {
  // A ray at each window's centre hits the window; 3 cm outside its outer frame it hits the wall.
  std::mt19937_64 rng(5);
  const SynthBuilding b = BuildProceduralBuilding(Config(), rng);
  for (const CadModel* model : {&b.design, &b.asbuilt}) {
    const RayCaster caster(*model);
    for (const WindowTruth& w : b.windows) {
      const auto& c = model == &b.design ? w.design_corners : w.asbuilt_corners;
      const Eigen::Vector3d centre = 0.25 * (c[0] + c[1] + c[2] + c[3]);
      const Eigen::Vector3d eye = centre + 5.0 * w.normal;
      const auto hit_in = caster.FirstHit(eye, centre - eye);
      ASSERT_TRUE(hit_in);
      EXPECT_EQ(model->elements[hit_in->element].name, w.element);
      const Eigen::Vector3d outside = c[0] + 0.03 * (c[0] - centre).normalized();
      const auto hit_out = caster.FirstHit(outside + 5.0 * w.normal, -w.normal);
      ASSERT_TRUE(hit_out);
      EXPECT_EQ(model->elements[hit_out->element].type, "IfcWallStandardCase") << w.element;
      EXPECT_NEAR(hit_out->distance, 5.0, 1e-6);  // the wall face is the corners' plane
    }
  }
}

TEST(GlobalId, DeterministicAndIfcAlphabet) {
  const std::string a = synth_detail::MakeGlobalId(1, "IfcWindowS1-01");
  EXPECT_EQ(a, synth_detail::MakeGlobalId(1, "IfcWindowS1-01"));
  EXPECT_NE(a, synth_detail::MakeGlobalId(2, "IfcWindowS1-01"));
  EXPECT_EQ(a.size(), 22u);
  EXPECT_NE(std::string("0123").find(a[0]), std::string::npos);
  for (char ch : a)
    EXPECT_TRUE(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '$');
}

}  // namespace
}  // namespace plumbline

namespace plumbline {
namespace {

// --model: the Revit duplex as the design; its 24 windows widened by 10 % plus deviation as built.
TEST(ModelBuilding, DuplexWindowsArePerturbedInTheirOwnPlane) {
  SiteConfig c;
  c.model = PLUMBLINE_SHARED_DIR "/data/ifc/duplex.ifc";
  std::mt19937_64 rng(9);
  auto b = BuildFromModel(c, rng);
  ASSERT_TRUE(b.ok()) << b.error().message;
  ASSERT_EQ(b->windows.size(), 24u);
  EXPECT_EQ(b->asbuilt.elements.size(), b->design.elements.size() + 1);  // + ground
  for (const WindowTruth& w : b->windows) {
    const double expected = w.design_width_m * (1 + c.model_window_widen_ratio);
    EXPECT_NEAR(w.asbuilt_width_m, expected, 5 * c.window_deviation_m) << w.element;
    EXPECT_NEAR(w.asbuilt_height_m, w.design_height_m, 5 * c.window_deviation_m) << w.element;
    EXPECT_NEAR((w.design_corners[1] - w.design_corners[0]).norm(), w.design_width_m, 1e-9);
    EXPECT_NEAR((w.asbuilt_corners[0] - w.asbuilt_corners[3]).norm(), w.asbuilt_height_m, 1e-9);
    // Perturbed in its own plane: the as-built corners stay on the design's outer face plane.
    for (int i = 0; i < 4; ++i)
      EXPECT_NEAR((w.asbuilt_corners[i] - w.design_corners[0]).dot(w.normal), 0.0, 1e-9);
    // The as-built element's extent along the wall matches the truth.
    const auto e = b->asbuilt.FindElement(w.element);
    ASSERT_TRUE(e.has_value());
    const Eigen::Vector3d right = (-w.normal).cross(Eigen::Vector3d::UnitY()).normalized();
    double lo = 1e9, hi = -1e9;
    for (const auto& v : b->asbuilt.elements[*e].vertices) {
      lo = std::min(lo, v.dot(right));
      hi = std::max(hi, v.dot(right));
    }
    EXPECT_NEAR(hi - lo, w.asbuilt_width_m, 1e-6) << w.element;
  }
}

TEST(ModelBuilding, MissingModelIsAnErrorNamingTheFile) {
  SiteConfig c;
  c.model = "/nonexistent/model.ifc";
  std::mt19937_64 rng(1);
  auto b = BuildFromModel(c, rng);
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("model.ifc"), std::string::npos);
}

}  // namespace
}  // namespace plumbline
