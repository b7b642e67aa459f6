// A project registered from its inputs, the one way every path does it (issue 13): the CLI's
// `register` (a site folder or a project made by `plumbline new`) and `eval paper`, the window's
// wizard, the tests. RegisterMap (paper sections 5.1-5.2 and the refinement), the registration
// applied to the project, every keyframe checked against the model and the map registered again
// without the keyframes the check excluded (metric/keyframe_relocalise.hpp), then, if asked, the
// planes fitted (paper section 5.3).
#pragma once

#include <filesystem>
#include <string>

#include "plumbline/cad/cad_model.hpp"
#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/metric/keyframe_check.hpp"
#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// The record a project keeps of a registration: the typed fields from the report, and the report
// as JSON (RegistrationReportJson) for the engineer.
RegistrationRecord RecordOfRegistration(const RegistrationReport& report);

struct RegisterProjectOptions {
  RegistrationOptions registration;
  // Check every keyframe against the model after registering (`plumbline register --no-check`
  // turns it off), with these options; trusted_keyframes are set to the clicked keyframe and its
  // partner.
  bool check_keyframes = true;
  KeyframeCheckOptions check;
  bool fit_planes = false;  // FitProjectPlanes after the check, as `plumbline planes` does

  Status Check() const;
};

struct RegisterProjectReport {
  // The final registration: after a registration again without excluded keyframes, that one.
  RegistrationReport registration;
  bool checked = false;
  ModelCheckReport check;  // when checked; check.error: the check could not run (an image)
  bool success() const { return registration.success; }
};

// Registers `project` (its map; registered or not) to `cad` from `clicks`, reading the keyframes
// from `images_dir` (usable as it is: the project's stored images_dir may be relative to a file
// not yet written). On success the project holds the registration, the CAD-frame poses and points,
// the keyframe checks and (fit_planes) the planes; the previous registration's planes are
// cleared. On failure (report.registration.success false, its message says why) the project is
// unchanged.
RegisterProjectReport RegisterProject(ProjectData& project, const CadModel& cad,
                                      const RayCaster& scene, const RegistrationClicks& clicks,
                                      const std::filesystem::path& images_dir,
                                      const RegisterProjectOptions& options = {});

}  // namespace plumbline
