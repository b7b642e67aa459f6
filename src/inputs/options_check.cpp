// Options::Check() of the inputs module (ColmapOptions::Check lives in colmap_mapper.cpp,
// VideoFramesOptions::Check in video_frames.cpp).
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/subprocess.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

namespace rule = option_rules;

Status InputCheckOptions::Check() const {
  return rule::CountAtLeast("list_missing", list_missing, 0);
}

Status SubprocessOptions::Check() const {
  if (argv.empty()) return Error{"argv must name the program (it is empty)"};
  return rule::FirstError({
      rule::NotEmpty("argv[0]", argv[0]),
      rule::CountAtLeast("poll_ms", poll_ms, 1),  // 0 would spin
      rule::CountAtLeast("kill_after_ms", kill_after_ms, 0),
  });
}

}  // namespace plumbline
