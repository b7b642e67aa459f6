#include "plumbline/metric/measure.hpp"

#include <cmath>
#include <optional>

#include "plumbline/spatial/query.hpp"

namespace plumbline {
namespace {

struct PlaneNd {
  Eigen::Vector3d n;
  double d;  // n . x + d = 0
};

// The ray through a distorted pixel of keyframe k, in the CAD frame.
std::pair<Eigen::Vector3d, Eigen::Vector3d> PixelRay(const SpatialDatabase& db, std::size_t k,
                                                     const Eigen::Vector2d& px) {
  const auto& g = db.Geometry(k);
  return {g.centre, g.R.transpose() * db.CameraOf(k).RayFromPixel(px)};
}

std::optional<Eigen::Vector3d> Intersect(const PlaneNd& p, const Eigen::Vector3d& o,
                                         const Eigen::Vector3d& dir, double min_cos) {
  const double denom = p.n.dot(dir);
  if (std::abs(denom) < min_cos * dir.norm()) return std::nullopt;
  const double t = -(p.n.dot(o) + p.d) / denom;
  if (!(t > 0)) return std::nullopt;
  return o + t * dir;
}

// The registration's one-sigma scale and translation uncertainties (RegistrationRecord).
void RegistrationSigmas(const SpatialDatabase& db, double* scale_rel, double* translation_m) {
  *scale_rel = db.project().registration.scale_sigma_rel;
  *translation_m = db.project().registration.translation_sigma_m;
}

// Why two clicks in keyframe k cannot be measured (no such keyframe, a click outside it, the same
// pixel twice); empty when they can.
std::string ClickProblem(const SpatialDatabase& db, std::size_t k, const Eigen::Vector2d& from_px,
                         const Eigen::Vector2d& to_px) {
  if (k >= db.project().map.keyframes.size())
    return "keyframe index " + std::to_string(k) + " is out of range (the map has " +
           std::to_string(db.project().map.keyframes.size()) + ")";
  const Camera& cam = db.CameraOf(k);
  for (const auto& [name, px] : {std::pair{"--from", from_px}, std::pair{"--to", to_px}})
    if (!px.allFinite() || !cam.IsInside(px))
      return std::string(name) + " (" + std::to_string(px.x()) + ", " + std::to_string(px.y()) +
             ") is outside the keyframe (" + std::to_string(cam.width) + "x" +
             std::to_string(cam.height) + ")";
  if ((from_px - to_px).norm() < 1e-9) return "the two clicks are the same pixel";
  return "";
}

// The plane to measure on: a fitted plane of the as-built map that agrees with the CAD face
// (within 5 deg and 10 cm) and covers the hit, where the surface was actually built; else the
// face's own plane. `source` says which.
PlaneNd MeasuringPlane(const SpatialDatabase& db, const ElementFace& face,
                       const Eigen::Vector3d& hit, std::string* source) {
  PlaneNd plane{face.normal, -face.normal.dot(face.corners[0])};
  *source = "CAD face";
  double best = 0.10;
  for (const ProjectPlane& p : db.project().planes) {
    Eigen::Vector3d n = p.normal;
    double d = p.offset;
    if (n.dot(face.normal) < 0) n = -n, d = -d;
    if (n.dot(face.normal) < std::cos(5.0 * M_PI / 180)) continue;
    const double gap = std::abs(n.dot(face.corners[0]) + d);
    Eigen::AlignedBox3d box = p.bounds;
    box.extend(p.bounds.min() - Eigen::Vector3d::Constant(0.5));
    box.extend(p.bounds.max() + Eigen::Vector3d::Constant(0.5));
    if (gap < best && box.contains(hit)) best = gap, plane = {n, d}, *source = "fitted plane";
  }
  return plane;
}

// The distance on the plane between the back-projections of two pixels of keyframe k; nullopt
// when a ray meets the plane too obliquely or behind the camera.
struct PlaneDistance {
  const SpatialDatabase& db;
  std::size_t k;
  PlaneNd plane;
  double min_cos;
  std::optional<double> operator()(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                   Eigen::Vector3d* pa, Eigen::Vector3d* pb) const {
    const auto [oa, da] = PixelRay(db, k, a);
    const auto [ob, db_] = PixelRay(db, k, b);
    const auto xa = Intersect(plane, oa, da, min_cos);
    const auto xb = Intersect(plane, ob, db_, min_cos);
    if (!xa || !xb) return std::nullopt;
    if (pa) *pa = *xa;
    if (pb) *pb = *xb;
    return (*xa - *xb).norm();
  }
};

// The distance's variance from click noise, through a numeric Jacobian w.r.t. the four pixel
// coordinates.
double ClickVariance(const PlaneDistance& distance, const Eigen::Vector2d& from_px,
                     const Eigen::Vector2d& to_px, double click_sigma_px) {
  double var = 0;
  const double h = 0.25;
  for (int i = 0; i < 4; ++i) {
    Eigen::Vector2d a = from_px, b = to_px;
    (i < 2 ? a : b)[i % 2] += h;
    const auto dp = distance(a, b, nullptr, nullptr);
    (i < 2 ? a : b)[i % 2] -= 2 * h;
    const auto dm = distance(a, b, nullptr, nullptr);
    if (dp && dm) var += std::pow((*dp - *dm) / (2 * h) * click_sigma_px, 2);
  }
  return var;
}

}  // namespace

Measurement MeasureOnPlane(const SpatialDatabase& db, std::size_t k, const Eigen::Vector2d& from_px,
                           const Eigen::Vector2d& to_px, const MeasureOptions& o) {
  Measurement m;
  m.method = "plane";
  if (Status s = o.Check(); !s) {
    m.error = s.error().message;
    return m;
  }
  if (std::string why = ClickProblem(db, k, from_px, to_px); !why.empty()) {
    m.error = std::move(why);
    return m;
  }
  // The element under the clicks: the CAD model hit by the ray through their midpoint.
  const auto [origin, mid_dir] = PixelRay(db, k, 0.5 * (from_px + to_px));
  const auto hit = db.scene().FirstHit(origin, mid_dir);
  if (!hit) {
    m.error = "this keyframe does not see a plane of the model between the two clicks";
    return m;
  }
  const ElementFace face = OutwardFace(db, hit->element);
  m.element = db.cad().elements[hit->element].name;
  const PlaneDistance distance{db, k, MeasuringPlane(db, face, hit->point, &m.plane_source),
                               o.min_cos_incidence};
  const auto d0 = distance(from_px, to_px, &m.from_in_cad, &m.to_in_cad);
  if (!d0) {
    m.error =
        "the clicks' rays meet the element's plane too obliquely (or behind the camera) to measure";
    return m;
  }
  m.distance_m = *d0;
  // One sigma: click noise, plus the registration's scale error (proportional to the distance)
  // and its translation error along the view (which scales the back-projection by depth).
  double var = ClickVariance(distance, from_px, to_px, o.click_sigma_px);
  double s_rel = o.scale_sigma_rel, t_m = o.translation_sigma_m;
  if (s_rel == 0 && t_m == 0) RegistrationSigmas(db, &s_rel, &t_m);
  const double depth = (0.5 * (m.from_in_cad + m.to_in_cad) - origin).norm();
  var += std::pow(m.distance_m * s_rel, 2) + std::pow(m.distance_m * t_m / depth, 2);
  m.sigma_m = std::sqrt(var);
  m.ok = true;
  return m;
}

}  // namespace plumbline
