// PlaneFitOptions::Check(): the ranges FitPlanes needs (it throws on a value outside them).
#include "plumbline/planes/plane_fit.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

namespace rule = option_rules;

Status PlaneFitOptions::Check() const {
  return rule::FirstError({
      rule::Positive("distance_threshold_m", distance_threshold_m),
      rule::CountAtLeast("max_iterations", max_iterations, 1),
      // A confidence of 1 would ask RANSAC for infinitely many triples, 0 for none.
      rule::InOpenRange("confidence", confidence, 0, 1),
      rule::CountAtLeast("min_inliers", min_inliers, 3),  // a plane needs three points
      rule::CountAtLeast("max_planes", max_planes, 0),
      rule::Positive("cluster_tolerance_m", cluster_tolerance_m),
      rule::CountAtLeast("threads", threads, 0),  // 0 = all hardware threads
  });
}

}  // namespace plumbline
