// Bad input gives an error a user can act on, never a crash or an empty model.
#include <gtest/gtest.h>

#include <filesystem>

#include "../common/registered_site.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline {
namespace {

TEST(TextureInput, ProjectWithoutPlanesSaysRunPlanes) {
  auto site = testing::RegisterSite(TINY_SITE, /*fit_planes=*/false);
  ASSERT_TRUE(site->db->project().planes.empty());
  TextureReport report;
  auto model = TextureRegion(*site->db, {}, &report);
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.error().message.find("plumbline planes"), std::string::npos)
      << model.error().message;
  EXPECT_FALSE(report.success);
  EXPECT_EQ(report.message, model.error().message);
}

TEST(TextureInput, RegionNamingNoElementIsNamed) {
  auto site = testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
  TextureOptions options;
  options.texel_size_m = 0.05;
  options.region.elements = {"IfcWallStandardCase", "NoSuchElement_42"};
  auto model = TextureRegion(*site->db, options);
  ASSERT_FALSE(model.ok());
  EXPECT_NE(model.error().message.find("'NoSuchElement_42' names no element"), std::string::npos)
      << model.error().message;
}

TEST(TextureInput, RegionOfOneWindowTexturesOnlyItsPlane) {
  auto site = testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
  const std::string window = site->site.windows.front().element;
  RegionOptions region;
  region.elements = {window};
  auto planes = FindTexturePlanes(*site->db, region);
  ASSERT_TRUE(planes.ok()) << planes.error().message;
  ASSERT_EQ(planes->size(), 1u);
  // Bounded by the window's own faces: about the design window (1.83 m square) plus nothing else.
  EXPECT_LT(planes->front().width_m, 2.2);
  EXPECT_LT(planes->front().height_m, 2.2);
  const auto index = site->db->cad().FindElement(window);
  ASSERT_TRUE(index.has_value());
  EXPECT_EQ(planes->front().elements, std::vector<int>{static_cast<int>(*index)});
}

TEST(TextureInput, UnregisteredProjectIsRefusedOnOpen) {
  auto site = LoadSite(TINY_SITE);
  ASSERT_TRUE(site.ok());
  auto map = ReadColmapText(site->map_colmap);
  ASSERT_TRUE(map.ok());
  ProjectData project;
  project.map = *map;
  project.site_dir = site->dir.string();
  project.cad_model = site->cad_model.string();
  project.images_dir = site->images_dir.string();
  const auto file = std::filesystem::temp_directory_path() /
                    ("plumbline-unregistered-" + std::to_string(::getpid()) + ".plumbline");
  ASSERT_TRUE(SaveProject(project, file).ok());
  auto db = SpatialDatabase::Open(file);
  ASSERT_FALSE(db.ok());
  EXPECT_NE(db.error().message.find("not registered"), std::string::npos) << db.error().message;
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace plumbline
