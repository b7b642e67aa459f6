// First-hit ray casts and occlusion tests against a CadModel, on an Embree 3 BVH.
// Embree stays inside src/cad/ray_caster.cpp (pimpl). Queries are const and thread-safe.
#pragma once

#include <memory>
#include <optional>
#include <span>

#include <Eigen/Core>

#include "plumbline/cad/cad_model.hpp"

namespace plumbline {

struct RayHit {
  int element = -1;                                  // index into CadModel::elements
  int triangle = -1;                                 // index into that element's triangles
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // CAD frame, metres
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit geometric normal, facing the ray origin
  double distance = 0;  // along the ray, metres (ray direction normalised)
  Eigen::Vector2d barycentric = Eigen::Vector2d::Zero();  // Embree's (u, v) on the triangle
};

// The nearest surface point of the model to a query point.
struct SurfacePoint {
  int element = -1;
  int triangle = -1;
  Eigen::Vector3d point = Eigen::Vector3d::Zero();   // on the triangle, CAD frame
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit face normal of that triangle
  double distance = 0;                               // |query - point|, metres
};

class RayCaster {
 public:
  // Builds the BVH over every element's triangles. The model must outlive the caster.
  explicit RayCaster(const CadModel& model);
  ~RayCaster();
  RayCaster(const RayCaster&) = delete;
  RayCaster& operator=(const RayCaster&) = delete;

  // Nearest hit of origin + t * direction for t in (t_min, t_max); direction need not be unit.
  std::optional<RayHit> FirstHit(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction,
                                 double t_min = 0.0, double t_max = 1e30) const;
  // FirstHit of each direction from one origin (t in (0, 1e30)), traced together as an Embree
  // ray stream, which Embree traces in packets: the rays of a rendered view. In the synthetic
  // renderer Embree's share of the time fell from a third to a twelfth (docs/scale.md).
  // hits.size() must equal directions.size().
  void FirstHits(const Eigen::Vector3d& origin, std::span<const Eigen::Vector3d> directions,
                 std::span<std::optional<RayHit>> hits) const;
  // True when anything lies on the ray for t in (t_min, t_max), with t measured in units of
  // |direction| normalised to 1.
  bool Occluded(const Eigen::Vector3d& origin, const Eigen::Vector3d& direction, double t_min,
                double t_max) const;
  // Occluded(origin, target - origin, 0, |target - origin| - stop_short_m) of each target, traced
  // together as one coherent Embree stream: the occlusion rays from one camera centre to the
  // samples of a face. occluded.size() must equal targets.size().
  void OccludedTowards(const Eigen::Vector3d& origin, std::span<const Eigen::Vector3d> targets,
                       double stop_short_m, std::span<bool> occluded) const;

  // Closest point on any triangle within max_distance of `query` (Embree point query over the
  // BVH), or nullopt when nothing is that close. Used for point-to-surface registration.
  std::optional<SurfacePoint> Closest(const Eigen::Vector3d& query, double max_distance) const;

  const CadModel& model() const { return model_; }

 private:
  struct Impl;
  const CadModel& model_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace plumbline
