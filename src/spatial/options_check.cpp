// QueryOptions::Check(). RankViews gives meaning to every top_k and max_evaluations (a negative
// top_k ranks every view, a max_evaluations of 0 or less evaluates without a cap: the keyframe
// check asks for both), so only the face sampling and the image margin can be wrong.
#include "plumbline/spatial/query.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

namespace rule = option_rules;

Status QueryOptions::Check() const {
  return rule::FirstError({
      rule::CountAtLeast("samples_per_side", samples_per_side, 2),  // the grid includes the corners
      // Negative: a band that far outside the image counts too.
      rule::Finite("image_margin_px", image_margin_px),
  });
}

}  // namespace plumbline
