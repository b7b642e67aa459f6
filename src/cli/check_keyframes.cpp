#include "check_keyframes.hpp"

#include <cstdio>

namespace plumbline::cli {

using nlohmann::json;

KeyframeCheckOptions CheckOptionsWithProgress() {
  KeyframeCheckOptions options;
  options.progress = [](int done, int total) {
    if (done == total || done % 25 == 0)
      std::fprintf(stderr, "plumbline: keyframes checked %d/%d\n", done, total);
  };
  return options;
}

json CheckSummaryJson(const ProjectData& project, const ModelCheckReport& r) {
  if (!r.error.empty()) return {{"error", r.error}};
  json runs = json::array();
  for (const RunRelocalisation& run : r.relocalise.runs)
    runs.push_back({{"keyframes", run.keyframes.size()},
                    {"first", run.keyframes.front()},
                    {"relocalised", run.relocalised},
                    {"hypotheses", run.hypotheses},
                    {"score", run.score},
                    {"runner_up", run.runner_up},
                    {"reason", run.reason}});
  json changed = json::array();
  for (std::size_t k = 0; k < project.keyframe_checks.size(); ++k) {
    const KeyframeCheck& c = project.keyframe_checks[k];
    if (c.state == "excluded" || c.state == "relocalised")
      changed.push_back({{"keyframe", c.keyframe_id},
                         {"image", project.map.keyframes[k].image},
                         {"state", c.state},
                         {"reason", c.reason}});
  }
  json out = r.counts;
  out["changed_keyframes"] = changed;
  out["relocalised_runs"] = runs;
  if (!r.relocalise.error.empty()) out["relocalise_error"] = r.relocalise.error;
  if (r.registered_again) out["registered_again_without_excluded"] = r.registered_again_without;
  out["view_pairs"] = {{"compared", r.check.pairs_compared},
                       {"agreeing", r.check.pairs_agreeing},
                       {"disagreeing", r.check.pairs_disagreeing}};
  return out;
}

}  // namespace plumbline::cli
