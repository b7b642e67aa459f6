// Plane fitting of the aligned map (paper section 5.3): sequential RANSAC with voting — random
// triples (collinear or coincident ones rejected) vote with the points within a distance of their
// plane, the best plane is refined by least squares, its points are removed, and the search repeats
// on the rest; points no plane takes are outliers. Beyond the paper: coplanar but disjoint patches
// are split by Euclidean clustering, and the voting runs on several threads.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plumbline/util/result.hpp"

namespace plumbline {

struct Plane {
  // n . x + d = 0 with |n| = 1 (the paper's a x + b y + c z + d = 0), in the points' frame.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
  double offset = 0;
  std::vector<int> inliers;  // indices into the input points
  Eigen::AlignedBox3d bounds;
  double rms_m = 0;  // of the inliers' distances after the least-squares refinement
};

struct PlaneFitOptions {
  double distance_threshold_m = 0.03;  // a point votes for a plane within this distance
  int max_iterations = 1000;           // RANSAC triples per plane (adaptive: fewer when confident)
  double confidence = 0.999;
  int min_inliers = 100;  // smaller planes (after clustering) are not planes
  int max_planes = 64;
  double cluster_tolerance_m = 0.5;  // Euclidean clustering of a plane's inliers
  int threads = 0;                   // 0 = all hardware threads
  std::uint64_t seed = 1;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct PlaneFitReport {
  std::vector<Plane> planes;     // largest first
  std::vector<int> point_plane;  // per input point: index into planes, or -1 (outlier)
  int outliers = 0;
  double seconds = 0;
  std::string message;
};

// Fits planes to `points` (any frame, metres) by the sequential RANSAC above; method and measured
// speed in docs/planes.md. Each plane is one connected patch (voters split by single-linkage
// clustering at cluster_tolerance_m in the plane); patches below min_inliers, and line-like
// patches, become outliers (not returned to the search: their points lie on a plane already found
// and would only be proposed again). Normals point so that their largest component is positive.
// Non-finite points are outliers. The result depends on the seed only: it is bit-identical for any
// thread count. Empty, too small or collinear input gives no planes (report.message says why);
// options out of range throw std::logic_error.
PlaneFitReport FitPlanes(const std::vector<Eigen::Vector3d>& points,
                         const PlaneFitOptions& options = {});

}  // namespace plumbline
