// Embree 3 BVH over a CadModel. Lifetime follows Embree's tutorials/minimal/minimal.cpp: device
// with an error callback first, geometry committed then attached and released, scene committed,
// scene released before the device.
#include "plumbline/cad/ray_caster.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

namespace plumbline {

namespace {

void OnEmbreeError(void* /*user*/, RTCError code, const char* message) {
  // May run on any query thread; stderr is the only state it touches.
  std::fprintf(stderr, "plumbline: Embree error %d: %s\n", static_cast<int>(code),
               message ? message : "");
}

// Embree works in float; tfar beyond float range would become inf, which Embree accepts, but a
// finite cap keeps the arithmetic below free of inf - inf.
float ClampToFloat(double t) {
  constexpr double kMax = std::numeric_limits<float>::max();
  return static_cast<float>(std::min(std::max(t, -kMax), kMax));
}

// Closest point to p on triangle abc (Ericson, Real-Time Collision Detection, 5.1.5: classify
// p against the triangle's Voronoi regions of vertices, edges and face).
Eigen::Vector3d ClosestOnTriangle(const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                                  const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0 && d2 <= 0) return a;
  const Eigen::Vector3d bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0 && d1 >= 0 && d3 <= 0) return a + (d1 / (d1 - d3)) * ab;
  const Eigen::Vector3d cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0 && d2 >= 0 && d6 <= 0) return a + (d2 / (d2 - d6)) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0)
    return b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * (vb * denom) + ac * (vc * denom);
}

struct ClosestQuery {
  const CadModel* model;
  Eigen::Vector3d query;
  SurfacePoint best;
  double best_distance;
};

bool ClosestPointCallback(RTCPointQueryFunctionArguments* args) {
  auto* q = static_cast<ClosestQuery*>(args->userPtr);
  const CadElement& e = q->model->elements[args->geomID];
  const Eigen::Vector3i& tri = e.triangles[args->primID];
  const Eigen::Vector3d& a = e.vertices[tri[0]];
  const Eigen::Vector3d& b = e.vertices[tri[1]];
  const Eigen::Vector3d& c = e.vertices[tri[2]];
  const Eigen::Vector3d p = ClosestOnTriangle(q->query, a, b, c);
  const double d = (p - q->query).norm();
  if (d >= q->best_distance) return false;
  q->best_distance = d;
  q->best.element = static_cast<int>(args->geomID);
  q->best.triangle = static_cast<int>(args->primID);
  q->best.point = p;
  q->best.distance = d;
  const Eigen::Vector3d n = (b - a).cross(c - a);
  q->best.normal = n.norm() > 0 ? Eigen::Vector3d(n.normalized()) : Eigen::Vector3d::Zero();
  // Shrinking the radius lets Embree cull the rest of the BVH; a little slack keeps triangles
  // whose float bounds sit right at the new radius.
  args->query->radius = static_cast<float>(d * (1 + 1e-6) + 1e-7);
  return true;
}

// True when every coordinate is comfortably inside float range (Embree's arithmetic is float).
bool FitsFloat(const Eigen::Vector3d& v) { return v.allFinite() && v.cwiseAbs().maxCoeff() < 1e30; }

}  // namespace

struct RayCaster::Impl {
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  // Vertices are uploaded relative to this point so that georeferenced coordinates (hundreds of
  // km) keep millimetres in float.
  Eigen::Vector3d offset = Eigen::Vector3d::Zero();

  ~Impl() {
    if (scene) rtcReleaseScene(scene);
    if (device) rtcReleaseDevice(device);
  }
};

RayCaster::RayCaster(const CadModel& model) : model_(model), impl_(std::make_unique<Impl>()) {
  impl_->device = rtcNewDevice(nullptr);
  PLUMBLINE_CHECK(impl_->device != nullptr, "Embree could not create a device (error " +
                                                std::to_string(rtcGetDeviceError(nullptr)) + ")");
  rtcSetDeviceErrorFunction(impl_->device, OnEmbreeError, nullptr);

  const Eigen::AlignedBox3d bounds = model.Bounds();
  if (!bounds.isEmpty()) impl_->offset = bounds.center();

  impl_->scene = rtcNewScene(impl_->device);
  rtcSetSceneFlags(impl_->scene, RTC_SCENE_FLAG_ROBUST);
  rtcSetSceneBuildQuality(impl_->scene, RTC_BUILD_QUALITY_HIGH);

  for (std::size_t i = 0; i < model.elements.size(); ++i) {
    const CadElement& e = model.elements[i];
    if (e.triangles.empty() || e.vertices.empty()) continue;
    RTCGeometry geom = rtcNewGeometry(impl_->device, RTC_GEOMETRY_TYPE_TRIANGLE);
    rtcSetGeometryBuildQuality(geom, RTC_BUILD_QUALITY_HIGH);
    // rtcSetNewGeometryBuffer pads the buffer as Embree's SSE loads require.
    auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(
        geom, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), e.vertices.size()));
    for (std::size_t v = 0; v < e.vertices.size(); ++v) {
      const Eigen::Vector3d p = e.vertices[v] - impl_->offset;
      vertices[3 * v + 0] = static_cast<float>(p.x());
      vertices[3 * v + 1] = static_cast<float>(p.y());
      vertices[3 * v + 2] = static_cast<float>(p.z());
    }
    auto* indices = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), e.triangles.size()));
    for (std::size_t t = 0; t < e.triangles.size(); ++t) {
      for (int k = 0; k < 3; ++k) {
        const int idx = e.triangles[t][k];
        PLUMBLINE_CHECK(idx >= 0 && static_cast<std::size_t>(idx) < e.vertices.size(),
                        "element " + std::to_string(i) + " triangle " + std::to_string(t) +
                            " indexes past its vertices");
        indices[3 * t + k] = static_cast<unsigned>(idx);
      }
    }
    rtcCommitGeometry(geom);
    // geomID == element index, so a hit names its element without a lookup table.
    rtcAttachGeometryByID(impl_->scene, geom, static_cast<unsigned>(i));
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(impl_->scene);
  const RTCError err = rtcGetDeviceError(impl_->device);
  PLUMBLINE_CHECK(err == RTC_ERROR_NONE,
                  "Embree failed to build the BVH (error " + std::to_string(err) + ")");
}

RayCaster::~RayCaster() = default;

namespace {

// One Embree ray from a unit direction (origin already relative to the upload offset).
void FillRay(const Eigen::Vector3d& org, const Eigen::Vector3d& dir, double t_min, double t_max,
             RTCRay* ray) {
  ray->org_x = static_cast<float>(org.x());
  ray->org_y = static_cast<float>(org.y());
  ray->org_z = static_cast<float>(org.z());
  ray->dir_x = static_cast<float>(dir.x());
  ray->dir_y = static_cast<float>(dir.y());
  ray->dir_z = static_cast<float>(dir.z());
  ray->tnear = ClampToFloat(std::max(t_min, 0.0));
  ray->tfar = ClampToFloat(t_max);
  ray->time = 0.0f;
  ray->mask = 0xFFFFFFFFu;
  ray->id = 0;
  ray->flags = 0;
}

// The same, with no hit yet.
void FillRay(const Eigen::Vector3d& org, const Eigen::Vector3d& dir, double t_min, double t_max,
             RTCRayHit* rh) {
  FillRay(org, dir, t_min, t_max, &rh->ray);
  rh->hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.primID = RTC_INVALID_GEOMETRY_ID;
  rh->hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
}

// What Embree found, made exact: Embree found the triangle in float; distance, point and normal
// are recomputed in double against the model's own vertices, so that they are as exact as the
// model.
std::optional<RayHit> ExactHit(const CadModel& model, const RTCRayHit& rh,
                               const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  RayHit hit;
  hit.element = static_cast<int>(rh.hit.geomID);
  hit.triangle = static_cast<int>(rh.hit.primID);
  hit.barycentric = Eigen::Vector2d(rh.hit.u, rh.hit.v);
  const CadElement& e = model.elements[hit.element];
  const Eigen::Vector3i& tri = e.triangles[hit.triangle];
  const Eigen::Vector3d& a = e.vertices[tri[0]];
  Eigen::Vector3d n = (e.vertices[tri[1]] - a).cross(e.vertices[tri[2]] - a);
  const double denom = n.dot(dir);
  double t = rh.ray.tfar;
  const double n_norm = n.norm();
  if (n_norm > 0 && std::abs(denom) > 1e-12 * n_norm) {
    const double t_exact = n.dot(a - origin) / denom;
    // Trust the refinement only where it agrees with Embree (it always should, barring
    // near-grazing rays, where float and double may pick different sides of an edge).
    if (std::isfinite(t_exact) && std::abs(t_exact - t) < 1e-3 * std::max(1.0, t)) t = t_exact;
  }
  if (n_norm > 0) {
    n /= n_norm;
  } else {
    n = Eigen::Vector3d(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z).normalized();
  }
  if (n.dot(dir) > 0) n = -n;
  hit.normal = n;
  hit.distance = t;
  hit.point = origin + t * dir;
  return hit;
}

}  // namespace

std::optional<RayHit> RayCaster::FirstHit(const Eigen::Vector3d& origin,
                                          const Eigen::Vector3d& direction, double t_min,
                                          double t_max) const {
  const double norm = direction.norm();
  PLUMBLINE_CHECK(norm > 0 && std::isfinite(norm) && origin.allFinite(),
                  "ray needs a finite origin and a non-zero direction");
  if (!(t_max > t_min)) return std::nullopt;
  const Eigen::Vector3d dir = direction / norm;
  const Eigen::Vector3d org = origin - impl_->offset;
  // Embree works in float and asserts on non-finite rays: far outside float range nothing is hit.
  if (!FitsFloat(org)) return std::nullopt;

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  FillRay(org, dir, t_min, t_max, &rh);
  rtcIntersect1(impl_->scene, &context, &rh);
  return ExactHit(model_, rh, origin, dir);
}

void RayCaster::FirstHits(const Eigen::Vector3d& origin,
                          std::span<const Eigen::Vector3d> directions,
                          std::span<std::optional<RayHit>> hits) const {
  PLUMBLINE_CHECK(hits.size() == directions.size(), "one hit slot per ray");
  PLUMBLINE_CHECK(origin.allFinite(), "ray needs a finite origin and a non-zero direction");
  const Eigen::Vector3d org = origin - impl_->offset;
  if (directions.empty()) return;
  if (!FitsFloat(org)) {
    std::fill(hits.begin(), hits.end(), std::nullopt);
    return;
  }
  // One buffer per thread, reused: a row of a keyframe is up to ~20k rays (4K, or 2x2 samples).
  thread_local std::vector<RTCRayHit> stream;
  thread_local std::vector<Eigen::Vector3d> unit;
  stream.resize(directions.size());
  unit.resize(directions.size());
  for (std::size_t i = 0; i < directions.size(); ++i) {
    const double norm = directions[i].norm();
    PLUMBLINE_CHECK(norm > 0 && std::isfinite(norm),
                    "ray needs a finite origin and a non-zero direction");
    unit[i] = directions[i] / norm;
    FillRay(org, unit[i], 0.0, 1e30, &stream[i]);
  }
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  // Rays of one view from one centre are coherent: Embree then traces them in packets.
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcIntersect1M(impl_->scene, &context, stream.data(), static_cast<unsigned>(stream.size()),
                 sizeof(RTCRayHit));
  for (std::size_t i = 0; i < directions.size(); ++i)
    hits[i] = ExactHit(model_, stream[i], origin, unit[i]);
}

bool RayCaster::Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                         double t_min, double t_max) const {
  const double norm = direction.norm();
  PLUMBLINE_CHECK(norm > 0 && std::isfinite(norm) && origin.allFinite(),
                  "ray needs a finite origin and a non-zero direction");
  if (!(t_max > t_min)) return false;
  const Eigen::Vector3d dir = direction / norm;
  const Eigen::Vector3d org = origin - impl_->offset;
  if (!FitsFloat(org)) return false;

  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRay ray;
  FillRay(org, dir, t_min, t_max, &ray);
  rtcOccluded1(impl_->scene, &context, &ray);
  // Embree marks an occluded ray by setting tfar to -inf.
  return ray.tfar == -std::numeric_limits<float>::infinity();
}

void RayCaster::OccludedTowards(const Eigen::Vector3d& origin,
                                std::span<const Eigen::Vector3d> targets, double stop_short_m,
                                std::span<bool> occluded) const {
  PLUMBLINE_CHECK(occluded.size() == targets.size(), "one result slot per target");
  PLUMBLINE_CHECK(origin.allFinite(), "ray needs a finite origin");
  std::fill(occluded.begin(), occluded.end(), false);
  const Eigen::Vector3d org = origin - impl_->offset;
  if (!FitsFloat(org)) return;
  thread_local std::vector<RTCRay> stream;
  thread_local std::vector<std::size_t> slot;  // stream index -> target index
  stream.clear();
  slot.clear();
  for (std::size_t i = 0; i < targets.size(); ++i) {
    const Eigen::Vector3d d = targets[i] - origin;
    const double norm = d.norm();
    PLUMBLINE_CHECK(std::isfinite(norm), "ray needs a finite target");
    // As Occluded: an empty segment (the target within stop_short_m, or at the origin) is clear.
    if (!(norm - stop_short_m > 0) || !(norm > 0)) continue;
    RTCRay ray;
    FillRay(org, d / norm, 0.0, norm - stop_short_m, &ray);
    stream.push_back(ray);
    slot.push_back(i);
  }
  if (stream.empty()) return;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  rtcOccluded1M(impl_->scene, &context, stream.data(), static_cast<unsigned>(stream.size()),
                sizeof(RTCRay));
  for (std::size_t r = 0; r < stream.size(); ++r)
    occluded[slot[r]] = stream[r].tfar == -std::numeric_limits<float>::infinity();
}

std::optional<SurfacePoint> RayCaster::Closest(const Eigen::Vector3d& query,
                                               double max_distance) const {
  PLUMBLINE_CHECK(query.allFinite(), "closest-point query needs a finite point");
  if (!(max_distance > 0)) return std::nullopt;
  ClosestQuery q{&model_, query, {}, max_distance};
  const Eigen::Vector3d local = query - impl_->offset;
  if (!FitsFloat(local)) return std::nullopt;
  RTCPointQuery pq;
  pq.x = static_cast<float>(local.x());
  pq.y = static_cast<float>(local.y());
  pq.z = static_cast<float>(local.z());
  pq.time = 0.f;
  pq.radius = ClampToFloat(max_distance);
  RTCPointQueryContext context;
  rtcInitPointQueryContext(&context);
  rtcPointQuery(impl_->scene, &pq, &context, ClosestPointCallback, &q);
  if (q.best.element < 0) return std::nullopt;
  return q.best;
}

}  // namespace plumbline
