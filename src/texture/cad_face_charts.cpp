// CAD face charts: the sides of columns and slabs that stand proud of the facade planes. A fitted
// plane only exists where the point cloud had a large flat patch, so the 25 cm sides of a column or
// the top and bottom of a slab edge have none; their CAD faces are known exactly, so each planar
// group of an element's triangles becomes a chart, cut to the part the keyframes can see.
#include "cad_face_charts.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>

#include "plumbline/cad/visibility.hpp"
#include "plumbline/geometry/image_projector.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline::texture_detail {
namespace {

// Triangles of one element on one plane.
struct FaceGroup {
  int element = -1;
  Eigen::Vector3d normal;  // unit, outward (away from the element's centre)
  double offset = 0;       // normal . p for p on the face
  std::vector<std::array<Eigen::Vector3d, 3>> triangles;
};

// Groups an element's uncovered triangles by plane (normal within ~1 degree, 1 cm apart).
std::vector<FaceGroup> GroupFaces(const CadModel& cad, int e,
                                  const std::set<std::pair<int, int>>& covered) {
  const CadElement& element = cad.elements[e];
  Eigen::AlignedBox3d box;
  for (const auto& v : element.vertices) box.extend(v);
  const Eigen::Vector3d centre = box.center();
  std::vector<FaceGroup> groups;
  for (int t = 0; t < static_cast<int>(element.triangles.size()); ++t) {
    if (covered.count({e, t})) continue;
    const Eigen::Vector3i& tri = element.triangles[t];
    const std::array<Eigen::Vector3d, 3> v{element.vertices[tri[0]], element.vertices[tri[1]],
                                           element.vertices[tri[2]]};
    const Eigen::Vector3d cross = (v[1] - v[0]).cross(v[2] - v[0]);
    if (!(cross.norm() > 2e-9)) continue;
    Eigen::Vector3d n = cross.normalized();
    const Eigen::Vector3d mid = (v[0] + v[1] + v[2]) / 3;
    if (n.dot(mid - centre) < 0) n = -n;
    const double offset = n.dot(mid);
    auto g = std::find_if(groups.begin(), groups.end(), [&](const FaceGroup& g) {
      return g.normal.dot(n) > 0.9998 && std::abs(g.offset - offset) < 0.01;
    });
    if (g == groups.end()) {
      groups.push_back({e, n, offset, {}});
      g = groups.end() - 1;
    }
    g->triangles.push_back(v);
  }
  return groups;
}

bool InTriangle(const Eigen::Vector2d& p, const std::array<Eigen::Vector2d, 3>& t) {
  auto side = [](const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& p) {
    return (b.x() - a.x()) * (p.y() - a.y()) - (b.y() - a.y()) * (p.x() - a.x());
  };
  const double d0 = side(t[0], t[1], p), d1 = side(t[1], t[2], p), d2 = side(t[2], t[0], p);
  const double eps = 1e-9;
  return (d0 >= -eps && d1 >= -eps && d2 >= -eps) || (d0 <= eps && d1 <= eps && d2 <= eps);
}

// Seen cells [i0, i1) x [j0, j1) of a face grid, count of them.
struct CellRect {
  int i0 = 0, i1 = 0, j0 = 0, j1 = 0, count = 0;
  long Area() const { return static_cast<long>(i1 - i0) * (j1 - j0); }
};

// Bounding box of the seen cells within r (count 0: none).
CellRect BoundSeen(const std::vector<std::uint8_t>& seen, int nx, const CellRect& r) {
  CellRect b{r.i1, r.i0, r.j1, r.j0, 0};
  for (int j = r.j0; j < r.j1; ++j)
    for (int i = r.i0; i < r.i1; ++i)
      if (seen[static_cast<size_t>(j) * nx + i]) {
        b.i0 = std::min(b.i0, i);
        b.i1 = std::max(b.i1, i + 1);
        b.j0 = std::min(b.j0, j);
        b.j1 = std::max(b.j1, j + 1);
        b.count++;
      }
  return b;
}

// The seen cells as rectangles at least half full: a slab's overhang seen along two facades is an
// L, whose bounding rectangle is the whole slab (mostly inside the building, costly to texture).
// Cut at the row or column that leaves the smallest total bounding area, recursively.
void SplitInto(const std::vector<std::uint8_t>& seen, int nx, const CellRect& r,
               std::vector<CellRect>* out, int depth = 0) {
  const CellRect b = BoundSeen(seen, nx, r);
  if (b.count == 0) return;
  if (2L * b.count >= b.Area() || b.Area() <= 16) {
    out->push_back(b);
    return;
  }
  long best = b.Area();
  CellRect best_a, best_b;
  for (int c = b.i0 + 1; c < b.i1; ++c) {
    const CellRect l = BoundSeen(seen, nx, {b.i0, c, b.j0, b.j1}),
                   h = BoundSeen(seen, nx, {c, b.i1, b.j0, b.j1});
    const long area = (l.count ? l.Area() : 0) + (h.count ? h.Area() : 0);
    if (area < best) best = area, best_a = {b.i0, c, b.j0, b.j1}, best_b = {c, b.i1, b.j0, b.j1};
  }
  for (int c = b.j0 + 1; c < b.j1; ++c) {
    const CellRect l = BoundSeen(seen, nx, {b.i0, b.i1, b.j0, c}),
                   h = BoundSeen(seen, nx, {b.i0, b.i1, c, b.j1});
    const long area = (l.count ? l.Area() : 0) + (h.count ? h.Area() : 0);
    if (area < best) best = area, best_a = {b.i0, b.i1, b.j0, c}, best_b = {b.i0, b.i1, c, b.j1};
  }
  if (best >= b.Area()) {
    // No single cut shrinks the bounding area (a U: the overhang seen along three sides): cut
    // across the fewest seen cells, nearest the middle, and let the halves split further.
    if (depth >= 12) {
      out->push_back(b);
      return;
    }
    double best_score = 1e300;
    for (int c = b.i0 + 1; c < b.i1; ++c) {
      const double score = BoundSeen(seen, nx, {c, c + 1, b.j0, b.j1}).count +
                           std::abs(c - 0.5 * (b.i0 + b.i1)) * 1e-6;
      if (score < best_score)
        best_score = score, best_a = {b.i0, c, b.j0, b.j1}, best_b = {c, b.i1, b.j0, b.j1};
    }
    for (int c = b.j0 + 1; c < b.j1; ++c) {
      const double score = BoundSeen(seen, nx, {b.i0, b.i1, c, c + 1}).count +
                           std::abs(c - 0.5 * (b.j0 + b.j1)) * 1e-6;
      if (score < best_score)
        best_score = score, best_a = {b.i0, b.i1, b.j0, c}, best_b = {b.i0, b.i1, c, b.j1};
    }
    if (best_score >= 1e300) {
      out->push_back(b);
      return;
    }
  }
  SplitInto(seen, nx, best_a, out, depth + 1);
  SplitInto(seen, nx, best_b, out, depth + 1);
}

std::vector<CellRect> SplitSeenCells(const std::vector<std::uint8_t>& seen, int nx, int ny) {
  std::vector<CellRect> out;
  SplitInto(seen, nx, {0, nx, 0, ny, 0}, &out);
  return out;
}

// Every keyframe's pose as the visibility test takes it, through its camera's projector.
std::vector<KeyframeView> KeyframeViews(const SpatialDatabase& db,
                                        const std::vector<ImageProjector>& projectors) {
  std::vector<KeyframeView> views;
  for (std::size_t k = 0; k < projectors.size(); ++k) {
    const auto& g = db.Geometry(k);
    views.emplace_back(g.R, g.t, g.centre, db.CameraOf(k), &projectors[k]);
  }
  return views;
}

// A horizontal face's x axis: along the edge whose direction gives the smallest bounding
// rectangle (a side of the slab, not the diagonal of its two triangles).
Eigen::Vector3d HorizontalFaceRight(const FaceGroup& group) {
  const Eigen::Vector3d& n = group.normal;
  double best_area = 1e300;
  Eigen::Vector3d right = n.unitOrthogonal();
  for (const auto& t : group.triangles)
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d edge = t[(a + 1) % 3] - t[a];
      edge -= edge.dot(n) * n;
      if (edge.norm() < 1e-6) continue;
      const Eigen::Vector3d ex = edge.normalized(), ey = ex.cross(n);
      double u0 = 1e300, u1 = -1e300, w0 = 1e300, w1 = -1e300;
      for (const auto& s : group.triangles)
        for (const auto& v : s) {
          u0 = std::min(u0, v.dot(ex));
          u1 = std::max(u1, v.dot(ex));
          w0 = std::min(w0, v.dot(ey));
          w1 = std::max(w1, v.dot(ey));
        }
      const double area = (u1 - u0) * (w1 - w0);
      if (area < best_area * (1 - 1e-9) || (area < best_area * (1 + 1e-9) && u1 - u0 > (w1 - w0) &&
                                            std::abs(ex.x()) > std::abs(right.x()))) {
        best_area = std::min(best_area, area);
        right = ex;
      }
    }
  return right;
}

// A face's chart axes: y down the face along -up, x = outward x down; a horizontal face's x
// along its bounding rectangle's side.
void FaceAxes(const FaceGroup& group, const Eigen::Vector3d& up, Eigen::Vector3d* right_out,
              Eigen::Vector3d* down_out) {
  const Eigen::Vector3d& n = group.normal;
  Eigen::Vector3d down = -(up - up.dot(n) * n), right;
  if (down.norm() < 0.1) {
    right = HorizontalFaceRight(group);
    down = right.cross(n);
  } else {
    down.normalize();
    right = n.cross(down);
  }
  *right_out = right;
  *down_out = down;
}

// A face's triangles in its (right, down) coordinates from the plane's point nearest the CAD
// origin, with their bounding box.
struct FlatFace {
  Eigen::Vector3d origin;
  double x0 = 1e300, x1 = -1e300, y0 = 1e300, y1 = -1e300;
  std::vector<std::array<Eigen::Vector2d, 3>> flat;
};

FlatFace FlattenFace(const FaceGroup& group, const Eigen::Vector3d& right,
                     const Eigen::Vector3d& down) {
  FlatFace face;
  face.origin = group.offset * group.normal;
  for (const auto& t : group.triangles) {
    std::array<Eigen::Vector2d, 3> f;
    for (int a = 0; a < 3; ++a) {
      const Eigen::Vector3d d = t[a] - face.origin;
      f[a] = Eigen::Vector2d(d.dot(right), d.dot(down));
      face.x0 = std::min(face.x0, f[a].x());
      face.x1 = std::max(face.x1, f[a].x());
      face.y0 = std::min(face.y0, f[a].y());
      face.y1 = std::max(face.y1, f[a].y());
    }
    face.flat.push_back(f);
  }
  return face;
}

// Whether some keyframe sees a face point, and whether a textured plane's quad hides it.
struct FacePointTest {
  const SpatialDatabase& db;
  const std::vector<TexturePlane>& planes;
  const std::vector<Rigid3d>& plane_from_cad;
  const std::vector<KeyframeView>& views;
  const VisibilityOptions& visibility;
  int keyframe_count = 0;

  // Behind a textured plane's rectangle (strictly inside it, so that a column's side is not behind
  // the column's front it meets at the edge): the quad hides it in the model.
  bool BehindAPlane(const Eigen::Vector3d& p) const {
    const double tol = 0.02;
    for (size_t i = 0; i < planes.size(); ++i) {
      const Eigen::Vector3d q = plane_from_cad[i] * p;
      if (q.z() > tol && q.x() > tol && q.x() < planes[i].width_m - tol && q.y() > tol &&
          q.y() < planes[i].height_m - tol)
        return true;
    }
    return false;
  }
  bool Seen(const Eigen::Vector3d& p, const Eigen::Vector3d& n) const {
    for (int k = 0; k < keyframe_count; ++k)
      if (Visibility(db.scene(), views[k], p, n, visibility).visible()) return true;
    return false;
  }
};

// Which cells of the face's nx x ny grid (cell metres square) some keyframe sees.
std::vector<std::uint8_t> SeenCells(const FacePointTest& test, const FlatFace& face,
                                    const Eigen::Vector3d& n, const Eigen::Vector3d& right,
                                    const Eigen::Vector3d& down, double cell, int nx, int ny) {
  const double x0 = face.x0, x1 = face.x1, y0 = face.y0, y1 = face.y1;
  const auto& flat = face.flat;
  const Eigen::Vector3d& origin = face.origin;
  std::vector<std::uint8_t> seen_cell(static_cast<size_t>(nx) * ny, 0);
  ParallelFor(ny, 0, [&](int j) {
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d c(x0 + std::min((i + 0.5) * cell, x1 - x0),
                              y0 + std::min((j + 0.5) * cell, y1 - y0));
      if (std::none_of(flat.begin(), flat.end(), [&](const auto& t) { return InTriangle(c, t); }))
        continue;
      const Eigen::Vector3d p = origin + c.x() * right + c.y() * down;
      if (!test.BehindAPlane(p) && test.Seen(p, n)) seen_cell[static_cast<size_t>(j) * nx + i] = 1;
    }
  });
  return seen_cell;
}

// One face group's charts: its seen cells split into rectangles, each kept when large enough and
// some keyframe's frustum reaches it.
void AddFaceCharts(const SpatialDatabase& db, const RegionOptions& options,
                   const FacePointTest& test, int e, const FaceGroup& group,
                   const Eigen::Vector3d& up, std::vector<TexturePlane>* charts) {
  const Eigen::Vector3d& n = group.normal;
  Eigen::Vector3d right, down;
  FaceAxes(group, up, &right, &down);
  const FlatFace face = FlattenFace(group, right, down);
  const Eigen::Vector3d& origin = face.origin;
  const double x0 = face.x0, x1 = face.x1, y0 = face.y0, y1 = face.y1;
  if (!((x1 - x0) * (y1 - y0) >= options.min_face_area_m2)) return;
  const double cell =
      std::max(options.cad_face_grid_m,
               std::sqrt((x1 - x0) * (y1 - y0) / std::max(1, options.cad_face_max_grid_cells)));
  const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell)));
  const int ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell)));
  const std::vector<std::uint8_t> seen_cell = SeenCells(test, face, n, right, down, cell, nx, ny);
  for (const CellRect& r : SplitSeenCells(seen_cell, nx, ny)) {
    const double seen_area = r.count * cell * cell;
    if (seen_area < options.min_face_area_m2) continue;
    const double cx0 = x0 + r.i0 * cell, cx1 = std::min(x1, x0 + r.i1 * cell);
    const double cy0 = y0 + r.j0 * cell, cy1 = std::min(y1, y0 + r.j1 * cell);
    // Slivers (a frame's edge a centimetre or two proud of the wall) add nothing a render
    // shows.
    if (std::min(cx1 - cx0, cy1 - cy0) < options.cad_face_min_width_m) continue;
    TexturePlane tp;
    tp.outward_normal = n;
    tp.elements = {e};
    tp.face_area_m2 = seen_area;
    tp.cad_from_plane = CadFromPlane(right, down, n, origin + cx0 * right + cy0 * down);
    tp.width_m = cx1 - cx0;
    tp.height_m = cy1 - cy0;
    tp.keyframes = FrustumKeyframes(db, tp, options.frustum_samples_per_side);
    if (tp.keyframes.empty()) continue;
    charts->push_back(std::move(tp));
  }
}

}  // namespace

Rigid3d CadFromPlane(const Eigen::Vector3d& right, const Eigen::Vector3d& down,
                     const Eigen::Vector3d& outward, const Eigen::Vector3d& top_left) {
  Eigen::Matrix3d cad_from_plane_R;
  cad_from_plane_R << right, down, -outward;
  return Rigid3d(Eigen::Quaterniond(cad_from_plane_R), top_left);
}

std::vector<int> FrustumKeyframes(const SpatialDatabase& db, const TexturePlane& tp, int n_side) {
  n_side = std::max(2, n_side);
  std::vector<Eigen::Vector3d> samples;
  for (int i = 0; i < n_side; ++i)
    for (int j = 0; j < n_side; ++j)
      samples.push_back(tp.cad_from_plane * Eigen::Vector3d(tp.width_m * i / (n_side - 1),
                                                            tp.height_m * j / (n_side - 1), 0));
  const Eigen::Vector3d origin = tp.cad_from_plane.translation;
  const VisibilityOptions in_image{.margin_px = 0};
  std::vector<int> keyframes;
  for (size_t k = 0; k < db.project().keyframe_cam_from_cad.size(); ++k) {
    if (db.Excluded(k)) continue;  // its pose disagrees with the model (keyframe_check.hpp)
    const auto& g = db.Geometry(k);
    if (tp.outward_normal.dot(g.centre - origin) <= 0) continue;  // behind the face
    const ImageProjector projector(db.CameraOf(k));
    const KeyframeView view(g.R, g.t, g.centre, db.CameraOf(k), &projector);
    for (const auto& s : samples)
      if (ProjectIntoView(view, s, in_image).visible()) {
        keyframes.push_back(static_cast<int>(k));
        break;
      }
  }
  return keyframes;
}

std::vector<TexturePlane> FindCadFaceCharts(const SpatialDatabase& db, const RegionOptions& options,
                                            const std::vector<int>& elements,
                                            const std::set<std::pair<int, int>>& covered,
                                            const std::vector<TexturePlane>& planes) {
  const CadModel& cad = db.cad();
  const Eigen::Vector3d up = cad.up_axis.normalized();
  const double cos_min = std::cos(options.cad_face_max_view_angle_deg * std::numbers::pi / 180);
  const int keyframe_count = static_cast<int>(db.project().keyframe_cam_from_cad.size());
  std::vector<ImageProjector> projectors;
  projectors.reserve(keyframe_count);
  for (int k = 0; k < keyframe_count; ++k) projectors.emplace_back(db.CameraOf(k));
  const std::vector<KeyframeView> views = KeyframeViews(db, projectors);
  const VisibilityOptions visibility{.margin_px = 1.0,
                                     .occlusion_margin_m = options.cad_face_occlusion_margin_m,
                                     .min_cos_grazing = cos_min};
  std::vector<Rigid3d> plane_from_cad;
  for (const auto& p : planes) plane_from_cad.push_back(p.cad_from_plane.inverse());
  const FacePointTest test{db, planes, plane_from_cad, views, visibility, keyframe_count};

  std::vector<TexturePlane> charts;
  for (int e : elements)
    for (const FaceGroup& group : GroupFaces(cad, e, covered))
      AddFaceCharts(db, options, test, e, group, up, &charts);
  std::stable_sort(charts.begin(), charts.end(), [](const TexturePlane& a, const TexturePlane& b) {
    return a.face_area_m2 > b.face_area_m2;
  });
  for (size_t c = 0; c < charts.size(); ++c) charts[c].cad_face = static_cast<int>(c);
  return charts;
}

}  // namespace plumbline::texture_detail
