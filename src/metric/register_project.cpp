#include "plumbline/metric/register_project.hpp"

#include <utility>

#include "plumbline/spatial/project_planes.hpp"

namespace plumbline {

RegistrationRecord RecordOfRegistration(const RegistrationReport& report) {
  RegistrationRecord r;
  r.method = report.method;
  r.cad_from_map = report.cad_from_map;
  if (report.refine.success) {
    r.scale_sigma_rel = report.refine.scale_sigma_rel;
    r.rotation_sigma_deg = report.refine.rotation_sigma_deg;
    r.translation_sigma_m = report.refine.translation_sigma_m;
  }
  r.keyframe0 = report.keyframe0;
  r.keyframe1 = report.keyframe1;
  r.report_json = RegistrationReportJson(report);
  return r;
}

Status RegisterProjectOptions::Check() const {
  if (registration.method != "paper" && registration.method != "refined")
    return Error{"the registration method must be paper or refined, not '" + registration.method +
                 "'"};
  if (Status s = registration.Check(); !s) return Error{"registration." + s.error().message};
  if (Status s = check.Check(); !s && check_keyframes) return s;
  return Ok{};
}

RegisterProjectReport RegisterProject(ProjectData& project, const CadModel& cad,
                                      const RayCaster& scene, const RegistrationClicks& clicks,
                                      const std::filesystem::path& images_dir,
                                      const RegisterProjectOptions& options) {
  RegisterProjectReport out;
  if (Status s = options.Check(); !s) {
    out.registration.message = s.error().message;
    return out;
  }
  const RegistrationInput input{&project.map, &scene, images_dir, clicks};
  out.registration = RegisterMap(input, options.registration);
  if (!out.registration.success) return out;
  project.registration = RecordOfRegistration(out.registration);
  ApplyRegistration(project);
  // Planes were fitted in the old CAD frame; measurements stay (same keyframe and pixels).
  project.planes.clear();
  project.point_plane.clear();
  if (options.check_keyframes) {
    // The check reads the keyframe images through project.images_dir.
    const std::string stored_images_dir = std::exchange(project.images_dir, images_dir.string());
    KeyframeCheckOptions check = options.check;
    // The clicked keyframe and its partner are right by construction: trust starts there.
    check.trusted_keyframes = {out.registration.keyframe0, out.registration.keyframe1};
    out.check = CheckAgainstModel(project, cad, check, {&input, options.registration});
    project.images_dir = stored_images_dir;
    out.checked = true;
    if (out.check.registered_again) out.registration = out.check.registration;
  }
  if (options.fit_planes) FitProjectPlanes(&project);
  return out;
}

}  // namespace plumbline
