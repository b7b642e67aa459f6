// Checks of a registration against its own clicks (click_checks.hpp).
#include "plumbline/registration/click_checks.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace plumbline {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

double Cross(const Vector2d& u, const Vector2d& v) {
  return std::abs(u.x() * v.y() - u.y() * v.x());
}
double Cross(const Vector3d& u, const Vector3d& v) { return u.cross(v).norm(); }

template <class V>
double Extent(const std::array<V, 4>& p) {
  double extent = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) extent = std::max(extent, (p[i] - p[j]).norm());
  return extent;
}

template <class V>
double Spread(const std::array<V, 4>& p) {
  const double extent = Extent(p);
  double area = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      for (int k = j + 1; k < 4; ++k) area = std::max(area, Cross(V(p[j] - p[i]), V(p[k] - p[i])));
  return extent > 0 ? area / (extent * extent) : 0;
}

std::string Fixed(double value, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, value);
  return buf;
}

// "click 2 (pixel ...) and click 4 (pixel ...) lie within D of the line through clicks 1 and 3":
// the two points nearest the line through the farthest-apart pair.
template <class V>
std::string NearLine(const std::array<V, 4>& p, const std::string& what,
                     const std::array<Vector2d, 4>* pixels, const std::string& unit, int decimals) {
  int a = 0, b = 1;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j)
      if ((p[i] - p[j]).norm() > (p[a] - p[b]).norm()) a = i, b = j;
  const V dir = (p[b] - p[a]).normalized();
  std::string names;
  double worst = 0;
  for (int i = 0; i < 4; ++i) {
    if (i == a || i == b) continue;
    const V off = (p[i] - p[a]) - (p[i] - p[a]).dot(dir) * dir;
    worst = std::max(worst, off.norm());
    names += names.empty() ? "" : " and ";
    names += pixels ? ClickName(i, (*pixels)[i]) : what + " " + std::to_string(i + 1);
  }
  return names + " lie within " + Fixed(worst, decimals) + " " + unit + " of the line through " +
         what + "s " + std::to_string(a + 1) + " and " + std::to_string(b + 1);
}

// The click whose CAD corner the pose reprojects farthest from it, and how far (infinity when
// behind the camera).
int WorstReprojected(const std::array<Vector3d, 4>& cad_points,
                     const std::array<Vector2d, 4>& pixels, const Camera& camera,
                     const Rigid3d& cam0_from_cad, double* worst_px) {
  int worst = 0;
  *worst_px = -1;
  for (int i = 0; i < 4; ++i) {
    const auto px = camera.Project(cam0_from_cad * cad_points[i]);
    const double e = px ? (*px - pixels[i]).norm() : INFINITY;
    if (e > *worst_px) worst = i, *worst_px = e;
  }
  return worst;
}

std::string Lands(double px) {
  return std::isfinite(px) ? "its CAD corner lands " + Fixed(px, 0) + " px from it"
                           : "its CAD corner lands behind the camera";
}

}  // namespace

double QuadSpread(const std::array<Vector2d, 4>& p) { return Spread(p); }
double QuadSpread(const std::array<Vector3d, 4>& p) { return Spread(p); }

std::string ClickName(int index, const Vector2d& pixel) {
  return "click " + std::to_string(index + 1) + " (pixel " + Fixed(pixel.x(), 0) + ", " +
         Fixed(pixel.y(), 0) + ")";
}

std::string CheckClickSpread(const std::array<Vector2d, 4>& pixels, double min_spread) {
  const double spread = Spread(pixels);
  if (spread >= min_spread) return "";
  return NearLine(pixels, "click", &pixels, "px", 1) +
         ": the four clicks are nearly collinear (the quadrilateral's width is " +
         Fixed(100 * spread, 2) + " % of its extent, at least " + Fixed(100 * min_spread, 2) +
         " % needed); click four corners of one window";
}

std::string CheckCadSpread(const std::array<Vector3d, 4>& cad_points, double min_spread) {
  const double spread = Spread(cad_points);
  if (spread >= min_spread) return "";
  return NearLine(cad_points, "CAD point", nullptr, "m", 3) +
         ": the four CAD points are nearly collinear (width " + Fixed(100 * spread, 2) +
         " % of their extent, at least " + Fixed(100 * min_spread, 2) +
         " % needed); pick four corners of one face";
}

std::string CheckCornerOffsets(const std::array<Vector3d, 4>& triangulated_in_map,
                               const std::array<Vector3d, 4>& cad_points,
                               const std::array<Vector2d, 4>& pixels, const Sim3d& cad_from_map,
                               double max_offset_rel) {
  const double size = Extent(cad_points);
  int worst = 0;
  std::array<double, 4> offset{};
  for (int i = 0; i < 4; ++i) {
    offset[i] = (cad_from_map * triangulated_in_map[i] - cad_points[i]).norm();
    if (offset[i] > offset[worst]) worst = i;
  }
  if (offset[worst] <= max_offset_rel * size) return "";
  return ClickName(worst, pixels[worst]) +
         ": after the alignment the corner triangulated from it lies " + Fixed(offset[worst], 2) +
         " m from its CAD corner (at most " + Fixed(max_offset_rel * size, 2) + " m, " +
         Fixed(100 * max_offset_rel, 0) +
         " % of the clicked quadrilateral); is it on the same window as the others, and does "
         "the keyframe show that window?";
}

double FractionNearModel(const std::vector<Vector3d>& points_in_map, const Sim3d& cad_from_map,
                         const RayCaster& scene, double distance_m, int max_points) {
  if (points_in_map.empty() || max_points < 1) return 0;
  const std::size_t stride = (points_in_map.size() + max_points - 1) / max_points;
  int tried = 0, near = 0;
  for (std::size_t i = 0; i < points_in_map.size(); i += stride) {
    ++tried;
    near += scene.Closest(cad_from_map * points_in_map[i], distance_m).has_value();
  }
  return static_cast<double>(near) / tried;
}

std::string CheckMapOnModel(double fraction, double min_fraction, double distance_m,
                            const std::array<Vector3d, 4>& cad_points,
                            const std::array<Vector2d, 4>& pixels, const Camera& camera,
                            const Rigid3d& cam0_from_cad) {
  if (fraction >= min_fraction) return "";
  double worst_px = 0;
  const int worst = WorstReprojected(cad_points, pixels, camera, cam0_from_cad, &worst_px);
  return ClickName(worst, pixels[worst]) + ": after the alignment " + Lands(worst_px) +
         ", and only " + Fixed(100 * fraction, 1) + " % of the map points lie within " +
         Fixed(distance_m, 2) + " m of the model (at least " + Fixed(100 * min_fraction, 0) +
         " % expected); check that the CAD corners are clicked in the same order as the pixels and "
         "that the keyframe shows the clicked window";
}

std::string CheckCornersSeen(const std::array<Vector3d, 4>& cad_points,
                             const std::array<Vector2d, 4>& pixels,
                             const Vector3d& camera_centre_in_cad, const RayCaster& scene,
                             int max_occluded, double margin_m) {
  int hidden = 0, first = -1;
  for (int i = 0; i < 4; ++i) {
    const Vector3d d = cad_points[i] - camera_centre_in_cad;
    if (d.norm() <= margin_m) continue;
    if (scene.Occluded(camera_centre_in_cad, d.normalized(), 0, d.norm() - margin_m)) {
      ++hidden;
      if (first < 0) first = i;
    }
  }
  if (hidden <= max_occluded) return "";
  const std::string others =
      hidden > 1 ? " and " + std::to_string(hidden - 1) + " other click" + (hidden > 2 ? "s" : "")
                 : "";
  return ClickName(first, pixels[first]) + others + ": after the alignment keyframe 0 would see " +
         (hidden > 1 ? "their CAD corners" : "its CAD corner") +
         " through the model, from behind the clicked face (at most " +
         std::to_string(max_occluded) +
         " may be hidden); the CAD corners look clicked in the mirrored order of the pixels: "
         "check the click order";
}

double ImageUpAngleDeg(const Rigid3d& cam0_from_cad, const Vector3d& up_axis_in_cad) {
  const Vector3d image_up_in_cad = cam0_from_cad.rotation.conjugate() * Vector3d(0, -1, 0);
  const double c = image_up_in_cad.dot(up_axis_in_cad.normalized());
  return std::acos(std::clamp(c, -1.0, 1.0)) * 180.0 / M_PI;
}

std::string CheckUpright(const Rigid3d& cam0_from_cad, const Vector3d& up_axis_in_cad,
                         double max_angle_deg, const std::array<Vector3d, 4>& cad_points,
                         const std::array<Vector2d, 4>& pixels, const Camera& camera) {
  const double angle = ImageUpAngleDeg(cam0_from_cad, up_axis_in_cad);
  if (angle <= max_angle_deg) return "";
  double worst_px = 0;
  const int worst = WorstReprojected(cad_points, pixels, camera, cam0_from_cad, &worst_px);
  return ClickName(worst, pixels[worst]) + ": after the alignment " + Lands(worst_px) +
         ", and keyframe 0 is " + (angle > 135 ? "upside down" : "on its side") +
         " (its image's up is " + Fixed(angle, 0) + " degrees from the model's up, at most " +
         Fixed(max_angle_deg, 0) +
         "); the CAD corners look rotated against the pixels: click them in the same order (a "
         "photo really taken sideways needs max_image_up_angle_deg above 90)";
}

}  // namespace plumbline
