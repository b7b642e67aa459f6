#include "plumbline/texture/texture_region.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numbers>
#include <optional>
#include <set>

#include "cad_face_charts.hpp"

namespace plumbline {
namespace {

// Which elements the region names; all when it names none.
Result<std::vector<int>> ResolveRegion(const CadModel& cad,
                                       const std::vector<std::string>& entries) {
  std::vector<int> all;
  if (entries.empty()) {
    for (int e = 0; e < static_cast<int>(cad.elements.size()); ++e) all.push_back(e);
    return all;
  }
  std::set<int> chosen;
  for (const std::string& entry : entries) {
    if (auto e = cad.FindElement(entry)) {
      chosen.insert(static_cast<int>(*e));
      continue;
    }
    bool any = false;
    for (int e = 0; e < static_cast<int>(cad.elements.size()); ++e)
      if (!entry.empty() && cad.elements[e].name.rfind(entry, 0) == 0) {
        chosen.insert(e);
        any = true;
      }
    if (!any)
      return Error{"region entry '" + entry + "' names no element of " + cad.source +
                   " (by name, IFC GlobalId or name prefix)"};
  }
  return std::vector<int>(chosen.begin(), chosen.end());
}

// The plane's normal turned outwards: away from the model's centre, as a facade faces (most
// keyframes can lie on the inner side of a facade's plane, e.g. those filming the next facade).
// A plane through the centre is turned towards the majority of keyframe centres.
Eigen::Vector3d OutwardNormal(const SpatialDatabase& db, const ProjectPlane& plane) {
  const double centre_side = plane.normal.dot(db.model_centre()) + plane.offset;
  if (std::abs(centre_side) > 0.5)
    return centre_side < 0 ? plane.normal : Eigen::Vector3d(-plane.normal);
  int front = 0, back = 0;
  for (size_t k = 0; k < db.project().keyframe_cam_from_cad.size(); ++k)
    (plane.normal.dot(db.Geometry(k).centre) + plane.offset > 0 ? front : back)++;
  return front >= back ? plane.normal : Eigen::Vector3d(-plane.normal);
}

// A CAD triangle that may lie on a plane.
struct FaceTriangle {
  int element = -1;
  int triangle = -1;  // index into the element's triangles
  std::array<Eigen::Vector3d, 3> v;
  double area = 0;
};

// Coplanar patches (the fronts of a row of columns) are separate planes with one equation: only
// faces near a plane's own inliers belong to it.
Eigen::AlignedBox3d PlaneReach(const ProjectPlane& plane) {
  Eigen::AlignedBox3d reach = plane.bounds;
  if (!reach.isEmpty())
    reach.extend(reach.min() - Eigen::Vector3d::Constant(0.5))
        .extend(reach.max() + Eigen::Vector3d::Constant(0.5));
  return reach;
}

// The closest plane (within max_distance_m, normal within max_angle_deg, reach overlapping) that
// triangle tri with unit normal n lies on; -1 when none.
int ClosestPlane(const FaceTriangle& tri, const Eigen::Vector3d& n,
                 const std::vector<ProjectPlane>& project_planes,
                 const std::vector<Eigen::AlignedBox3d>& reach, double cos_max,
                 const RegionOptions& options) {
  const int plane_count = static_cast<int>(project_planes.size());
  Eigen::AlignedBox3d box;
  for (const auto& v : tri.v) box.extend(v);
  int best = -1;
  double best_distance = 1e300;
  for (int p = 0; p < plane_count; ++p) {
    const ProjectPlane& plane = project_planes[p];
    if (std::abs(n.dot(plane.normal)) < cos_max || reach[p].isEmpty() || !reach[p].intersects(box))
      continue;
    double worst = 0;
    for (const auto& v : tri.v)
      worst = std::max(worst, std::abs(plane.normal.dot(v) + plane.offset));
    if (worst <= options.max_distance_m && worst < best_distance) {
      best = p;
      best_distance = worst;
    }
  }
  return best;
}

// Each triangle of the region goes to the closest plane it lies on (a ghost plane a few
// centimetres off a wall gets nothing): the triangles on each plane.
std::vector<std::vector<FaceTriangle>> TrianglesOnPlanes(
    const CadModel& cad, const std::vector<int>& region,
    const std::vector<ProjectPlane>& project_planes, const std::vector<Eigen::AlignedBox3d>& reach,
    double cos_max, const RegionOptions& options) {
  std::vector<std::vector<FaceTriangle>> on_plane(project_planes.size());
  for (int e : region) {
    const CadElement& element = cad.elements[e];
    for (int ti = 0; ti < static_cast<int>(element.triangles.size()); ++ti) {
      const Eigen::Vector3i& t = element.triangles[ti];
      FaceTriangle tri{
          e, ti, {element.vertices[t[0]], element.vertices[t[1]], element.vertices[t[2]]}, 0};
      const Eigen::Vector3d cross = (tri.v[1] - tri.v[0]).cross(tri.v[2] - tri.v[0]);
      tri.area = 0.5 * cross.norm();
      if (!(tri.area > 1e-9)) continue;
      const Eigen::Vector3d n = cross.normalized();
      const int best = ClosestPlane(tri, n, project_planes, reach, cos_max, options);
      if (best >= 0) on_plane[best].push_back(tri);
    }
  }
  return on_plane;
}

// Plane p's texture rectangle: the bounding rectangle of its triangles, y down along -up (any
// in-plane axis on a horizontal plane); nullopt when too small or no keyframe's frustum reaches it.
std::optional<TexturePlane> PlaneRectangle(const SpatialDatabase& db, int p,
                                           const Eigen::Vector3d& outward,
                                           const std::vector<FaceTriangle>& on_plane,
                                           const RegionOptions& options, const Eigen::Vector3d& up,
                                           int n_side) {
  TexturePlane tp;
  tp.plane = p;
  tp.outward_normal = outward;
  std::set<int> elements;
  for (const auto& tri : on_plane) {
    tp.face_area_m2 += tri.area;
    elements.insert(tri.element);
  }
  if (tp.face_area_m2 < options.min_face_area_m2) return std::nullopt;
  tp.elements.assign(elements.begin(), elements.end());

  const Eigen::Vector3d n = outward;
  Eigen::Vector3d down = -(up - up.dot(n) * n);
  if (down.norm() < 0.1) down = n.unitOrthogonal();  // a horizontal plane: any in-plane axis
  down.normalize();
  const Eigen::Vector3d right = n.cross(down);
  const ProjectPlane& plane = db.project().planes[p];
  const Eigen::Vector3d on_plane_origin = -plane.offset * plane.normal;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  for (const auto& tri : on_plane)
    for (const auto& v : tri.v) {
      const Eigen::Vector3d d = v - on_plane_origin;
      x0 = std::min(x0, d.dot(right));
      x1 = std::max(x1, d.dot(right));
      y0 = std::min(y0, d.dot(down));
      y1 = std::max(y1, d.dot(down));
    }
  tp.cad_from_plane =
      texture_detail::CadFromPlane(right, down, n, on_plane_origin + x0 * right + y0 * down);
  tp.width_m = x1 - x0;
  tp.height_m = y1 - y0;

  // Frustum test on a grid of the rectangle.
  tp.keyframes = texture_detail::FrustumKeyframes(db, tp, n_side);
  if (tp.keyframes.empty()) return std::nullopt;
  return tp;
}

}  // namespace

std::array<Eigen::Vector3d, 4> TexturePlane::CornersInCad() const {
  return {cad_from_plane * Eigen::Vector3d(0, 0, 0),
          cad_from_plane * Eigen::Vector3d(width_m, 0, 0),
          cad_from_plane * Eigen::Vector3d(width_m, height_m, 0),
          cad_from_plane * Eigen::Vector3d(0, height_m, 0)};
}

std::string TexturePlane::ChartName() const {
  if (!name.empty()) return name;
  return plane >= 0 ? "plane_" + std::to_string(plane) : "face_" + std::to_string(cad_face);
}

Result<std::vector<TexturePlane>> FindTexturePlanes(const SpatialDatabase& db,
                                                    const RegionOptions& options) {
  if (Status s = options.Check(); !s) return s.error();
  const ProjectData& project = db.project();
  const CadModel& cad = db.cad();
  if (!project.registered)
    return Error{"the project is not registered (run plumbline register first)"};
  if (project.planes.empty())
    return Error{"the project has no fitted planes (run plumbline planes PROJECT first)"};
  auto region = ResolveRegion(cad, options.elements);
  if (!region) return region.error();

  const double cos_max = std::cos(options.max_angle_deg * std::numbers::pi / 180);
  const int plane_count = static_cast<int>(project.planes.size());
  std::vector<Eigen::Vector3d> outward(plane_count);
  std::vector<Eigen::AlignedBox3d> reach(plane_count);
  for (int p = 0; p < plane_count; ++p) {
    outward[p] = OutwardNormal(db, project.planes[p]);
    reach[p] = PlaneReach(project.planes[p]);
  }
  const std::vector<std::vector<FaceTriangle>> on_plane =
      TrianglesOnPlanes(cad, *region, project.planes, reach, cos_max, options);

  std::vector<TexturePlane> planes;
  const Eigen::Vector3d up = cad.up_axis.normalized();
  const int n_side = std::max(2, options.frustum_samples_per_side);
  for (int p = 0; p < plane_count; ++p)
    if (auto tp = PlaneRectangle(db, p, outward[p], on_plane[p], options, up, n_side))
      planes.push_back(std::move(*tp));
  if (planes.empty())
    return Error{
        options.elements.empty()
            ? "no fitted plane lies on a CAD face that a keyframe sees"
            : "no fitted plane lies on a face of the region's elements that a keyframe sees"};
  std::stable_sort(planes.begin(), planes.end(), [](const TexturePlane& a, const TexturePlane& b) {
    return a.face_area_m2 > b.face_area_m2;
  });
  if (options.cad_face_charts) {
    std::set<std::pair<int, int>> covered;
    for (const TexturePlane& tp : planes)
      for (const auto& tri : on_plane[tp.plane]) covered.insert({tri.element, tri.triangle});
    auto charts = texture_detail::FindCadFaceCharts(db, options, *region, covered, planes);
    for (auto& c : charts) planes.push_back(std::move(c));
  }
  return planes;
}

}  // namespace plumbline
