#include "plumbline/cad/cad_io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <fstream>
#include <random>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

constexpr char kWallName[] = "IfcWall_Basic-Wall:200mm_2O2Fr$t4X7Zf8NOew3FNtn";
constexpr char kWindowName[] = "IfcWindow_W-1_1hOSvn6df7F8_7GcBWlR72";
constexpr char kPanelName[] = "roof_panel";

// A folder of its own per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    path_ = fs::temp_directory_path() / ("plumbline_cad_" + std::to_string(::getpid()) + "_" +
                                         info->test_suite_name() + "_" + info->name());
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }
  fs::path operator/(const std::string& name) const { return path_ / name; }

 private:
  fs::path path_;
};

void WriteText(const fs::path& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

// A CAD fuzz-corpus input written as `file`: the corpus's first byte picks the format, the rest
// is the file (tests/fuzz/fuzz_cad.cpp).
void WriteCorpusInput(const std::string& name, const fs::path& file) {
  const auto bytes =
      ReadFileBytes(std::string(PLUMBLINE_SOURCE_DIR "/tests/fuzz/corpus/cad/") + name);
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  WriteText(file, bytes->substr(1));
}

// After a damaged file, this process still loads a good model.
void ExpectAGoodModelStillLoads(const fs::path& dir) {
  WriteText(dir / "good.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
  const auto again = LoadCadModel(dir / "good.obj");
  ASSERT_TRUE(again.ok()) << again.error().message;
  EXPECT_EQ(again->TriangleCount(), 1u);
}

int AddVertex(CadElement* e, double x, double y, double z) {
  e->vertices.emplace_back(x, y, z);
  return static_cast<int>(e->vertices.size()) - 1;
}

// Box [lo, hi] as 12 outward-facing triangles, all of material `material`.
CadElement Box(const std::string& name, const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
               int material) {
  CadElement e;
  e.name = name;
  ParseIfcNodeName(name, &e.type, &e.guid);
  for (int i = 0; i < 8; ++i) {
    AddVertex(&e, (i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    e.triangles.emplace_back(q[0], q[1], q[2]);
    e.triangles.emplace_back(q[0], q[2], q[3]);
  }
  e.triangle_material.assign(e.triangles.size(), material);
  for (const auto& v : e.vertices) e.bbox.extend(v);
  return e;
}

// Three elements: a typed wall (one material), a typed window with two materials (two meshes on
// export), an untyped panel. Coordinates are multiples of 1/8, exact in float, so a round trip
// through a float format must give them back bit for bit.
CadModel SmallModel() {
  CadModel m;
  m.materials = {"Concrete", "Glass", "Sash"};
  m.elements.push_back(Box(kWallName, {0, 0, 0}, {4, 3, 0.25}, 0));

  CadElement w;
  w.name = kWindowName;
  ParseIfcNodeName(w.name, &w.type, &w.guid);
  const int a = AddVertex(&w, 1, 1, 0.5), b = AddVertex(&w, 2.5, 1, 0.5);
  const int c = AddVertex(&w, 2.5, 2.25, 0.5), d = AddVertex(&w, 1, 2.25, 0.5);
  const int e = AddVertex(&w, 0.875, 0.875, 0.5), f = AddVertex(&w, 2.625, 0.875, 0.5);
  w.triangles = {{a, b, c}, {a, c, d}, {e, f, b}, {e, b, a}};
  w.triangle_material = {1, 1, 2, 2};
  for (const auto& v : w.vertices) w.bbox.extend(v);
  m.elements.push_back(w);

  CadElement p;
  p.name = kPanelName;
  AddVertex(&p, -1, 3.5, -1);
  AddVertex(&p, 5, 3.5, -1);
  AddVertex(&p, 5, 3.5, 1.125);
  p.triangles = {{0, 2, 1}};
  p.triangle_material = {0};
  for (const auto& v : p.vertices) p.bbox.extend(v);
  m.elements.push_back(p);
  return m;
}

// An element's triangles as corner positions plus material name, each rotated to start at its
// smallest corner (keeping the winding), sorted: comparable across any re-indexing.
using Corners = std::array<double, 9>;
std::vector<std::pair<Corners, std::string>> CanonicalTriangles(const CadModel& m,
                                                                const CadElement& e) {
  std::vector<std::pair<Corners, std::string>> out;
  for (std::size_t t = 0; t < e.triangles.size(); ++t) {
    std::array<std::array<double, 3>, 3> c;
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& v = e.vertices[e.triangles[t][k]];
      c[k] = {v.x(), v.y(), v.z()};
    }
    const int first = static_cast<int>(std::min_element(c.begin(), c.end()) - c.begin());
    std::rotate(c.begin(), c.begin() + first, c.end());
    Corners flat;
    for (int k = 0; k < 9; ++k) flat[k] = c[k / 3][k % 3];
    const std::string material =
        t < e.triangle_material.size() ? m.materials.at(e.triangle_material[t]) : "";
    out.emplace_back(flat, material);
  }
  std::sort(out.begin(), out.end());
  return out;
}

void ExpectSameGeometry(const CadModel& expected, const CadModel& actual, bool materials) {
  ASSERT_EQ(actual.elements.size(), expected.elements.size());
  for (const CadElement& want : expected.elements) {
    SCOPED_TRACE(want.name);
    const auto index = actual.FindElement(want.name);
    ASSERT_TRUE(index.has_value());
    const CadElement& got = actual.elements[*index];
    EXPECT_EQ(got.name, want.name);
    EXPECT_EQ(got.type, want.type);
    EXPECT_EQ(got.guid, want.guid);
    EXPECT_EQ(got.vertices.size(), want.vertices.size());
    ASSERT_EQ(got.triangles.size(), want.triangles.size());
    const auto a = CanonicalTriangles(expected, want);
    const auto b = CanonicalTriangles(actual, got);
    for (std::size_t t = 0; t < a.size(); ++t) {
      for (int k = 0; k < 9; ++k) EXPECT_NEAR(b[t].first[k], a[t].first[k], 1e-6);
      if (materials) {
        EXPECT_EQ(b[t].second, a[t].second);
      }
    }
    EXPECT_LT((got.bbox.min() - want.bbox.min()).norm(), 1e-6);
    EXPECT_LT((got.bbox.max() - want.bbox.max()).norm(), 1e-6);
  }
}

// ------------------------------------------------------------------------------------------
// ParseIfcNodeName and CadModel

TEST(ParseIfcNodeName, SplitsTypeAndGlobalIdContainingUnderscores) {
  std::string type, guid;
  ASSERT_TRUE(ParseIfcNodeName(
      "IfcWindow_M_Fixed:4835mmx2420mm:4835mmx2420mm:145788_1hOSvn6df7F8_7GcBWlR72", &type, &guid));
  EXPECT_EQ(type, "IfcWindow");
  EXPECT_EQ(guid, "1hOSvn6df7F8_7GcBWlR72");

  ASSERT_TRUE(ParseIfcNodeName("IfcWallStandardCase_BasicWall:Interior_2O2Fr$t4X7Zf8NOew3FNtn",
                               &type, &guid));
  EXPECT_EQ(type, "IfcWallStandardCase");
  EXPECT_EQ(guid, "2O2Fr$t4X7Zf8NOew3FNtn");

  // An empty Name field: the type's separator doubles as the GlobalId's.
  ASSERT_TRUE(ParseIfcNodeName("IfcSlab_3ThA22djr8AQQ9eQMA5s7I", &type, &guid));
  EXPECT_EQ(type, "IfcSlab");
  EXPECT_EQ(guid, "3ThA22djr8AQQ9eQMA5s7I");
}

TEST(ParseIfcNodeName, RejectsNamesNotOfThatForm) {
  std::string type = "unchanged", guid = "unchanged";
  EXPECT_FALSE(ParseIfcNodeName("IfcMappedItem", &type, &guid));
  EXPECT_FALSE(ParseIfcNodeName("$RelAggregates", &type, &guid));
  EXPECT_FALSE(ParseIfcNodeName("Wall_Basic_2O2Fr$t4X7Zf8NOew3FNtn", &type, &guid));     // not Ifc
  EXPECT_FALSE(ParseIfcNodeName("IfcWall_Basic_2O2Fr$t4X7Zf8NOew3FNt", &type, &guid));   // 21
  EXPECT_FALSE(ParseIfcNodeName("IfcWall_Basic-2O2Fr$t4X7Zf8NOew3FNtn", &type, &guid));  // no '_'
  EXPECT_FALSE(ParseIfcNodeName("IfcWall_Basic_2O2Fr-t4X7Zf8NOew3FNtn", &type, &guid));  // '-'
  EXPECT_FALSE(ParseIfcNodeName("Ifc_Basic_2O2Fr$t4X7Zf8NOew3FNtn", &type, &guid));      // no type
  EXPECT_FALSE(ParseIfcNodeName("IfcWa:ll_Basic_2O2Fr$t4X7Zf8NOew3FNtn", &type, &guid));
  EXPECT_FALSE(ParseIfcNodeName("", &type, &guid));
  EXPECT_EQ(type, "unchanged");
  EXPECT_EQ(guid, "unchanged");
}

TEST(CadModel, CountsFindsAndBounds) {
  const CadModel m = SmallModel();
  EXPECT_EQ(m.TriangleCount(), 12u + 4u + 1u);
  const Eigen::AlignedBox3d box = m.Bounds();
  EXPECT_EQ(box.min(), Eigen::Vector3d(-1, 0, -1));
  EXPECT_EQ(box.max(), Eigen::Vector3d(5, 3.5, 1.125));
  EXPECT_EQ(m.FindElement(kWindowName), std::optional<std::size_t>(1));
  EXPECT_EQ(m.FindElement("2O2Fr$t4X7Zf8NOew3FNtn"), std::optional<std::size_t>(0));
  EXPECT_EQ(m.FindElement(kPanelName), std::optional<std::size_t>(2));
  EXPECT_FALSE(m.FindElement("nothing").has_value());
  EXPECT_FALSE(m.FindElement("").has_value());  // the panel's empty guid must not match
  using Count = std::pair<std::string, std::size_t>;
  EXPECT_EQ(m.CountByType(),
            (std::vector<Count>{{"IfcWall", 1}, {"IfcWindow", 1}, {"untyped", 1}}));
  EXPECT_TRUE(CadModel{}.Bounds().isEmpty());
}

// ------------------------------------------------------------------------------------------
// Loading: errors

TEST(LoadCadModel, MissingFileIsAnErrorNamingTheFile) {
  TempDir dir;
  const auto r = LoadCadModel(dir / "nope.ifc");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("nope.ifc"), std::string::npos);
  EXPECT_NE(r.error().message.find("not found"), std::string::npos);
}

TEST(LoadCadModel, FolderIsAnError) {
  TempDir dir;
  fs::create_directories(dir / "model.obj");
  const auto r = LoadCadModel(dir / "model.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("folder"), std::string::npos);
}

TEST(LoadCadModel, EmptyFileIsAnError) {
  TempDir dir;
  WriteText(dir / "empty.obj", "");
  const auto r = LoadCadModel(dir / "empty.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("empty.obj"), std::string::npos);
  EXPECT_NE(r.error().message.find("empty"), std::string::npos);
}

TEST(LoadCadModel, TruncatedIfcIsAnErrorWithAssimpsReason) {
  TempDir dir;
  const auto bytes = ReadFileBytes(PLUMBLINE_SHARED_DIR "/data/ifc/duplex.ifc");
  ASSERT_TRUE(bytes.ok()) << bytes.error().message;
  WriteText(dir / "cut.ifc", bytes->substr(0, bytes->size() * 3 / 10));
  const auto r = LoadCadModel(dir / "cut.ifc");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("cut.ifc"), std::string::npos);
  // assimp's own words follow ours ("cannot load model: IFC: ...").
  EXPECT_NE(r.error().message.find("cannot load model: "), std::string::npos) << r.error().message;
  EXPECT_GT(r.error().message.size(), r.error().message.find("cannot load model: ") + 20);
}

// Found by fuzzing (tests/fuzz/corpus/cad/assimp-ply-assert-abort): a damaged PLY fails one of
// assimp's internal checks in its triangulation step, which Debian's build aborts on. It must be
// a message naming the file, and the process must live on to load the next model.
TEST(LoadCadModel, AFileFailingAssimpsInternalCheckIsAnErrorNotAnAbort) {
  TempDir dir;
  WriteCorpusInput("assimp-ply-assert-abort", dir / "damaged.ply");
  if (HasFatalFailure()) return;
  const auto r = LoadCadModel(dir / "damaged.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("damaged.ply"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("assimp's internal check failed"), std::string::npos)
      << r.error().message;
  ExpectAGoodModelStillLoads(dir.path());
}

// Found by fuzzing (tests/fuzz/corpus/cad/assimp-ply-header-hang): assimp's PLY reader never
// returned on a header that lacks its "end_header" line.
TEST(LoadCadModel, APlyHeaderWithoutEndHeaderIsRefusedNotAHang) {
  TempDir dir;
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
      "property float z\nelement face 1\nproperty list uchar int vertex_indices\n";
  WriteText(dir / "cut.ply", header + "end_h 0 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto r = LoadCadModel(dir / "cut.ply");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("cut.ply"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("end_header"), std::string::npos) << r.error().message;
  // The same file with its header whole (and a blank after the keyword) reads.
  WriteText(dir / "whole.ply", header + "end_header \r\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto whole = LoadCadModel(dir / "whole.ply");
  ASSERT_TRUE(whole.ok()) << whole.error().message;
  EXPECT_EQ(whole->TriangleCount(), 1u);
}

// Found by fuzzing (tests/fuzz/corpus/cad/assimp-ifc-null-deref): assimp's IFC reader
// dereferences null on this damaged IFC. The read happens in a child process, so the crash is a
// message naming the file, and this process goes on.
TEST(LoadCadModel, AnIfcThatCrashesAssimpIsAnErrorAndTheProgramLivesOn) {
  TempDir dir;
  WriteCorpusInput("assimp-ifc-null-deref", dir / "crash.ifc");
  if (HasFatalFailure()) return;
  const auto r = LoadCadModel(dir / "crash.ifc");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("crash.ifc"), std::string::npos) << r.error().message;
  EXPECT_NE(r.error().message.find("crashed on this file"), std::string::npos) << r.error().message;
  ExpectAGoodModelStillLoads(dir.path());
}

TEST(LoadCadModel, RandomBytesAsObjIsAnError) {
  TempDir dir;
  std::mt19937 rng(7);
  std::string junk(4096, '\0');
  for (char& c : junk) c = static_cast<char>(rng() & 0xFF);
  WriteText(dir / "junk.obj", junk);
  const auto r = LoadCadModel(dir / "junk.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("junk.obj"), std::string::npos);
}

TEST(LoadCadModel, GarbageGlbIsAnError) {
  TempDir dir;
  std::mt19937 rng(11);
  std::string junk = "glTF";  // the right magic, then nonsense
  for (int i = 0; i < 300; ++i) junk.push_back(static_cast<char>(rng() & 0xFF));
  WriteText(dir / "junk.glb", junk);
  const auto r = LoadCadModel(dir / "junk.glb");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("junk.glb"), std::string::npos);
  EXPECT_NE(r.error().message.find("cannot load model"), std::string::npos) << r.error().message;
}

TEST(LoadCadModel, ModelWithoutTrianglesIsAnError) {
  TempDir dir;
  WriteText(dir / "lines.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nl 1 2\nl 2 3\n");
  const auto r = LoadCadModel(dir / "lines.obj");
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("lines.obj"), std::string::npos);
}

// ------------------------------------------------------------------------------------------
// Loading: elements, units, frames

TEST(LoadCadModel, ObjGroupsBecomeElementsWithUniqueVerticesAndUnitOverride) {
  TempDir dir;
  // Two groups; the second repeats positions (as OBJ writers do per face) which must merge.
  WriteText(dir / "two.obj",
            "v 0 0 0\nv 1000 0 0\nv 1000 1000 0\nv 0 1000 0\n"
            "v 0 0 500\nv 1000 0 500\nv 1000 0 500\nv 0 0 500\n"
            "g IfcSlab_floor\nf 1 2 3\nf 1 3 4\n"
            "g door_leaf\nusemtl leaf\nf 5 6 1\nusemtl frame\nf 8 1 2\nf 7 5 2\n");
  CadLoadOptions mm;
  mm.metres_per_unit = 0.001;
  const auto r = LoadCadModel(dir / "two.obj", mm);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->elements.size(), 2u);
  EXPECT_DOUBLE_EQ(r->metres_per_unit, 0.001);
  const auto slab = r->FindElement("IfcSlab_floor");
  const auto door = r->FindElement("door_leaf");
  ASSERT_TRUE(slab && door);
  EXPECT_EQ(r->elements[*slab].type, "IfcSlab");  // "Ifc" prefix without a GlobalId
  EXPECT_EQ(r->elements[*slab].guid, "");
  EXPECT_EQ(r->elements[*door].type, "");
  EXPECT_EQ(r->elements[*slab].triangles.size(), 2u);
  EXPECT_EQ(r->elements[*slab].vertices.size(), 4u);
  // v7 and v8 repeat v6 and v5, and the two materials put the door in two meshes that share
  // corners: 4 unique positions for the element.
  EXPECT_EQ(r->elements[*door].vertices.size(), 4u);
  EXPECT_EQ(r->elements[*door].triangles.size(), 3u);
  EXPECT_EQ(r->elements[*slab].bbox.max(), Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(r->elements[*door].bbox.max(), Eigen::Vector3d(1, 0, 0.5));
  EXPECT_EQ(r->up_axis, Eigen::Vector3d::UnitY());
  EXPECT_EQ(r->up_axis_source, "format default");
}

TEST(LoadCadModel, FacesThatCollapseAreDroppedWithTheirVertices) {
  TempDir dir;
  // v1 == v2, so "f 1 2 5" has no area once positions merge; v5 is used by nothing else and
  // must not widen the bbox.
  WriteText(dir / "sliver.obj",
            "v 0 0 0\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 5 5 5\n"
            "g IfcPlate_p\nf 1 2 5\nf 2 3 4\n");
  const auto r = LoadCadModel(dir / "sliver.obj");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->elements.size(), 1u);
  const CadElement& e = r->elements[0];
  EXPECT_EQ(e.triangles.size(), 1u);
  EXPECT_EQ(e.vertices.size(), 3u);
  EXPECT_EQ(e.bbox.max(), Eigen::Vector3d(1, 1, 0));
  for (const Eigen::Vector3i& t : e.triangles) EXPECT_LT(t.maxCoeff(), 3);
}

TEST(LoadCadModel, SkipTypesDropsThoseElementsOnly) {
  TempDir dir;
  WriteText(dir / "two.obj",
            "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\n"
            "g IfcSpace_room\nf 1 2 3\n"
            "g IfcWall_w\nf 1 3 4\n");
  const auto r = LoadCadModel(dir / "two.obj");  // default skips IfcSpace, IfcOpeningElement
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->elements.size(), 1u);
  EXPECT_EQ(r->elements[0].name, "IfcWall_w");
  CadLoadOptions keep_all;
  keep_all.skip_types.clear();
  EXPECT_EQ(LoadCadModel(dir / "two.obj", keep_all)->elements.size(), 2u);
}

// A minimal ASCII FBX as 3ds Max would write it: Z up, centimetres, one node translated 250 cm.
std::string MiniFbx(double unit_scale_factor) {
  return std::string(R"(; FBX 7.5.0 project file
FBXHeaderExtension:  {
	FBXHeaderVersion: 1003
	FBXVersion: 7500
}
GlobalSettings:  {
	Version: 1000
	Properties70:  {
		P: "UpAxis", "int", "Integer", "", 2
		P: "UpAxisSign", "int", "Integer", "", 1
		P: "FrontAxis", "int", "Integer", "", 1
		P: "FrontAxisSign", "int", "Integer", "", -1
		P: "CoordAxis", "int", "Integer", "", 0
		P: "CoordAxisSign", "int", "Integer", "", 1
		P: "UnitScaleFactor", "double", "Number", "", )") +
         std::to_string(unit_scale_factor) + R"(
	}
}
Objects:  {
	Geometry: 1000001, "Geometry::", "Mesh" {
		Vertices: *9 {
			a: 0,0,0,100,0,0,0,100,0
		}
		PolygonVertexIndex: *3 {
			a: 0,1,-3
		}
		GeometryVersion: 124
	}
	Model: 1000003, "Model::IfcSlab_roof", "Mesh" {
		Version: 232
		Properties70:  {
			P: "Lcl Translation", "Lcl Translation", "", "A", 0, 0, 250
		}
	}
}
Connections:  {
	C: "OO", 1000003, 0
	C: "OO", 1000001, 1000003
}
)";
}

TEST(LoadCadModel, FbxUnitAndUpAxisMetadataAndNodeTransform) {
  TempDir dir;
  WriteText(dir / "cm.fbx", MiniFbx(1.0));
  const auto r = LoadCadModel(dir / "cm.fbx");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_DOUBLE_EQ(r->metres_per_unit, 0.01);
  EXPECT_EQ(r->up_axis, Eigen::Vector3d::UnitZ());
  EXPECT_EQ(r->up_axis_source, "file metadata");
  ASSERT_EQ(r->elements.size(), 1u);
  const CadElement& e = r->elements[0];
  EXPECT_EQ(e.name, "IfcSlab_roof");
  EXPECT_EQ(e.type, "IfcSlab");
  // Node translation (0, 0, 250 cm) applied, then centimetres -> metres.
  EXPECT_LT((e.bbox.min() - Eigen::Vector3d(0, 0, 2.5)).norm(), 1e-9);
  EXPECT_LT((e.bbox.max() - Eigen::Vector3d(1, 1, 2.5)).norm(), 1e-9);

  // A file in metres (UnitScaleFactor 100), and an explicit override winning over metadata.
  WriteText(dir / "m.fbx", MiniFbx(100.0));
  EXPECT_DOUBLE_EQ(LoadCadModel(dir / "m.fbx")->metres_per_unit, 1.0);
  CadLoadOptions mm;
  mm.metres_per_unit = 0.001;
  const auto o = LoadCadModel(dir / "cm.fbx", mm);
  ASSERT_TRUE(o.ok());
  EXPECT_DOUBLE_EQ(o->metres_per_unit, 0.001);
  EXPECT_LT((o->elements[0].bbox.max() - Eigen::Vector3d(0.1, 0.1, 0.25)).norm(), 1e-9);
}

// ------------------------------------------------------------------------------------------
// Export

TEST(ExportCadModel, GlbRoundTripKeepsElements) {
  TempDir dir;
  const CadModel model = SmallModel();
  const Status s = ExportCadModel(model, dir / "small.glb");
  ASSERT_TRUE(s.ok()) << s.error().message;
  const auto r = LoadCadModel(dir / "small.glb");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ExpectSameGeometry(model, *r, /*materials=*/true);
  EXPECT_EQ(r->up_axis_source, "format default");
  // Nothing but the model itself is left in the folder (no staging folder, no temporaries).
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 1);
}

TEST(ExportCadModel, ObjRoundTripKeepsElementNames) {
  TempDir dir;
  const CadModel model = SmallModel();
  const Status s = ExportCadModel(model, dir / "small.obj");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(fs::exists(dir / "small.mtl"));  // the .obj names it, so it moves in beside it
  const auto r = LoadCadModel(dir / "small.obj");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ExpectSameGeometry(model, *r, /*materials=*/true);
}

TEST(ExportCadModel, GltfWritesItsBufferBesideIt) {
  TempDir dir;
  const CadModel model = SmallModel();
  const Status s = ExportCadModel(model, dir / "small.gltf");
  ASSERT_TRUE(s.ok()) << s.error().message;
  EXPECT_TRUE(fs::exists(dir / "small.bin"));
  const auto r = LoadCadModel(dir / "small.gltf");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ExpectSameGeometry(model, *r, /*materials=*/true);
}

TEST(ExportCadModel, PlyKeepsGeometryButNotElements) {
  // PLY has no node tree: assimp writes one vertex/face list and names nothing.
  TempDir dir;
  const CadModel model = SmallModel();
  ASSERT_TRUE(ExportCadModel(model, dir / "small.ply").ok());
  const auto r = LoadCadModel(dir / "small.ply");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->elements.size(), 1u);
  EXPECT_EQ(r->TriangleCount(), model.TriangleCount());
  EXPECT_LT((r->Bounds().min() - model.Bounds().min()).norm(), 1e-6);
  EXPECT_LT((r->Bounds().max() - model.Bounds().max()).norm(), 1e-6);
}

TEST(ExportCadModel, ReplacesAnExistingFile) {
  TempDir dir;
  WriteText(dir / "small.glb", "old contents");
  ASSERT_TRUE(ExportCadModel(SmallModel(), dir / "small.glb").ok());
  const auto r = LoadCadModel(dir / "small.glb");
  ASSERT_TRUE(r.ok()) << r.error().message;
  EXPECT_EQ(r->elements.size(), 3u);
}

TEST(ExportCadModel, RejectsUnknownExtensionAndEmptyModel) {
  TempDir dir;
  const Status a = ExportCadModel(SmallModel(), dir / "small.xyz");
  ASSERT_FALSE(a.ok());
  EXPECT_NE(a.error().message.find("small.xyz"), std::string::npos);
  const Status b = ExportCadModel(CadModel{}, dir / "empty.glb");
  ASSERT_FALSE(b.ok());
  EXPECT_NE(b.error().message.find("no triangles"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path()), fs::directory_iterator()), 0);
}

TEST(ExportCadModel, DuplexThroughGlbKeepsItsWindows) {
  TempDir dir;
  const auto ifc = LoadCadModel(PLUMBLINE_SHARED_DIR "/data/ifc/duplex.ifc");
  ASSERT_TRUE(ifc.ok()) << ifc.error().message;
  ASSERT_TRUE(ExportCadModel(*ifc, dir / "duplex.glb").ok());
  const auto glb = LoadCadModel(dir / "duplex.glb");
  ASSERT_TRUE(glb.ok()) << glb.error().message;
  EXPECT_EQ(glb->elements.size(), ifc->elements.size());
  EXPECT_EQ(glb->TriangleCount(), ifc->TriangleCount());
  std::size_t windows = 0;
  for (const CadElement& e : glb->elements) {
    if (e.type != "IfcWindow") continue;
    ++windows;
    EXPECT_EQ(e.guid.size(), 22u);
    const auto i = ifc->FindElement(e.guid);
    ASSERT_TRUE(i.has_value()) << e.name;
    // float storage: within a micrometre at these coordinates (|x| < 25 m)
    EXPECT_LT((e.bbox.min() - ifc->elements[*i].bbox.min()).cwiseAbs().maxCoeff(), 5e-6);
    EXPECT_LT((e.bbox.max() - ifc->elements[*i].bbox.max()).cwiseAbs().maxCoeff(), 5e-6);
  }
  EXPECT_EQ(windows, 24u);
}

}  // namespace
}  // namespace plumbline
