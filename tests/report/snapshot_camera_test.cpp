// The snapshot camera: a centred pinhole that BCF viewers reproduce exactly.
#include "plumbline/report/snapshot_camera.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace plumbline {
namespace {

Camera DroneCamera() {
  Camera c;  // the paper preset's proportions (1920 x 1080, a ~40 degree vertical field)
  c.width = 1920;
  c.height = 1080;
  c.fx = c.fy = 1480;
  c.cx = 965.5;
  c.cy = 537.25;
  c.k1 = -0.08;
  c.k2 = 0.02;
  return c;
}

Rigid3d SomePose() {
  return Rigid3d(
      Eigen::Quaterniond(Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized())),
      Eigen::Vector3d(0.5, -1.2, 14));
}

TEST(SnapshotCamera, Bcf21PadsANarrowPhotoOutToFortyFiveDegrees) {
  const Result<SnapshotView> v = PlanSnapshot(DroneCamera(), {1500, BcfVersion::k2_1});
  ASSERT_TRUE(v.ok()) << v.error().message;
  EXPECT_TRUE(v->padded);
  EXPECT_GE(v->VerticalFovDeg(), 45);
  EXPECT_LT(v->VerticalFovDeg(), 45.1);
  EXPECT_LE(std::max(v->width, v->height), 1500);
  // The photo sits centred, padded equally above and below.
  EXPECT_EQ(v->photo_y0, v->height - v->photo_y1);
  const double photo_fov =
      2 * std::atan((v->photo_y1 - v->photo_y0) / (2 * v->focal_px)) * 180 / M_PI;
  EXPECT_GT(photo_fov, 38);
  EXPECT_LT(photo_fov, 41);
}

TEST(SnapshotCamera, Bcf30KeepsTheTrueAngle) {
  const Result<SnapshotView> v = PlanSnapshot(DroneCamera(), {1500, BcfVersion::k3_0});
  ASSERT_TRUE(v.ok());
  EXPECT_FALSE(v->padded);
  EXPECT_LT(v->VerticalFovDeg(), 41);
  EXPECT_EQ(v->photo_y0, 0);
  EXPECT_EQ(v->photo_y1, v->height);
  EXPECT_EQ(v->width, 1500);
}

TEST(SnapshotCamera, TheCentredRectangleLiesInsideThePhoto) {
  const Camera c = DroneCamera();
  const SnapshotView v = *PlanSnapshot(c, {4000, BcfVersion::k3_0});
  // Every border pixel of the snapshot samples the photo (no black edge) ...
  for (int u = 0; u < v.width; u += 7)
    for (int row : {0, v.height - 1}) {
      const Eigen::Vector2d xy = (Eigen::Vector2d(u, row) - v.Centre()) / v.focal_px;
      const auto p = c.Project(Eigen::Vector3d(xy.x(), xy.y(), 1));
      ASSERT_TRUE(p && c.IsInside(*p)) << u << "," << row;
    }
  // ... and it is nearly the largest such: 1 % larger would leave the photo somewhere.
  bool outside = false;
  for (int u = 0; u < v.width; u += 7)
    for (int row : {0, v.height - 1}) {
      const Eigen::Vector2d xy = 1.01 * (Eigen::Vector2d(u, row) - v.Centre()) / v.focal_px;
      const auto p = c.Project(Eigen::Vector3d(xy.x(), xy.y(), 1));
      outside |= !p || !c.IsInside(*p);
    }
  for (int row = 0; row < v.height; row += 7)
    for (int u : {0, v.width - 1}) {
      const Eigen::Vector2d xy = 1.01 * (Eigen::Vector2d(u, row) - v.Centre()) / v.focal_px;
      const auto p = c.Project(Eigen::Vector3d(xy.x(), xy.y(), 1));
      outside |= !p || !c.IsInside(*p);
    }
  EXPECT_TRUE(outside);
}

TEST(SnapshotCamera, TheBcfCameraAloneReproducesTheSnapshot) {
  const Camera c = DroneCamera();
  const Rigid3d cam_from_cad = SomePose();
  Eigen::Matrix3d yup_to_zup;
  yup_to_zup << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> uni(-1, 1);
  for (BcfVersion version : {BcfVersion::k2_1, BcfVersion::k3_0})
    for (const Eigen::Matrix3d& ifc_from_cad :
         {Eigen::Matrix3d(Eigen::Matrix3d::Identity()), yup_to_zup}) {
      const SnapshotView v = *PlanSnapshot(c, {1500, version});
      const BcfPerspectiveCamera bcf = BcfCameraOf(cam_from_cad, ifc_from_cad, v);
      EXPECT_NEAR(bcf.aspect_ratio, double(v.width) / v.height, 1e-12);
      for (int i = 0; i < 200; ++i) {
        const Eigen::Vector3d p_cam(4 * uni(rng), 3 * uni(rng), 10 + 5 * uni(rng));
        const Eigen::Vector3d p_cad = cam_from_cad.inverse() * p_cam;
        const auto through_bcf = ProjectThroughBcf(bcf, v.width, v.height, ifc_from_cad * p_cad);
        ASSERT_TRUE(through_bcf.has_value());
        EXPECT_NEAR((*through_bcf - v.Pixel(p_cam)).norm(), 0, 1e-6);
      }
      // Behind the camera: no pixel.
      EXPECT_FALSE(
          ProjectThroughBcf(bcf, v.width, v.height,
                            ifc_from_cad * (cam_from_cad.inverse() * Eigen::Vector3d(0, 0, -3)))
              .has_value());
    }
}

TEST(SnapshotCamera, PhotoPixelsMapThroughTheUndistortion) {
  const Camera c = DroneCamera();
  const SnapshotView v = *PlanSnapshot(c, {1500, BcfVersion::k2_1});
  const Eigen::Vector3d p_cam(1.5, -0.7, 9);
  const Eigen::Vector2d photo = *c.Project(p_cam);
  EXPECT_NEAR((SnapshotPixelOfPhotoPixel(c, v, photo) - v.Pixel(p_cam)).norm(), 0, 1e-6);
}

TEST(SnapshotCamera, BadInputsGetMessages) {
  Camera bad = DroneCamera();
  bad.fx = 0;
  EXPECT_FALSE(PlanSnapshot(bad, {}).ok());
  EXPECT_FALSE(PlanSnapshot(DroneCamera(), {4, BcfVersion::k2_1}).ok());
}

}  // namespace
}  // namespace plumbline

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/cad/ifc_text.hpp"

namespace plumbline {
namespace {

// The BCF test-case model (shared/data/README.md): a camera written for its one IfcWindow looks at
// that window, in the file's own coordinates (millimetres in the file, metres in BCF).
TEST(SnapshotCamera, ACameraWrittenForArchitecturalLooksAtItsWindow) {
  const char* path = PLUMBLINE_SHARED_DIR "/data/bcf/examples/Architectural.ifc";
  const Result<CadModel> model = LoadCadModel(path);
  ASSERT_TRUE(model.ok()) << model.error().message;
  const auto index = model->FindElement("3fk360iVDEdvsphxoNSy5M");
  ASSERT_TRUE(index.has_value());
  const CadElement& window = model->elements[*index];
  EXPECT_EQ(window.type, "IfcWindow");
  const Eigen::Matrix3d ifc_from_cad = IfcFromCad(*model);
  Eigen::AlignedBox3d box, all;
  for (const Eigen::Vector3d& v : window.vertices) box.extend(ifc_from_cad * v);
  for (const CadElement& e : model->elements)
    for (const Eigen::Vector3d& v : e.vertices) all.extend(ifc_from_cad * v);
  const BcfPerspectiveCamera camera = BcfCameraLookingAt(box, all.center(), 50, 4.0 / 3);
  const int width = 1000, height = 750;
  // Every vertex of the window lands in the image, around its centre ...
  Eigen::AlignedBox2d seen;
  for (const Eigen::Vector3d& v : window.vertices) {
    const auto p = ProjectThroughBcf(camera, width, height, ifc_from_cad * v);
    ASSERT_TRUE(p.has_value());
    seen.extend(*p);
  }
  EXPECT_GE(seen.min().minCoeff(), 0);
  EXPECT_LE(seen.max().x(), width - 1);
  EXPECT_LE(seen.max().y(), height - 1);
  EXPECT_NEAR(seen.center().x(), (width - 1) / 2.0, 0.1 * width);
  EXPECT_NEAR(seen.center().y(), (height - 1) / 2.0, 0.1 * height);
  EXPECT_GT(seen.sizes().y(), 0.3 * height);  // it fills the view, not a speck
  // ... and so does the window's placement as the IFC text gives it (metres), independently of
  // assimp: the camera is in the file's own frame.
  const Result<IfcTextFacts> facts = ReadIfcText(path);
  ASSERT_TRUE(facts.ok()) << facts.error().message;
  const Eigen::Vector3d origin =
      facts->products.at("3fk360iVDEdvsphxoNSy5M").world_from_product.translation();
  // The origin lies 0.12 m from the window's geometry (the authoring tool's insertion point, off
  // the frame); a frame mistaken by assimp's Y-up rotation would put it metres away.
  EXPECT_LT(box.exteriorDistance(origin), 0.2) << origin.transpose();
  const auto p = ProjectThroughBcf(camera, width, height, origin);
  ASSERT_TRUE(p.has_value());
  EXPECT_TRUE(p->x() >= 0 && p->x() < width && p->y() >= 0 && p->y() < height) << p->transpose();
}

}  // namespace
}  // namespace plumbline

#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "plumbline/report/findings.hpp"

namespace plumbline {
namespace {

// The IfcGuid of each topic is the IFC file's IfcWindow GlobalId, exactly: topics for every window
// of the duplex and of Architectural.ifc, written to a .bcfzip and read back, select the GlobalIds
// that the file's own IFCWINDOW lines carry (read here with a regular expression, not assimp).
void ExpectTopicsSelectTheFilesWindowIds(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  const std::string s = text.str();
  std::set<std::string> in_file;
  const std::regex window(R"(IFCWINDOW\('([0-9A-Za-z_$]{22})')");
  for (auto it = std::sregex_iterator(s.begin(), s.end(), window); it != std::sregex_iterator();
       ++it)
    in_file.insert((*it)[1]);
  ASSERT_FALSE(in_file.empty());
  const Result<CadModel> model = LoadCadModel(path);
  ASSERT_TRUE(model.ok()) << model.error().message;
  BcfArchive archive{BcfVersion::k2_1, {}};
  FindingsOptions o;
  o.creation_date = "2026-12-22T10:00:00Z";
  for (std::size_t e = 0; e < model->elements.size(); ++e)
    if (model->elements[e].type == "IfcWindow")
      archive.topics.push_back(ElementTopic(*model, e, "", "test", o));
  const std::filesystem::path zip = std::filesystem::temp_directory_path() / "plumbline_ids.bcfzip";
  ASSERT_TRUE(WriteBcfZip(archive, zip).ok());
  const Result<BcfArchive> back = ReadBcf(zip);
  ASSERT_TRUE(back.ok()) << back.error().message;
  std::set<std::string> selected;
  for (const BcfTopic& t : back->topics) selected.insert(t.viewpoints.at(0).selection.at(0));
  EXPECT_EQ(selected, in_file) << path;
}

TEST(ElementTopics, SelectTheIfcFilesWindowGlobalIds) {
  ExpectTopicsSelectTheFilesWindowIds(PLUMBLINE_SHARED_DIR "/data/ifc/duplex.ifc");
  ExpectTopicsSelectTheFilesWindowIds(PLUMBLINE_SHARED_DIR "/data/bcf/examples/Architectural.ifc");
}

}  // namespace
}  // namespace plumbline
