// The real-file acceptance test: Revit's "Duplex Apartment" IFC 2x3 sample (shared/data/README.md)
// against the facts in the IFC text itself.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline {
namespace {

constexpr char kDuplex[] = PLUMBLINE_SHARED_DIR "/data/ifc/duplex.ifc";

struct IfcWindowFacts {
  double overall_height = 0;
  double overall_width = 0;
};

// Splits a STEP entity's attribute list at top-level commas ('...' strings may hold commas and
// parentheses; '' is an escaped quote inside them).
std::vector<std::string> SplitAttributes(const std::string& args) {
  std::vector<std::string> out(1);
  int depth = 0;
  bool quoted = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const char c = args[i];
    if (quoted) {
      if (c == '\'' && i + 1 < args.size() && args[i + 1] == '\'') {
        out.back() += "''";
        ++i;
        continue;
      }
      if (c == '\'') quoted = false;
    } else if (c == '\'') {
      quoted = true;
    } else if (c == '(') {
      ++depth;
    } else if (c == ')') {
      --depth;
    } else if (c == ',' && depth == 0) {
      out.emplace_back();
      continue;
    }
    out.back() += c;
  }
  return out;
}

// GlobalId -> (OverallHeight, OverallWidth) of every IFCWINDOW entity. IFC 2x3 IfcWindow:
// (GlobalId, OwnerHistory, Name, Description, ObjectType, ObjectPlacement, Representation, Tag,
// OverallHeight, OverallWidth).
std::map<std::string, IfcWindowFacts> ParseIfcWindows(const std::string& text) {
  std::map<std::string, IfcWindowFacts> out;
  const std::string key = "=IFCWINDOW(";
  for (std::size_t at = text.find(key); at != std::string::npos; at = text.find(key, at + 1)) {
    const std::size_t begin = at + key.size();
    const std::size_t end = text.find(");", begin);
    if (end == std::string::npos) break;
    const std::vector<std::string> a = SplitAttributes(text.substr(begin, end - begin));
    if (a.size() < 10 || a[0].size() < 2) continue;
    const std::string guid = a[0].substr(1, a[0].size() - 2);  // strip the quotes
    out[guid] = {std::stod(a[a.size() - 2]), std::stod(a[a.size() - 1])};
  }
  return out;
}

// An element's extents in its own frame, with +Y up (assimp's IFC frame): the vertical extent,
// and the sides of the smallest-area rectangle around its plan (x, z) footprint. That
// rectangle has a side along one of the footprint's edges, so the projected triangle edges are
// the candidate directions; windows rotated in plan by any angle come out exact.
struct Extents {
  double vertical = 0;
  double plan_major = 0, plan_minor = 0;
  Eigen::Vector2d minor_direction = Eigen::Vector2d::UnitX();  // in (x, z)
};

Extents ElementExtents(const CadElement& e) {
  Extents out;
  double lo = 1e300, hi = -1e300;
  for (const auto& v : e.vertices) {
    lo = std::min(lo, v.y());
    hi = std::max(hi, v.y());
  }
  out.vertical = hi - lo;
  double best_area = 1e300;
  for (const Eigen::Vector3i& t : e.triangles) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& p = e.vertices[t[k]];
      const Eigen::Vector3d& q = e.vertices[t[(k + 1) % 3]];
      Eigen::Vector2d d(q.x() - p.x(), q.z() - p.z());
      if (d.norm() < 1e-3) continue;  // vertical edges and slivers give no direction
      d.normalize();
      const Eigen::Vector2d n(-d.y(), d.x());
      double a0 = 1e300, a1 = -1e300, b0 = 1e300, b1 = -1e300;
      for (const auto& v : e.vertices) {
        const Eigen::Vector2d w(v.x(), v.z());
        a0 = std::min(a0, w.dot(d));
        a1 = std::max(a1, w.dot(d));
        b0 = std::min(b0, w.dot(n));
        b1 = std::max(b1, w.dot(n));
      }
      const double area = (a1 - a0) * (b1 - b0);
      if (area < best_area) {
        best_area = area;
        out.plan_major = std::max(a1 - a0, b1 - b0);
        out.plan_minor = std::min(a1 - a0, b1 - b0);
        out.minor_direction = (a1 - a0) < (b1 - b0) ? d : n;
      }
    }
  }
  return out;
}

class Duplex : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const auto t0 = std::chrono::steady_clock::now();
    auto loaded = LoadCadModel(kDuplex);
    load_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    ASSERT_TRUE(loaded.ok()) << loaded.error().message;
    model_ = new CadModel(std::move(loaded).value());
    std::printf("duplex.ifc: loaded in %.3f s, %zu elements, %zu triangles\n", load_seconds_,
                model_->elements.size(), model_->TriangleCount());
    for (const auto& [type, n] : model_->CountByType())
      std::printf("  %-22s %zu\n", type.c_str(), n);
  }
  static void TearDownTestSuite() {
    delete model_;
    model_ = nullptr;
  }
  void SetUp() override { ASSERT_NE(model_, nullptr); }

  static std::size_t CountType(const std::string& type) {
    return std::count_if(model_->elements.begin(), model_->elements.end(),
                         [&](const CadElement& e) { return e.type == type; });
  }

  static CadModel* model_;
  static double load_seconds_;
};
CadModel* Duplex::model_ = nullptr;
double Duplex::load_seconds_ = 0;

TEST_F(Duplex, FrameUnitsAndSize) {
  EXPECT_EQ(model_->up_axis, Eigen::Vector3d::UnitY());
  EXPECT_EQ(model_->up_axis_source, "format default");
  EXPECT_DOUBLE_EQ(model_->metres_per_unit, 1.0);
  // assimp's 251 meshes hold 16,217 triangles, but 64 of them (IfcMappedItem geometry of
  // repeated window, door and furniture types) are placed more than once: 25,489 as placed.
  const std::size_t triangles = model_->TriangleCount();
  EXPECT_GT(triangles, 24000u);
  EXPECT_LT(triangles, 27000u);
  // A two-storey duplex: about 9 m x 27 m in plan, about 8 m from footing to roof, Y up.
  const Eigen::AlignedBox3d box = model_->Bounds();
  const Eigen::Vector3d size = box.sizes();
  std::printf("bounds min (%.3f, %.3f, %.3f) max (%.3f, %.3f, %.3f)\n", box.min().x(),
              box.min().y(), box.min().z(), box.max().x(), box.max().y(), box.max().z());
  EXPECT_GT(size.x(), 8.0);
  EXPECT_LT(size.x(), 11.0);
  EXPECT_GT(size.y(), 7.0);
  EXPECT_LT(size.y(), 10.0);
  EXPECT_GT(size.z(), 24.0);
  EXPECT_LT(size.z(), 29.0);
}

TEST_F(Duplex, ElementRule) {
  // Products become elements wherever they hang: stair parts under IfcStair (which owns no
  // triangles itself and is dropped), furniture under IfcSpace (skipped by default).
  EXPECT_EQ(CountType("IfcWindow"), 24u);
  EXPECT_EQ(CountType("IfcDoor"), 14u);
  EXPECT_EQ(CountType("IfcStairFlight"), 2u);
  EXPECT_EQ(CountType("IfcFurnishingElement"), 61u);
  EXPECT_EQ(CountType("IfcStair"), 0u);
  for (const char* none : {"IfcSpace", "IfcOpeningElement", "IfcProject", "IfcSite", "IfcBuilding",
                           "IfcBuildingStorey", ""}) {
    EXPECT_EQ(CountType(none), 0u) << none;
  }
  for (const CadElement& e : model_->elements) {
    EXPECT_EQ(e.guid.size(), 22u) << e.name;
    EXPECT_FALSE(e.triangles.empty()) << e.name;
    EXPECT_EQ(e.triangle_material.size(), e.triangles.size()) << e.name;
  }
}

TEST_F(Duplex, WindowsMatchTheirIfcOverallWidthAndHeight) {
  const auto text = ReadFileBytes(kDuplex);
  ASSERT_TRUE(text.ok()) << text.error().message;
  const std::map<std::string, IfcWindowFacts> facts = ParseIfcWindows(*text);
  ASSERT_EQ(facts.size(), 24u);
  ASSERT_EQ(facts.at("1hOSvn6df7F8_7GcBWlR72").overall_width, 4.834999999999996);  // #6426

  double max_width_dev = 0, max_height_dev = 0, max_depth_dev = 0;
  std::size_t vertical = 0, skylights = 0;
  std::map<std::string, int> seen;
  for (const CadElement& e : model_->elements) {
    if (e.type != "IfcWindow") continue;
    SCOPED_TRACE(e.name);
    ASSERT_EQ(e.guid.size(), 22u);
    ++seen[e.guid];
    const auto f = facts.find(e.guid);
    ASSERT_NE(f, facts.end()) << "no IFCWINDOW with GlobalId " << e.guid;
    const Extents x = ElementExtents(e);
    if (x.vertical > x.plan_minor) {
      // A window in a wall: thickness across the wall, width along it, height up.
      ++vertical;
      max_width_dev = std::max(max_width_dev, std::abs(x.plan_major - f->second.overall_width));
      max_height_dev = std::max(max_height_dev, std::abs(x.vertical - f->second.overall_height));
      max_depth_dev = std::max(max_depth_dev, std::abs(x.plan_minor - 0.417));
      EXPECT_NEAR(x.plan_major, f->second.overall_width, 1e-3);
      EXPECT_NEAR(x.vertical, f->second.overall_height, 1e-3);
      EXPECT_NEAR(x.plan_minor, 0.417, 1e-3);
    } else {
      // A skylight lies flat in the roof (0.178 m deep). Its OverallWidth (1.1725) is one plan
      // side; its OverallHeight (0.6348) is not an extent of its geometry, whose other side
      // measures 1.2245 m: Revit's skylight family exports a different quantity there.
      ++skylights;
      EXPECT_NEAR(x.vertical, 0.1778, 1e-3);
      EXPECT_NEAR(x.plan_minor, f->second.overall_width, 1e-3);
      EXPECT_NEAR(x.plan_major, 1.2245, 1e-3);
      EXPECT_GT(std::abs(x.plan_major - f->second.overall_height), 0.5);
      max_width_dev = std::max(max_width_dev, std::abs(x.plan_minor - f->second.overall_width));
    }
  }
  EXPECT_EQ(seen.size(), 24u);  // every IFC window once
  for (const auto& [guid, n] : seen) EXPECT_EQ(n, 1) << guid;
  EXPECT_EQ(vertical, 22u);
  EXPECT_EQ(skylights, 2u);
  std::printf(
      "windows: %zu in walls, %zu skylights; max deviation width %.2e m, height %.2e m, "
      "depth %.2e m\n",
      vertical, skylights, max_width_dev, max_height_dev, max_depth_dev);
}

TEST_F(Duplex, ExtentsDoNotDependOnPlanRotation) {
  const auto i = model_->FindElement("1hOSvn6df7F8_7GcBWlR72");
  ASSERT_TRUE(i.has_value());
  const Extents straight = ElementExtents(model_->elements[*i]);
  CadElement turned = model_->elements[*i];
  const Eigen::Matrix3d r = Eigen::AngleAxisd(0.65, Eigen::Vector3d::UnitY()).toRotationMatrix();
  for (auto& v : turned.vertices) v = r * v;
  const Extents x = ElementExtents(turned);
  EXPECT_NEAR(x.plan_major, straight.plan_major, 1e-9);
  EXPECT_NEAR(x.plan_minor, straight.plan_minor, 1e-9);
  EXPECT_NEAR(x.vertical, straight.vertical, 1e-9);
  EXPECT_NEAR(x.plan_major, 4.835, 1e-6);
}

TEST_F(Duplex, RaysThroughEachWindowHitThatWindow) {
  const RayCaster caster(*model_);
  std::size_t windows = 0;
  for (std::size_t i = 0; i < model_->elements.size(); ++i) {
    const CadElement& e = model_->elements[i];
    if (e.type != "IfcWindow") continue;
    ++windows;
    const Extents x = ElementExtents(e);
    const Eigen::Vector3d centre = e.bbox.center();
    // Across the thickness: horizontal for windows in walls, vertical for skylights.
    const Eigen::Vector3d across =
        x.vertical > x.plan_minor ? Eigen::Vector3d(x.minor_direction.x(), 0, x.minor_direction.y())
                                  : Eigen::Vector3d::UnitY();
    // From 0.6 m out on either side (outside the 0.417 m frame), one side at least sees it first.
    bool hit_it = false;
    for (double side : {1.0, -1.0}) {
      const auto hit = caster.FirstHit(centre + side * 0.6 * across, -side * across, 0.0, 1.2);
      if (hit && hit->element == static_cast<int>(i)) hit_it = true;
    }
    EXPECT_TRUE(hit_it) << e.name;
  }
  EXPECT_EQ(windows, 24u);
}

}  // namespace
// The model read in a child process (the default, CadLoadOptions::isolate) is the model read
// here, element by element and vertex by vertex: the pipe carries everything.
TEST_F(Duplex, ReadInAChildProcessIsTheSameModelAsReadHere) {
  CadLoadOptions here, child;
  here.isolate = false;
  here.cache_dir.clear();  // both read, neither from the model cache
  child.cache_dir.clear();
  auto direct = LoadCadModel(kDuplex, here);
  ASSERT_TRUE(direct.ok()) << direct.error().message;
  auto isolated = LoadCadModel(kDuplex, child);
  ASSERT_TRUE(isolated.ok()) << isolated.error().message;
  const CadModel& a = *isolated;
  const CadModel& b = *direct;
  EXPECT_EQ(a.source, b.source);
  EXPECT_EQ(a.materials, b.materials);
  EXPECT_EQ(a.up_axis, b.up_axis);
  EXPECT_EQ(a.up_axis_source, b.up_axis_source);
  EXPECT_EQ(a.metres_per_unit, b.metres_per_unit);
  ASSERT_EQ(a.elements.size(), b.elements.size());
  for (std::size_t i = 0; i < a.elements.size(); ++i) {
    const CadElement& x = a.elements[i];
    const CadElement& y = b.elements[i];
    ASSERT_EQ(x.name, y.name);
    EXPECT_EQ(x.type, y.type);
    EXPECT_EQ(x.guid, y.guid);
    EXPECT_EQ(x.vertices, y.vertices) << x.name;
    EXPECT_EQ(x.triangles, y.triangles) << x.name;
    EXPECT_EQ(x.triangle_material, y.triangle_material) << x.name;
    EXPECT_EQ(x.bbox.min(), y.bbox.min()) << x.name;
    EXPECT_EQ(x.bbox.max(), y.bbox.max()) << x.name;
  }
}

// A read that outlasts read_timeout_s is stopped and refused with the limit in the message.
TEST(LoadCadModelIsolated, AReadPastItsTimeLimitIsStoppedAndRefused) {
  CadLoadOptions quick;
  quick.read_timeout_s = 0.001;  // duplex.ifc takes far longer than a millisecond to read
  quick.cache_dir.clear();       // a model read before would come from the cache, unread
  const auto r = LoadCadModel(kDuplex, quick);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("duplex.ifc"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("longer than 0.001 s"), std::string::npos) << r.error().message;
}

}  // namespace plumbline
