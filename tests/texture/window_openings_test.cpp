// Window openings found in a drawn wall texture (window_openings.cpp): the frame's outer edges as
// built, the CAD's section, and the windows that must stay closed with a reason.
#include "../../src/texture/window_openings.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include "plumbline/synth/building.hpp"

namespace plumbline::texture_detail {
namespace {

using synth_detail::AddQuad;

// A 4 x 3 m wall at z = 0 facing +z; plane frame x = CAD x, y = 3 - CAD y, z = -CAD z.
TexturePlane Wall() {
  TexturePlane wall;
  wall.plane = 0;
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  wall.cad_from_plane = Rigid3d(Eigen::Quaterniond(R), Eigen::Vector3d(0, 3, 0));
  wall.outward_normal = Eigen::Vector3d::UnitZ();
  wall.width_m = 4;
  wall.height_m = 3;
  return wall;
}

// CAD point of plane point (x, y) at depth d behind the wall face.
Eigen::Vector3d P(double x, double y, double d) { return {x, 3 - y, -d}; }

// A window whose frame outline is [x0, x1] x [y0, y1] (plane frame), frame `fw` wide, with its
// glass `glass_depth` behind the face (no glass when glass_depth <= 0).
CadElement Window(const std::string& name, double x0, double y0, double x1, double y1, double fw,
                  double glass_depth) {
  CadElement e;
  e.name = name;
  // The frame's front, facing out (+z): counter-clockwise seen from +z.
  AddQuad(e, P(x0, y1, 0), P(x1, y1, 0), P(x1, y0, 0), P(x0, y0, 0), SynthMaterial::kFrame);
  if (glass_depth > 0)
    AddQuad(e, P(x0 + fw, y1 - fw, glass_depth), P(x1 - fw, y1 - fw, glass_depth),
            P(x1 - fw, y0 + fw, glass_depth), P(x0 + fw, y0 + fw, glass_depth),
            SynthMaterial::kGlass);
  synth_detail::Finish(e);
  e.type = "IfcWindow";  // Finish takes the type from an IFC-style name; these are plain
  return e;
}

// Texture of the wall at 1 cm texels: brick grey 90, the as-built frame [outline] less [outline
// inset by fw] bright 220, glass 50; each texel the area-weighted mean (sub-texel edges).
void DrawWindow(cv::Mat& grey, const Eigen::AlignedBox2d& outline, double fw, double texel) {
  const Eigen::AlignedBox2d glass(outline.min() + Eigen::Vector2d::Constant(fw),
                                  outline.max() - Eigen::Vector2d::Constant(fw));
  auto overlap = [&](const Eigen::AlignedBox2d& b, int i, int j) {
    const Eigen::AlignedBox2d t(Eigen::Vector2d(i * texel, j * texel),
                                Eigen::Vector2d((i + 1) * texel, (j + 1) * texel));
    const Eigen::AlignedBox2d c = b.intersection(t);
    return c.isEmpty() ? 0.0 : c.volume() / (texel * texel);
  };
  for (int j = 0; j < grey.rows; ++j)
    for (int i = 0; i < grey.cols; ++i) {
      const double in_outline = overlap(outline, i, j), in_glass = overlap(glass, i, j);
      if (in_outline <= 0) continue;
      const double v = (1 - in_outline) * grey.at<std::uint8_t>(j, i) +
                       (in_outline - in_glass) * 220 + in_glass * 50;
      grey.at<std::uint8_t>(j, i) = cv::saturate_cast<std::uint8_t>(v);
    }
}

TEST(WindowOpenings, FindsTheFrameAsBuiltAndLeavesTheOthersClosedWithAReason) {
  CadModel cad;
  // 0: designed [1.0, 2.0] x [0.5, 2.0], built 9 cm wider on each side and 3 cm lower (sub-texel).
  cad.elements.push_back(Window("built_wider", 1.0, 0.5, 2.0, 2.0, 0.07, 0.12));
  // 1: a sash solid as large as the frame (duplex.ifc as assimp reads it): its "glass" face
  // covers the outline.
  cad.elements.push_back(Window("sash_solid", 2.6, 0.5, 3.6, 2.0, 0.0, 0.06));
  // 2: no glass face at all.
  cad.elements.push_back(Window("no_glass", 0.2, 2.3, 0.7, 2.8, 0.07, 0));
  // 3: glass, but the texture there is blank wall: no frame to find.
  cad.elements.push_back(Window("not_in_texture", 2.6, 2.2, 3.6, 2.9, 0.07, 0.12));
  // 4: not a window.
  cad.elements.push_back(Window("a_door", 0.1, 0.1, 0.5, 0.4, 0.07, 0.12));
  cad.elements.back().type = "IfcDoor";
  TexturePlane wall = Wall();
  wall.elements = {0, 1, 2, 3, 4};

  TextureOptions options;  // 1 cm texels, search 20 cm
  cv::Mat grey(300, 400, CV_8U, cv::Scalar(90));
  const Eigen::AlignedBox2d built(Eigen::Vector2d(0.913, 0.534), Eigen::Vector2d(2.087, 2.0262));
  DrawWindow(grey, built, 0.07, options.texel_size_m);
  cv::Mat bgr;
  cv::cvtColor(grey, bgr, cv::COLOR_GRAY2BGR);
  const cv::Mat mask(grey.size(), CV_8U, cv::Scalar(255));

  int considered = 0;
  std::vector<std::string> messages;
  const auto openings = FindWindowOpenings(cad, wall, bgr, mask, options, &considered, &messages);
  EXPECT_EQ(considered, 4);  // the door is not a window
  ASSERT_EQ(openings.size(), 1u);
  const WindowOpening& o = openings[0];
  EXPECT_EQ(o.element, 0);
  // The outline as built within 2 mm (a fifth of a texel), not the design's 9 cm inside it.
  for (int a = 0; a < 2; ++a) {
    EXPECT_NEAR(o.outline.min()[a], built.min()[a], 0.002) << "axis " << a;
    EXPECT_NEAR(o.outline.max()[a], built.max()[a], 0.002) << "axis " << a;
    EXPECT_NEAR(o.hole.min()[a], built.min()[a] + 0.07, 0.002) << "axis " << a;
    EXPECT_NEAR(o.hole.max()[a], built.max()[a] - 0.07, 0.002) << "axis " << a;
  }
  EXPECT_NEAR(o.depth_m, 0.12, 1e-9);

  ASSERT_EQ(messages.size(), 3u);
  EXPECT_NE(messages[0].find("sash_solid: its glass face covers the whole frame"),
            std::string::npos)
      << messages[0];
  EXPECT_NE(messages[1].find("no_glass: the CAD has no glass face"), std::string::npos)
      << messages[1];
  EXPECT_NE(messages[2].find("not_in_texture: frame not found"), std::string::npos) << messages[2];
  EXPECT_LT(messages[2].size(), 200u) << messages[2];

  // Untextured there: the message says so instead of printing the search's sentinel.
  const cv::Mat none(grey.size(), CV_8U, cv::Scalar(0));
  considered = 0;
  messages.clear();
  EXPECT_TRUE(FindWindowOpenings(cad, wall, bgr, none, options, &considered, &messages).empty());
  ASSERT_FALSE(messages.empty());
  const std::string& last = messages.back();
  EXPECT_NE(last.find("none (untextured)"), std::string::npos) << last;
  EXPECT_LT(last.size(), 200u) << last;
}

TEST(WindowOpenings, RaysMustEnterThroughTheOpening) {
  // The opening [1, 2] x [0.5, 2.0] of the wall (plane frame), a reveal point on its left side
  // 6 cm deep: seen from in front and to the right (the ray enters inside the opening), not from
  // the left (it would cross the frame and the wall), not from behind the wall, and a point in
  // front of the wall is not inside the opening at all.
  const TexturePlane wall = Wall();
  const TexturePlane::SeenThrough through{
      wall.cad_from_plane,
      Eigen::AlignedBox2d(Eigen::Vector2d(1.0, 0.5), Eigen::Vector2d(2.0, 2.0))};
  const Rigid3d host_from_cad = wall.cad_from_plane.inverse();
  const Eigen::Vector3d reveal = P(1.0, 1.25, 0.06);
  const auto from_right =
      EntryThroughOpening(through, host_from_cad, P(3.0, 1.25, -4.0), reveal, 0);
  ASSERT_TRUE(from_right.has_value());
  // The ray from x = 3 at 4 m out to x = 1 at 6 cm deep crosses the face at x = 1 + 2 * 0.06
  // / 4.06.
  EXPECT_NEAR(from_right->x(), 1.0 + 2.0 * 0.06 / 4.06, 1e-12);
  EXPECT_NEAR(from_right->y(), 1.25, 1e-12);
  EXPECT_FALSE(
      EntryThroughOpening(through, host_from_cad, P(-1.0, 1.25, -4.0), reveal, 0).has_value());
  EXPECT_FALSE(
      EntryThroughOpening(through, host_from_cad, P(1.5, 1.25, 4.0), reveal, 0).has_value());
  EXPECT_FALSE(
      EntryThroughOpening(through, host_from_cad, P(3.0, 1.25, -4.0), P(1.5, 1.25, -0.01), 0)
          .has_value());
  // Straight on, just outside the opening: only with slack.
  const Eigen::Vector3d outside = P(0.997, 1.25, 0.06);
  EXPECT_FALSE(
      EntryThroughOpening(through, host_from_cad, P(0.997, 1.25, -4.0), outside, 0).has_value());
  EXPECT_TRUE(EntryThroughOpening(through, host_from_cad, P(0.997, 1.25, -4.0), outside, 0.005)
                  .has_value());
}

}  // namespace
}  // namespace plumbline::texture_detail
