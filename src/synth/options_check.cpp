// Options::Check() of the site generator.
#include "plumbline/synth/renderer.hpp"
#include "plumbline/synth/site.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

namespace rule = option_rules;

Status RenderOptions::Check() const {
  return rule::FirstError({rule::CountAtLeast("supersample", supersample, 1),
                           rule::CountAtLeast("threads", threads, 0)});  // 0 = all hardware threads
}

Status SynthOptions::Check() const { return rule::CountAtLeast("threads", threads, 0); }

}  // namespace plumbline
