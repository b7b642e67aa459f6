#include "check_keyframes.hpp"

#include <cstdio>
#include <map>

#include "plumbline/metric/keyframe_check.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/project/project_paths.hpp"

namespace plumbline::cli {

namespace fs = std::filesystem;
using nlohmann::json;

// Every keyframe checked against the model through its new pose (metric/keyframe_check.hpp);
// the verdicts go into the project, a summary into the output.
json CheckKeyframesInto(ProjectData& project, const CadModel& cad, const fs::path& project_file,
                        RegistrationReport& registration, const RegistrationAgain& again) {
  ProjectData resolved = project;  // images as stored are relative to the project file
  resolved.images_dir = ResolveInputPath(project.images_dir, project_file).string();
  KeyframeCheckOptions options;
  // The clicked keyframe and its partner are right by construction: trust starts there.
  options.trusted_keyframes = {registration.keyframe0, registration.keyframe1};
  options.progress = [](int done, int total) {
    if (done == total || done % 25 == 0) std::fprintf(stderr, "plumbline: keyframes checked %d/%d\n", done, total);
  };
  const ModelCheckReport r = CheckAgainstModel(resolved, cad, options, again);
  if (!r.error.empty()) return {{"error", r.error}};
  if (r.registered_again) {
    registration = r.registration;
    project.registration = resolved.registration;
  }
  json runs = json::array();
  for (const RunRelocalisation& run : r.relocalise.runs)
    runs.push_back({{"keyframes", run.keyframes.size()},
                    {"first", run.keyframes.front()},
                    {"relocalised", run.relocalised},
                    {"hypotheses", run.hypotheses},
                    {"score", run.score},
                    {"runner_up", run.runner_up},
                    {"reason", run.reason}});
  project.keyframe_checks = resolved.keyframe_checks;
  project.keyframe_cam_from_cad = resolved.keyframe_cam_from_cad;
  project.point_in_cad = resolved.point_in_cad;
  json changed = json::array();
  for (std::size_t k = 0; k < project.keyframe_checks.size(); ++k) {
    const KeyframeCheck& c = project.keyframe_checks[k];
    if (c.state == "excluded" || c.state == "relocalised")
      changed.push_back({{"keyframe", c.keyframe_id}, {"image", project.map.keyframes[k].image},
                         {"state", c.state}, {"reason", c.reason}});
  }
  json out = r.counts;
  out["changed_keyframes"] = changed;
  out["relocalised_runs"] = runs;
  if (!r.relocalise.error.empty()) out["relocalise_error"] = r.relocalise.error;
  if (r.registered_again) out["registered_again_without_excluded"] = r.registered_again_without;
  out["view_pairs"] = {{"compared", r.check.pairs_compared}, {"agreeing", r.check.pairs_agreeing},
                       {"disagreeing", r.check.pairs_disagreeing}};
  return out;
}

}  // namespace plumbline::cli
