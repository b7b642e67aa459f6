// One plane failing does not fail the texture (issue 15 item 7): the tiny site's images copied into
// a temporary folder and one keyframe's image cut to half its bytes (a copy that stopped half-way);
// the planes that need it
// are refused with the file named, every other plane comes out as it does from the intact images.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>

#include <unistd.h>

#include "../common/damaged_images.hpp"
#include "../common/registered_site.hpp"
#include "plumbline/texture/texture.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

// The tiny site registered with planes, once for every test here.
testing::RegisteredSite& Tiny() {
  static std::unique_ptr<testing::RegisteredSite> site =
      testing::RegisterSite(TINY_SITE, /*fit_planes=*/true);
  return *site;
}

TextureOptions Options(bool align, bool windows) {
  TextureOptions o;
  o.texel_size_m = 0.02;
  o.align_views = align;
  o.window_openings = windows;
  return o;
}

std::map<std::string, PlaneTextureReport> ByName(const TextureReport& r) {
  std::map<std::string, PlaneTextureReport> out;
  for (const auto& p : r.planes) out[p.name] = p;
  return out;
}

// Keyframe 12 of the tiny site (measured): ortho takes texels from it on the wall (plane_0) and two
// CAD face charts (3 of the 20 charts); the paper method stitches it for the wall, not for the
// other plane. The wall's windows are then not searched (none opened).
constexpr std::size_t kDamaged = 12;
constexpr int kRefusedPlanes = 3, kOpenedWithDamage = 0, kPaperRefusedPlanes = 1;

TEST(TextureIsolation, APlaneWhoseImageIsUnreadableIsRefusedAndTheOthersAreAsBefore) {
  const TextureOptions options = Options(/*align=*/false, /*windows=*/false);
  TextureReport intact, damaged;
  ASSERT_TRUE(TextureRegion(*Tiny().db, options, &intact).ok()) << intact.message;
  const auto copy = test::WithDamagedImage(*Tiny().db, kDamaged);
  auto model = TextureRegion(*copy->db, options, &damaged);
  ASSERT_TRUE(model.ok()) << model.error().message;
  EXPECT_TRUE(damaged.success);
  ASSERT_EQ(damaged.planes.size(), intact.planes.size());
  const auto before = ByName(intact);
  int refused = 0;
  for (const PlaneTextureReport& p : damaged.planes) {
    const PlaneTextureReport& b = before.at(p.name);
    if (!p.ok) {
      ++refused;
      EXPECT_EQ(p.message, p.name + " refused: " + copy->damaged.string() +
                               ": truncated JPEG (no end-of-image marker)");
      EXPECT_EQ(p.textured_texels, 0);
      EXPECT_EQ(p.texels, b.texels);
      continue;
    }
    // Not needing the damaged image, the plane is textured exactly as from the intact images.
    EXPECT_EQ(p.textured_texels, b.textured_texels) << p.name;
    EXPECT_EQ(p.seen_texels, b.seen_texels) << p.name;
    EXPECT_EQ(p.views_used, b.views_used) << p.name;
  }
  EXPECT_EQ(refused, kRefusedPlanes);
  EXPECT_EQ(damaged.message, std::to_string(intact.planes.size()) + " planes textured (ortho), " +
                                 std::to_string(kRefusedPlanes) + " without texture");
  // The refused planes' texels count as seen and untextured.
  EXPECT_LT(damaged.Coverage(), intact.Coverage());
}

TEST(TextureIsolation, WithViewAlignmentAndWindowOpeningsTheRunGoesOn) {
  // The defaults: the alignment leaves the damaged keyframe's pairs out and says so; the refused
  // wall's windows are not searched; the other planes differ from the intact run only by the
  // alignment's corrections, which no longer see that keyframe.
  TextureOptions options = Options(/*align=*/true, /*windows=*/true);
  TextureReport intact, damaged;
  ASSERT_TRUE(TextureRegion(*Tiny().db, options, &intact).ok()) << intact.message;
  const auto copy = test::WithDamagedImage(*Tiny().db, kDamaged);
  ASSERT_TRUE(TextureRegion(*copy->db, options, &damaged).ok()) << damaged.message;
  ASSERT_EQ(damaged.alignment.unreadable_images.size(), 1u);
  EXPECT_EQ(damaged.alignment.unreadable_images[0],
            copy->damaged.string() + ": truncated JPEG (no end-of-image marker)");
  const auto before = ByName(intact);
  int refused = 0;
  for (const PlaneTextureReport& p : damaged.planes) {
    if (!p.ok) {
      ++refused;
      EXPECT_NE(p.message.find(copy->damaged.string()), std::string::npos) << p.message;
      continue;
    }
    const PlaneTextureReport& b = before.at(p.name);
    EXPECT_NEAR(p.textured_texels, b.textured_texels, 0.02 * b.textured_texels) << p.name;
  }
  EXPECT_EQ(refused, kRefusedPlanes);
  EXPECT_EQ(damaged.windows_opened, kOpenedWithDamage);
}

TEST(TextureIsolation, NoReadableImageFailsTheTexture) {
  ProjectData p = Tiny().db->project();
  p.images_dir = (fs::temp_directory_path() / "plumbline-no-such-images").string();
  auto db = SpatialDatabase::FromData(std::move(p), Tiny().db->cad());
  ASSERT_TRUE(db.ok()) << db.error().message;
  TextureReport report;
  auto model = TextureRegion(**db, Options(/*align=*/true, /*windows=*/true), &report);
  ASSERT_FALSE(model.ok());
  EXPECT_EQ(model.error().message.rfind("no plane could be textured (", 0), 0u)
      << model.error().message;
  EXPECT_NE(model.error().message.find("plumbline-no-such-images/kf_"), std::string::npos)
      << model.error().message;
  EXPECT_NE(model.error().message.find(": file not found"), std::string::npos)
      << model.error().message;
  EXPECT_FALSE(report.success);
}

TEST(TextureIsolation, PaperMethodRefusesThePlaneAndStitchesTheOthers) {
  TextureOptions options = Options(false, false);
  options.method = TextureMethod::kPaper;
  TextureReport intact, damaged;
  ASSERT_TRUE(TextureRegion(*Tiny().db, options, &intact).ok()) << intact.message;
  const auto copy = test::WithDamagedImage(*Tiny().db, kDamaged);
  ASSERT_TRUE(TextureRegion(*copy->db, options, &damaged).ok()) << damaged.message;
  const auto before = ByName(intact);
  int refused = 0;
  for (const PlaneTextureReport& p : damaged.planes) {
    const PlaneTextureReport& b = before.at(p.name);
    if (p.message.find(" refused: ") != std::string::npos) {
      ++refused;
      EXPECT_EQ(p.message, p.name + " refused: " + copy->damaged.string() +
                               ": truncated JPEG (no end-of-image marker)");
      continue;
    }
    // cv::Stitcher is not deterministic from run to run (its threads): on the intact images two
    // runs gave plane_0 53090 and 55594 texels.
    EXPECT_EQ(p.ok, b.ok) << p.name;
    EXPECT_NEAR(p.textured_texels, b.textured_texels, 0.1 * b.textured_texels) << p.name;
  }
  EXPECT_EQ(refused, kPaperRefusedPlanes);
}

}  // namespace
}  // namespace plumbline
