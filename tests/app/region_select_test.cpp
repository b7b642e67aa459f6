// The inspection region (src/app/region_select.hpp): membership keeps the order elements were
// added, a screen box takes exactly the elements whose outward face centre projects inside it,
// the pick finds the element under a screen point, and names round trip through the project's
// form with missing names reported.
#include "region_select.hpp"

#include <gtest/gtest.h>

namespace plumbline::app {
namespace {

// A thin panel (two triangles each side) in the z = 0 facade plane, x in [x0, x0 + 1], y in [0, 1],
// 2 cm deep so that its outward face is +z.
CadElement Panel(const std::string& name, double x0) {
  CadElement e;
  e.name = name;
  for (double z : {0.0, -0.02})
    for (const auto& [x, y] : {std::pair{0.0, 0.0}, {1.0, 0.0}, {1.0, 1.0}, {0.0, 1.0}})
      e.vertices.emplace_back(x0 + x, y, z);
  e.triangles = {{0, 1, 2}, {0, 2, 3}, {4, 6, 5}, {4, 7, 6}};
  for (const Eigen::Vector3d& v : e.vertices) e.bbox.extend(v);
  return e;
}

// Three panels side by side (x from 0 to 3, 0.5 m gaps) and a registered map with one keyframe.
std::unique_ptr<SpatialDatabase> ThreePanels() {
  CadModel cad;
  cad.source = "three panels";
  cad.elements = {Panel("A", 0), Panel("B", 1.5), Panel("C", 3)};
  ProjectData p;
  Camera camera;
  camera.id = 1;
  camera.width = 640;
  camera.height = 480;
  camera.fx = camera.fy = 500;
  camera.cx = 319.5;
  camera.cy = 239.5;
  p.map.cameras = {camera};
  Keyframe k;
  k.id = 1;
  k.camera_id = 1;
  p.map.keyframes = {k};
  MapPoint point;
  point.id = 1;
  p.map.points = {point};
  p.registered = true;
  p.keyframe_cam_from_cad = {Rigid3d()};
  p.point_in_cad = {Eigen::Vector3d(0, 0, 0)};
  Result<std::unique_ptr<SpatialDatabase>> db =
      SpatialDatabase::FromData(std::move(p), std::move(cad));
  EXPECT_TRUE(db.ok()) << db.error().message;
  return db.ok() ? std::move(*db) : nullptr;
}

// Looking at the panels from 6 m in front (+z), panel B in the middle.
ViewCamera FrontCamera() {
  ViewCamera camera;
  camera.Fit({0, 0, -0.02}, {4, 1, 0});
  camera.LookAt({2, 0.5, 0}, {0, 0, 1}, 1.5);
  return camera;
}

TEST(InspectionRegion, KeepsTheOrderOfAdditionAndCountsRevisions) {
  InspectionRegion r;
  r.Reset(5);
  EXPECT_TRUE(r.Add(3));
  EXPECT_TRUE(r.Add(1));
  EXPECT_FALSE(r.Add(3));  // already in
  EXPECT_FALSE(r.Add(5));  // no such element
  EXPECT_FALSE(r.Add(-1));
  EXPECT_EQ(r.elements(), (std::vector<int>{3, 1}));
  const std::uint64_t before = r.revision();
  EXPECT_TRUE(r.Toggle(3));
  EXPECT_FALSE(r.Contains(3));
  EXPECT_TRUE(r.Toggle(0));
  EXPECT_EQ(r.elements(), (std::vector<int>{1, 0}));
  EXPECT_EQ(r.revision(), before + 2);
  EXPECT_TRUE(r.unsaved());
  r.MarkSaved(r.revision());
  EXPECT_FALSE(r.unsaved());
  EXPECT_TRUE(r.Clear());
  EXPECT_FALSE(r.Clear());
  EXPECT_TRUE(r.empty());
  EXPECT_TRUE(r.unsaved());
}

TEST(RegionSelect, ABoxTakesTheElementsWhoseFaceCentreProjectsInside) {
  const std::unique_ptr<SpatialDatabase> db = ThreePanels();
  ASSERT_TRUE(db);
  const ViewCamera camera = FrontCamera();
  const ScreenRect viewport{320, 0, 640, 800};
  // Where each panel's outward face centre (x0 + 0.5, 0.5, 0) lands.
  std::vector<glm::dvec2> at;
  for (double x : {0.5, 2.0, 3.5}) {
    const std::optional<glm::dvec2> s = camera.ToScreen({x, 0.5, 0}, viewport);
    ASSERT_TRUE(s);
    at.push_back(*s);
  }
  // A small box around B's centre: B only.
  EXPECT_EQ(
      ElementsInScreenBox(*db, camera, viewport,
                          RectFromCorners(at[1].x + 5, at[1].y + 5, at[1].x - 5, at[1].y - 5)),
      std::vector<int>{1});
  // From A's centre to B's: both (the box is closed); C's centre is outside.
  EXPECT_EQ(ElementsInScreenBox(*db, camera, viewport,
                                RectFromCorners(at[0].x, at[0].y - 1, at[1].x, at[1].y + 1)),
            (std::vector<int>{0, 1}));
  // Between the centres: none, though the box overlaps A's and B's faces.
  EXPECT_TRUE(
      ElementsInScreenBox(*db, camera, viewport,
                          RectFromCorners(at[0].x + 10, at[0].y - 50, at[1].x - 10, at[1].y + 50))
          .empty());
  // The whole view: all three.
  EXPECT_EQ(ElementsInScreenBox(*db, camera, viewport, viewport), (std::vector<int>{0, 1, 2}));
  // Behind the eye nothing is taken, though the perspective division would put it on screen:
  // the eye at z ~ 23 looking along +z, away from the panels.
  ViewCamera away;
  away.LookAt({2, 0.5, 30}, {0, 0, -1}, 1.5);
  ASSERT_GT(away.Eye().z, 1.0);
  EXPECT_TRUE(ElementsInScreenBox(*db, away, viewport, viewport).empty());
}

TEST(RegionSelect, ThePickFindsTheElementUnderTheCursor) {
  const std::unique_ptr<SpatialDatabase> db = ThreePanels();
  ASSERT_TRUE(db);
  const ViewCamera camera = FrontCamera();
  const ScreenRect viewport{320, 0, 640, 800};
  const std::optional<glm::dvec2> on_c = camera.ToScreen({3.2, 0.8, 0}, viewport);
  const std::optional<glm::dvec2> gap = camera.ToScreen({1.25, 0.5, 0}, viewport);
  ASSERT_TRUE(on_c && gap);
  EXPECT_EQ(ElementAtScreen(*db, camera, viewport, on_c->x, on_c->y), 2);
  EXPECT_EQ(ElementAtScreen(*db, camera, viewport, gap->x, gap->y), -1);
}

TEST(RegionSelect, NamesRoundTripAndMissingOnesAreReported) {
  const std::unique_ptr<SpatialDatabase> db = ThreePanels();
  ASSERT_TRUE(db);
  std::vector<std::string> missing;
  const InspectionRegion r = RegionFromNames(db->cad(), {"C", "gone", "A"}, &missing);
  EXPECT_EQ(r.elements(), (std::vector<int>{2, 0}));
  EXPECT_EQ(missing, std::vector<std::string>{"gone"});
  EXPECT_EQ(RegionNames(db->cad(), r), (std::vector<std::string>{"C", "A"}));
}

}  // namespace
}  // namespace plumbline::app
