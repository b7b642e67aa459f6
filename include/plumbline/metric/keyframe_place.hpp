// Placing keyframes the check excluded by clicks of their own (issue 12, items 4 and 6). Where the
// model cannot tell which of a repeated facade's walls an excluded group shows (COLMAP glued the
// sample preset's east facade onto the south one), or a split reconstruction's other part has no
// frame in common with the registered one, the engineer clicks four corners in one of its images,
// as for the first registration. The group — the excluded keyframes connected to the clicked one
// through shared map points: one SfM component, right relative to itself — is registered on its
// own (RegisterMap on its part of the map: P3P, NCC into a second keyframe of the group, Horn, the
// refinement against the model on its own points), its keyframes and points moved into the CAD
// frame by that similarity, and checked against the model again. A group the check still
// excludes is refused: the project is left as it was.
#pragma once

#include <string>
#include <vector>

#include "plumbline/metric/keyframe_check.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct PlaceOptions {
  RegistrationOptions registration;  // method "refined" by default, as for the first registration
  KeyframeCheckOptions check;        // trusted keyframes are filled in from the project

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct PlaceReport {
  bool success = false;
  std::string message;                  // why not, for the user
  std::vector<std::int64_t> keyframes;  // the group placed (or that would have been)
  int points_moved = 0;                 // its own points, now in the CAD frame of its placement
  RegistrationReport registration;      // of the group's part of the map
  std::map<std::string, int> counts;    // of the whole project, by state, after
};

// `project`: registered and checked (keyframe_checks), images_dir usable as it is; `cad` its model
// and `scene` its BVH. On success the group's keyframe_cam_from_cad, its own point_in_cad and its
// keyframe_checks (state "relocalised", the reason naming the clicks) are replaced; on failure
// `project` is unchanged.
PlaceReport PlaceByClicks(ProjectData& project, const CadModel& cad, const RayCaster& scene,
                          const RegistrationClicks& clicks, const PlaceOptions& options = {});

// The keyframes the registration trusts (its clicked and second keyframes), from its stored report.
std::vector<std::int64_t> RegistrationKeyframes(const RegistrationRecord& registration);

}  // namespace plumbline
