#include "plumbline/spatial/query.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <span>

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
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();  // of the face
  double radius = 0;                                 // every sample lies within it of the centre
  // The grid's four corners are the face's corners: a "whole" view needs every one of them.
  bool IsCorner(size_t s) const {
    return s == 0 || s == static_cast<size_t>(n - 1) || s == points.size() - n ||
           s == points.size() - 1;
  }
  // The index of corner c (0..3) of the grid, going round: point (i, j) is points[i * n + j], so
  // corners (0, 0), (n - 1, 0), (n - 1, n - 1), (0, n - 1).
  size_t Corner(int c) const {
    const size_t last = points.size() - 1;
    return c == 0 ? 0 : c == 1 ? last - (n - 1) : c == 2 ? last : static_cast<size_t>(n - 1);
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
  samples.centre = face.centre;
  for (const Eigen::Vector3d& p : samples.points)
    samples.radius = std::max(samples.radius, (p - face.centre).norm());
  return samples;
}

// A keyframe that may see the face, with an upper bound of its score.
struct ViewCandidate {
  size_t k = 0;
  double pixels_per_metre = 0, cos_angle = 0, upper_score = 0;
  bool potential_whole = false;
};

// Whether candidate a ranks before b: whole-capable first, then by upper bound, then keyframe
// order.
bool RanksBefore(const ViewCandidate& a, const ViewCandidate& b) {
  if (a.potential_whole != b.potential_whole) return a.potential_whole;
  if (a.upper_score != b.upper_score) return a.upper_score > b.upper_score;
  return a.k < b.k;
}

// Which of the widened image's five tests (SpatialDatabase::Frustum::tests) point p fails, as
// bits: bit 0 behind the camera, bits 1-4 outside a side.
int FailedTests(const SpatialDatabase::Frustum& frustum, const Eigen::Vector3d& p) {
  const Eigen::Matrix<double, 5, 1> t = frustum.tests * p;
  return (t[0] <= 0) | (t[1] < 0) << 1 | (t[2] < 0) << 2 | (t[3] < 0) << 3 | (t[4] < 0) << 4;
}

// How many samples lie inside the widened image. The five tests are linear in the camera frame,
// and on a parallelogram face (OutwardFace's rectangles) a sample's camera-frame point is linear
// in its grid indices: each test's value then steps by a constant from sample to sample, and no
// sample is transformed. Other faces take every sample through the pose.
int CountInside(const SpatialDatabase::Frustum& frustum, const FaceSamples& samples,
                const std::array<Eigen::Vector3d, 4>& corners_cam,
                const SpatialDatabase::KeyframeGeometry& g) {
  const int n = samples.n;
  const Eigen::Vector3d step_i = (corners_cam[1] - corners_cam[0]) / (n - 1);
  const Eigen::Vector3d step_j = (corners_cam[3] - corners_cam[0]) / (n - 1);
  const Eigen::Vector3d far = corners_cam[0] + (n - 1) * (step_i + step_j);
  const double size = (corners_cam[2] - corners_cam[0]).norm() + corners_cam[0].norm();
  int inside = 0;
  if ((far - corners_cam[2]).norm() > 1e-9 * size) {
    for (const Eigen::Vector3d& s : samples.points)
      inside += FailedTests(frustum, g.R * s + g.t) == 0;
    return inside;
  }
  const Eigen::Matrix<double, 5, 1> ti = frustum.tests * step_i, tj = frustum.tests * step_j;
  Eigen::Matrix<double, 5, 1> row = frustum.tests * corners_cam[0];
  for (int i = 0; i < n; ++i, row += ti) {
    Eigen::Matrix<double, 5, 1> t = row;
    // & rather than &&: no branch to mispredict where a face crosses the image border.
    for (int j = 0; j < n; ++j, t += tj)
      inside += (t[0] > 0) & (t[1] >= 0) & (t[2] >= 0) & (t[3] >= 0) & (t[4] >= 0);
  }
  return inside;
}

// Phase 1 for keyframe k, pinhole projections only: which samples can be inside the widened
// image, a score bound; nullopt when none can be. Every sample is a convex combination of the four
// corner samples (bilinear weights) and the widened image is convex, so: all four corners outside
// one side means no sample inside, and all four inside means every sample inside (a
// whole-capable view). Only in between are the samples projected one by one.
std::optional<ViewCandidate> BoundView(const SpatialDatabase& db, const ElementFace& face,
                                       const FaceSamples& samples, size_t k) {
  const auto& g = db.Geometry(k);
  const Eigen::Vector3d to_face = face.centre - g.centre;
  // Cheap rejections first: seeing the face from behind, the face's centre behind the camera.
  if (to_face.dot(face.normal) >= 0) return std::nullopt;
  const Eigen::Vector3d centre_cam = g.R * samples.centre + g.t;
  if (centre_cam.z() <= 0) return std::nullopt;
  // A face wholly outside one side of the widened frustum shows nowhere: most keyframes of a
  // site are rejected here, before any corner is projected.
  const SpatialDatabase::Frustum& frustum = db.WidenedFrustum(k);
  for (const Eigen::Vector3d& inward : frustum.inward)
    if (inward.dot(centre_cam) < -samples.radius) return std::nullopt;
  std::array<Eigen::Vector3d, 4> corners_cam;
  int failed_by_all = 0x1F, failed_by_any = 0;
  for (int c = 0; c < 4; ++c) {
    corners_cam[c] = g.R * samples.points[samples.Corner(c)] + g.t;
    const int failed = FailedTests(frustum, corners_cam[c]);
    failed_by_all &= failed;
    failed_by_any |= failed;
  }
  if (failed_by_all != 0) return std::nullopt;
  ViewCandidate cand;
  cand.k = k;
  const double distance = to_face.norm();
  cand.pixels_per_metre = db.CameraOf(k).fx / distance;
  cand.cos_angle = std::clamp(-to_face.dot(face.normal) / distance, 0.0, 1.0);
  cand.potential_whole = failed_by_any == 0;
  int inside = static_cast<int>(samples.points.size());
  if (!cand.potential_whole) {
    inside = CountInside(frustum, samples, corners_cam, g);
    if (inside == 0) return std::nullopt;
  }
  cand.upper_score =
      double(inside) / samples.points.size() * cand.pixels_per_metre * cand.cos_angle;
  return cand;
}

// The candidates of every keyframe not excluded; the first `needed` of them in rank order (the
// rest unordered), every one when needed is 0: the ranking below never looks further than its
// max_evaluations + 1 first.
std::vector<ViewCandidate> BoundViews(const SpatialDatabase& db, const ElementFace& face,
                                      const FaceSamples& samples, size_t needed) {
  std::vector<ViewCandidate> candidates;
  for (size_t k = 0; k < db.project().map.keyframes.size(); ++k) {
    if (db.Excluded(k)) continue;
    if (const auto cand = BoundView(db, face, samples, k)) candidates.push_back(*cand);
  }
  if (needed == 0 || needed >= candidates.size())
    std::sort(candidates.begin(), candidates.end(), RanksBefore);
  else
    std::partial_sort(candidates.begin(), candidates.begin() + static_cast<std::ptrdiff_t>(needed),
                      candidates.end(), RanksBefore);
  return candidates;
}

// Whether key (whole a, score a) ranks before (whole b, score b).
bool Better(bool wa, double sa, bool wb, double sb) { return wa != wb ? wa : sa > sb; }

// Phase 2 for one candidate: the samples inside the image by the margin and unoccluded. Nullopt
// when none is visible, or when the view is sure to rank below `must_beat` (the k-th best view so
// far, when k were found): its occlusion rays go out in chunks, and tracing stops once the
// samples left could not lift it above that view.
std::optional<RankedView> EvaluateView(const SpatialDatabase& db, const FaceSamples& samples,
                                       const ViewCandidate& c, double image_margin_px,
                                       const std::pair<bool, double>* must_beat) {
  const auto& g = db.Geometry(c.k);
  const Camera& cam = db.CameraOf(c.k);
  const int n = static_cast<int>(samples.points.size());
  int visible = 0;
  bool corners_ok = true;
  // The samples inside the image by the margin; their occlusion rays then go to Embree as
  // coherent streams from the camera centre.
  thread_local std::vector<Eigen::Vector3d> in_image;
  thread_local std::vector<size_t> index;
  in_image.clear();
  index.clear();
  for (size_t s = 0; s < samples.points.size(); ++s) {
    const auto px = cam.Project(g.R * samples.points[s] + g.t);
    const bool in = px && px->x() >= image_margin_px && px->y() >= image_margin_px &&
                    px->x() <= cam.width - 1 - image_margin_px &&
                    px->y() <= cam.height - 1 - image_margin_px;
    if (in) {
      in_image.push_back(samples.points[s]);
      index.push_back(s);
    } else if (samples.IsCorner(s)) {
      corners_ok = false;
    }
  }
  const double score_per_sample = c.pixels_per_metre * c.cos_angle / n;
  // Eight rays a chunk: one AVX packet of Embree's, and a point to give up at.
  constexpr size_t kChunk = 8;
  bool blocked[kChunk];
  for (size_t first = 0; first < in_image.size(); first += kChunk) {
    const size_t count = std::min(kChunk, in_image.size() - first);
    db.scene().OccludedTowards(
        g.centre, std::span<const Eigen::Vector3d>(in_image).subspan(first, count),
        kSampleOcclusion.occlusion_margin_m, std::span<bool>(blocked, count));
    for (size_t i = 0; i < count; ++i) {
      if (!blocked[i])
        ++visible;
      else if (samples.IsCorner(index[first + i]))
        corners_ok = false;
    }
    const int untraced = static_cast<int>(in_image.size() - first - count);
    const bool whole_possible =
        corners_ok && static_cast<int>(in_image.size()) == n && visible + untraced == n;
    if (must_beat && Better(must_beat->first, must_beat->second, whole_possible,
                            (visible + untraced) * score_per_sample))
      return std::nullopt;
  }
  if (visible == 0) return std::nullopt;
  RankedView v;
  v.keyframe = db.project().map.keyframes[c.k].id;
  v.image = db.ImagePath(c.k).string();
  v.visible_fraction = double(visible) / n;
  v.whole = corners_ok && visible == n;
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
  const std::vector<ViewCandidate> candidates = BoundViews(
      db, face, samples, o.max_evaluations > 0 ? static_cast<size_t>(o.max_evaluations) + 1 : 0);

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
    const std::optional<RankedView> v = EvaluateView(db, samples, c, o.image_margin_px,
                                                     best.size() >= k_max ? &best.back() : nullptr);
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
