// PlaneFitOptions check themselves, and FitPlanes refuses options that fail.
#include <gtest/gtest.h>

#include "../common/option_check_cases.hpp"
#include "plumbline/planes/plane_fit.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

TEST(PlaneFitOptionsCheck, DefaultsPass) { EXPECT_EQ(CheckMessage(PlaneFitOptions{}), ""); }

TEST(PlaneFitOptionsCheck, EachRuleRefusesABadValue) {
  ExpectEachRefused<PlaneFitOptions>({
      {[](auto& o) { o.distance_threshold_m = 0; }, "distance_threshold_m"},
      {[](auto& o) { o.distance_threshold_m = kNan; }, "distance_threshold_m"},
      {[](auto& o) { o.max_iterations = 0; }, "max_iterations"},
      {[](auto& o) { o.confidence = 1; }, "confidence"},
      {[](auto& o) { o.confidence = 0; }, "confidence"},
      {[](auto& o) { o.min_inliers = 2; }, "min_inliers"},
      {[](auto& o) { o.max_planes = -1; }, "max_planes"},
      {[](auto& o) { o.cluster_tolerance_m = -1; }, "cluster_tolerance_m"},
      {[](auto& o) { o.threads = -1; }, "threads"},
  });
}

TEST(PlaneFitOptionsCheck, FitPlanesThrowsTheMessage) {
  // FitPlanes' options out of range are a precondition (plane_fit.hpp): they throw.
  PlaneFitOptions o;
  o.confidence = 1;
  const std::string thrown =
      check_test::PreconditionMessage([&] { (void)FitPlanes({Eigen::Vector3d::Zero()}, o); });
  EXPECT_NE(thrown.find("confidence must be in (0, 1) (got 1)"), std::string::npos) << thrown;
}

}  // namespace
}  // namespace plumbline
