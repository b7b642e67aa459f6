#include "plumbline/spatial/query.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include <Eigen/Eigenvalues>

#include "plumbline/cad/visibility.hpp"

namespace plumbline {
namespace {

// RankViews' face samples stand 1 cm in front of the face; their rays stop 2 cm short of them.
// Its image test stays its own: its far edge, width - 1 - margin, counts as inside, where the
// visibility test's (Camera::IsInside's) does not.
const VisibilityOptions kSampleOcclusion{.occlusion_margin_m = 0.02};

// RankViews' face samples: an n x n grid over the face (corners included), a centimetre in front
// of it so that the element's own geometry does not occlude them.
struct FaceSamples {
  std::vector<Eigen::Vector3d> points;
  int n = 0;
  // The grid's four corners are the face's corners: a "whole" view needs every one of them.
  bool IsCorner(size_t s) const {
    return s == 0 || s == static_cast<size_t>(n - 1) || s == points.size() - n ||
           s == points.size() - 1;
  }
};

FaceSamples SampleFace(const ElementFace& face, int n) {
  FaceSamples samples;
  samples.n = n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double a = double(i) / (n - 1), b = double(j) / (n - 1);
      const Eigen::Vector3d top = face.corners[0] + a * (face.corners[1] - face.corners[0]);
      const Eigen::Vector3d bottom = face.corners[3] + a * (face.corners[2] - face.corners[3]);
      samples.points.push_back(top + b * (bottom - top) + 0.01 * face.normal);
    }
  return samples;
}

// A keyframe that may see the face, with an upper bound of its score.
struct ViewCandidate {
  size_t k = 0;
  double pixels_per_metre = 0, cos_angle = 0, upper_score = 0;
  bool potential_whole = false;
};

// Phase 1 for keyframe k, pinhole projections only, on an image widened by the most the lens
// moves a border point (so the bound holds for any distortion): which samples can be inside, a
// score bound. Nullopt when none can be.
std::optional<ViewCandidate> BoundView(const SpatialDatabase& db, const ElementFace& face,
                                       const FaceSamples& samples, size_t k) {
  const auto& g = db.Geometry(k);
  const Camera& cam = db.CameraOf(k);
  const Eigen::Vector3d to_face = face.centre - g.centre;
  // Cheap rejections first: behind the camera, seeing the face from behind.
  if ((g.R * face.centre + g.t).z() <= 0 || to_face.dot(face.normal) >= 0) return std::nullopt;
  const double sx = db.DistortionSlackPx(k), sy = sx;
  ViewCandidate cand;
  cand.k = k;
  int inside = 0;
  bool corners_in = true;
  for (size_t s = 0; s < samples.points.size(); ++s) {
    const Eigen::Vector3d p = g.R * samples.points[s] + g.t;
    const bool in = p.z() > 0 && [&] {
      const double u = cam.fx * p.x() / p.z() + cam.cx, v = cam.fy * p.y() / p.z() + cam.cy;
      return u >= -sx && v >= -sy && u <= cam.width - 1 + sx && v <= cam.height - 1 + sy;
    }();
    inside += in;
    if (samples.IsCorner(s) && !in) corners_in = false;
  }
  if (inside == 0) return std::nullopt;
  cand.pixels_per_metre = cam.fx / to_face.norm();
  cand.cos_angle = std::clamp(-to_face.normalized().dot(face.normal), 0.0, 1.0);
  cand.potential_whole = corners_in && inside == static_cast<int>(samples.points.size());
  cand.upper_score =
      double(inside) / samples.points.size() * cand.pixels_per_metre * cand.cos_angle;
  return cand;
}

// The candidates of every keyframe not excluded, whole-capable first, then by upper bound.
std::vector<ViewCandidate> BoundViews(const SpatialDatabase& db, const ElementFace& face,
                                      const FaceSamples& samples) {
  std::vector<ViewCandidate> candidates;
  for (size_t k = 0; k < db.project().map.keyframes.size(); ++k) {
    if (db.Excluded(k)) continue;
    if (const auto cand = BoundView(db, face, samples, k)) candidates.push_back(*cand);
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const ViewCandidate& a, const ViewCandidate& b) {
              if (a.potential_whole != b.potential_whole) return a.potential_whole;
              if (a.upper_score != b.upper_score) return a.upper_score > b.upper_score;
              return a.k < b.k;
            });
  return candidates;
}

// Whether key (whole a, score a) ranks before (whole b, score b).
bool Better(bool wa, double sa, bool wb, double sb) { return wa != wb ? wa : sa > sb; }

// Phase 2 for one candidate: the samples inside the image by the margin and unoccluded. Nullopt
// when none is visible.
std::optional<RankedView> EvaluateView(const SpatialDatabase& db, const FaceSamples& samples,
                                       const ViewCandidate& c, double image_margin_px) {
  const auto& g = db.Geometry(c.k);
  const Camera& cam = db.CameraOf(c.k);
  const KeyframeView view(g.R, g.t, g.centre, cam);
  int visible = 0;
  bool corners_ok = true;
  for (size_t s = 0; s < samples.points.size(); ++s) {
    const auto px = cam.Project(g.R * samples.points[s] + g.t);
    const bool in = px && px->x() >= image_margin_px && px->y() >= image_margin_px &&
                    px->x() <= cam.width - 1 - image_margin_px &&
                    px->y() <= cam.height - 1 - image_margin_px;
    if (!in) {
      if (samples.IsCorner(s)) corners_ok = false;
      continue;
    }
    if (Unoccluded(db.scene(), view, samples.points[s], kSampleOcclusion))
      ++visible;
    else if (samples.IsCorner(s))
      corners_ok = false;
  }
  if (visible == 0) return std::nullopt;
  RankedView v;
  v.keyframe = db.project().map.keyframes[c.k].id;
  v.image = db.ImagePath(c.k).string();
  v.visible_fraction = double(visible) / samples.points.size();
  v.whole = corners_ok && visible == static_cast<int>(samples.points.size());
  v.pixels_per_metre = c.pixels_per_metre;
  v.viewing_angle_deg = std::acos(c.cos_angle) * 180 / M_PI;
  v.score = v.visible_fraction * v.pixels_per_metre * c.cos_angle;
  return v;
}

}  // namespace

ElementFace OutwardFace(const CadModel& cad, int element) {
  return OutwardFace(cad, element, cad.Bounds().center());
}

ElementFace OutwardFace(const SpatialDatabase& db, int element) {
  return OutwardFace(db.cad(), element, db.model_centre());
}

ElementFace OutwardFace(const CadModel& cad, int element, const Eigen::Vector3d& model_centre) {
  const CadElement& e = cad.elements[element];
  ElementFace f;
  // The element's dominant face axis: principal direction of its area-weighted triangle normals.
  Eigen::Matrix3d M = Eigen::Matrix3d::Zero();
  for (const auto& t : e.triangles) {
    const Eigen::Vector3d n =
        (e.vertices[t[1]] - e.vertices[t[0]]).cross(e.vertices[t[2]] - e.vertices[t[0]]);
    const double area2 = n.norm();
    if (area2 > 0) M += (n / area2) * (n / area2).transpose() * area2;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(M);
  Eigen::Vector3d n = eig.eigenvectors().col(2);
  // Outward: away from the model's centre.
  if (n.dot(e.bbox.center() - model_centre) < 0) n = -n;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  Eigen::Vector3d right = (-n).cross(up);
  if (right.norm() < 1e-6) right = Eigen::Vector3d::UnitX();  // a horizontal face
  right.normalize();
  const Eigen::Vector3d v = n.cross(right);
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300, n1 = -1e300;
  for (const auto& p : e.vertices) {
    u0 = std::min(u0, p.dot(right));
    u1 = std::max(u1, p.dot(right));
    v0 = std::min(v0, p.dot(v));
    v1 = std::max(v1, p.dot(v));
    n1 = std::max(n1, p.dot(n));
  }
  auto at = [&](double u, double w) { return u * right + w * v + n1 * n; };
  f.corners = {at(u0, v1), at(u1, v1), at(u1, v0), at(u0, v0)};
  f.normal = n;
  f.centre = at(0.5 * (u0 + u1), 0.5 * (v0 + v1));
  return f;
}

std::vector<RankedView> RankViews(const SpatialDatabase& db, int element, const QueryOptions& o,
                                  bool* exhaustive) {
  return RankViews(db, OutwardFace(db, element), o, exhaustive);
}

std::vector<RankedView> RankViews(const SpatialDatabase& db, const ElementFace& face,
                                  const QueryOptions& o, bool* exhaustive) {
  const Status valid = o.Check();  // no message channel: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  if (exhaustive) *exhaustive = true;
  const FaceSamples samples = SampleFace(face, std::max(2, o.samples_per_side));
  const std::vector<ViewCandidate> candidates = BoundViews(db, face, samples);

  // Phase 2, occlusion rays in order of the upper bound (whole-capable views first), stopping once
  // the top_k views found so far beat every remaining candidate's bound: at site scale most
  // candidates never need a ray.
  std::vector<RankedView> views;
  std::vector<std::pair<bool, double>> best;  // the top_k final keys so far, best first
  const size_t k_max = o.top_k >= 0 ? static_cast<size_t>(o.top_k) : candidates.size();
  int evaluated = 0;
  for (const ViewCandidate& c : candidates) {
    if (k_max == 0) break;
    if (o.max_evaluations > 0 && evaluated >= o.max_evaluations) {
      if (exhaustive) *exhaustive = false;
      break;
    }
    ++evaluated;
    if (best.size() >= k_max &&
        !Better(c.potential_whole, c.upper_score, best.back().first, best.back().second))
      break;
    const std::optional<RankedView> v = EvaluateView(db, samples, c, o.image_margin_px);
    if (!v) continue;
    views.push_back(*v);
    best.emplace_back(v->whole, v->score);
    std::sort(best.begin(), best.end(), [&](const auto& a, const auto& b) {
      return Better(a.first, a.second, b.first, b.second);
    });
    if (best.size() > k_max) best.pop_back();
  }
  std::sort(views.begin(), views.end(), [](const RankedView& a, const RankedView& b) {
    if (a.whole != b.whole) return a.whole;
    if (a.score != b.score) return a.score > b.score;
    return a.keyframe < b.keyframe;
  });
  if (o.top_k >= 0 && static_cast<int>(views.size()) > o.top_k) views.resize(o.top_k);
  return views;
}

namespace {

// Everything after the element is known: snap, nearest map point, source keyframe, views.
QueryResult Complete(const SpatialDatabase& db, QueryResult r, const Eigen::Vector3d& near,
                     const QueryOptions& o) {
  const CadElement& e = db.cad().elements[r.element];
  r.element_name = e.name;
  r.element_type = e.type;
  r.element_guid = e.guid;
  double best = 1e300;
  for (const auto& v : e.vertices)
    if ((v - near).squaredNorm() < best) best = (v - near).squaredNorm(), r.snapped_vertex = v;
  const auto nn = db.points().Nearest(r.snapped_vertex);
  if (!nn) {
    r.error = "the map has no points";
    return r;
  }
  r.nearest_point_id = db.project().map.points[nn->index].id;
  r.nearest_point_distance_m = nn->distance;
  r.source_keyframe = db.project().map.points[nn->index].reference_keyframe;
  r.face = OutwardFace(db, r.element);
  r.views = RankViews(db, r.face, o, &r.views_exhaustive);
  r.ok = true;
  return r;
}

}  // namespace

QueryResult QueryRay(const SpatialDatabase& db, const Eigen::Vector3d& origin,
                     const Eigen::Vector3d& direction, const QueryOptions& o) {
  QueryResult r;
  if (Status s = o.Check(); !s) {
    r.error = s.error().message;
    return r;
  }
  if (!origin.allFinite() || !direction.allFinite() || direction.norm() < 1e-12) {
    r.error = "the ray needs a finite origin and a non-zero direction";
    return r;
  }
  const auto hit = db.scene().FirstHit(origin, direction);
  if (!hit) {
    r.error = "the ray misses the model";
    return r;
  }
  r.has_hit = true;
  r.hit = *hit;
  r.element = hit->element;
  return Complete(db, r, hit->point, o);
}

QueryResult QueryPoint(const SpatialDatabase& db, const Eigen::Vector3d& point,
                       const QueryOptions& o) {
  QueryResult r;
  if (Status s = o.Check(); !s) {
    r.error = s.error().message;
    return r;
  }
  if (!point.allFinite()) {
    r.error = "the point is not finite";
    return r;
  }
  const auto s = db.scene().Closest(point, 0.5);
  if (!s) {
    r.error = "no part of the model within 0.5 m of the point";
    return r;
  }
  r.has_hit = true;
  r.hit.element = s->element;
  r.hit.triangle = s->triangle;
  r.hit.point = s->point;
  r.hit.normal = s->normal;
  r.hit.distance = s->distance;
  r.element = s->element;
  return Complete(db, r, s->point, o);
}

QueryResult QueryElement(const SpatialDatabase& db, const std::string& name_or_guid,
                         const QueryOptions& o) {
  QueryResult r;
  if (Status s = o.Check(); !s) {
    r.error = s.error().message;
    return r;
  }
  const auto e = db.cad().FindElement(name_or_guid);
  if (!e) {
    r.error = "no element named '" + name_or_guid + "' (by name or GlobalId) in the model";
    return r;
  }
  r.element = static_cast<int>(*e);
  return Complete(db, r, OutwardFace(db, r.element).centre, o);
}

}  // namespace plumbline
