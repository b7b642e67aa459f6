// The tile cull of the ortho label pass (src/texture/view_cull.hpp) never refuses a view that sees
// a point of the tile: random tiles and poses around a distorted drone camera, every point of the
// tile that projects inside the image and faces the camera checked against MaySee and ScoreBound.
#include "../../src/texture/view_cull.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>

#include <Eigen/Geometry>

namespace plumbline::texture_detail {
namespace {

Camera DroneCamera() {
  Camera c;
  c.width = 1920;
  c.height = 1080;
  c.fx = c.fy = 1400;
  c.cx = 960;
  c.cy = 540;
  c.k1 = -0.12;
  c.k2 = 0.05;
  c.p1 = 0.001;
  c.p2 = -0.0008;
  return c;
}

TEST(ViewCull, BoundsHoldEveryPixelOfTheImage) {
  const Camera camera = DroneCamera();
  const NormalizedBounds b = NormalizedBoundsOf(camera, 1.0);
  for (double u = -0.5; u <= camera.width - 0.5; u += 7.3)
    for (double v = -0.5; v <= camera.height - 0.5; v += 7.3) {
      const Eigen::Vector2d xy = camera.NormalizedFromPixel(Eigen::Vector2d(u, v));
      ASSERT_GE(xy.x(), b.x_min);
      ASSERT_LE(xy.x(), b.x_max);
      ASSERT_GE(xy.y(), b.y_min);
      ASSERT_LE(xy.y(), b.y_max);
    }
  // A negative margin grows them: the band outside the image counts too.
  const NormalizedBounds wide = NormalizedBoundsOf(camera, -50);
  EXPECT_LT(wide.x_min, b.x_min);
  EXPECT_GT(wide.y_max, b.y_max);
}

TEST(ViewCull, NeverRefusesAViewThatSeesAPointOfTheTile) {
  const Camera camera = DroneCamera();
  const ImageProjector projector(camera);
  const NormalizedBounds bounds = NormalizedBoundsOf(camera, 1.0);
  const double focal = 1400, cos_min = std::cos(80 * M_PI / 180);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1, 1);
  int seen_tiles = 0, refused = 0, culled = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    // A 0.16 m tile on the wall z = 0 (outward +z), somewhere on a 20 x 10 m facade; a camera
    // 2-15 m out, looking roughly at the wall.
    const Eigen::Vector3d origin(10 * unit(rng), 5 * unit(rng), 0);
    const Eigen::Vector3d right = Eigen::Vector3d::UnitX(), down = -Eigen::Vector3d::UnitY();
    const Eigen::Vector3d outward = Eigen::Vector3d::UnitZ();
    const Eigen::Vector3d centre(10 * unit(rng), 5 * unit(rng), 8.5 + 6.5 * unit(rng));
    const Eigen::Vector3d look = (Eigen::Vector3d(10 * unit(rng), 5 * unit(rng), 0) - centre);
    // cam_from_cad: the camera's z axis along look.
    const Eigen::Vector3d z = look.normalized();
    const Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitY()).normalized();
    const Eigen::Vector3d y = z.cross(x);
    Eigen::Matrix3d R;
    R.row(0) = x.transpose();
    R.row(1) = y.transpose();
    R.row(2) = z.transpose();
    const KeyframeView view(R, -R * centre, centre, camera, &projector);
    const double reach = trial % 2 ? 0.61 : 0.0;  // with the proud faces' reach, or without
    std::array<Eigen::Vector3d, 8> corners;
    int n = 0;
    for (double a : {0.0, 0.16})
      for (double c : {0.0, 0.16}) {
        corners[n++] = origin + a * right + c * down;
        if (reach > 0) corners[n++] = origin + a * right + c * down + reach * outward;
      }
    const std::span<const Eigen::Vector3d> hull(corners.data(), n);
    const bool may = MaySee(view, bounds, hull, outward, cos_min);
    const double bound = ScoreBound(view, hull, outward, focal);
    culled += !may;
    bool any = false;
    for (double a = 0; a <= 0.16; a += 0.02)
      for (double c = 0; c <= 0.16; c += 0.02)
        for (double w = 0; w <= reach; w += reach > 0 ? reach / 4 : 1) {
          const Eigen::Vector3d p = origin + a * right + c * down + w * outward;
          const Eigen::Vector3d to_camera = centre - p;
          const double cos_angle = to_camera.dot(outward) / to_camera.norm();
          if (cos_angle < cos_min || !ProjectIntoView(view, p, {.margin_px = 1}).visible())
            continue;
          any = true;
          const double score = focal * cos_angle * cos_angle / to_camera.norm();
          ASSERT_LE(score, bound) << "trial " << trial;
        }
    seen_tiles += any;
    refused += any && !may;
  }
  EXPECT_EQ(refused, 0);
  // The test means something: tiles seen and tiles culled both occur.
  EXPECT_GT(seen_tiles, 500);
  EXPECT_GT(culled, 300);
}

}  // namespace
}  // namespace plumbline::texture_detail
