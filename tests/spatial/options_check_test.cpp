// QueryOptions check themselves.
#include <gtest/gtest.h>

#include "../common/option_check_cases.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

TEST(QueryOptionsCheck, DefaultsAndTheSpecialValuesInUsePass) {
  EXPECT_EQ(CheckMessage(QueryOptions{}), "");
  QueryOptions all;  // as the keyframe check ranks every view of a window
  all.top_k = -1;
  all.max_evaluations = 0;
  EXPECT_EQ(CheckMessage(all), "");
  QueryOptions o;
  o.top_k = 0;             // no views, only the element
  o.image_margin_px = -3;  // a band outside the image counts
  EXPECT_EQ(CheckMessage(o), "");
}

TEST(QueryOptionsCheck, EachRuleRefusesABadValue) {
  QueryOptions o;
  o.samples_per_side = 1;
  EXPECT_EQ(CheckMessage(o), "samples_per_side must be >= 2 (got 1)");
  ExpectEachRefused<QueryOptions>({
      {[](auto& o) { o.image_margin_px = kInf; }, "image_margin_px"},
      {[](auto& o) { o.image_margin_px = kNan; }, "image_margin_px"},
  });
}

}  // namespace
}  // namespace plumbline
