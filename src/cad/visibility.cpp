#include "plumbline/cad/visibility.hpp"

#include <string>

namespace plumbline {

KeyframeView::KeyframeView(const Rigid3d& cam_from_cad_in, const Camera& camera_in,
                           const ImageProjector* projector_in)
    : cam_from_cad(cam_from_cad_in),
      centre(cam_from_cad_in.Center()),
      camera(&camera_in),
      projector(projector_in) {}

KeyframeView::KeyframeView(const Eigen::Matrix3d& R, const Eigen::Vector3d& t,
                           const Eigen::Vector3d& centre_in, const Camera& camera_in,
                           const ImageProjector* projector_in)
    : cam_from_cad(Eigen::Quaterniond(R), t),
      centre(centre_in),
      camera(&camera_in),
      projector(projector_in),
      R_(R) {}

Status VisibilityOptions::Check() const {
  auto bad = [](const std::string& what) { return Status(Error{"visibility options: " + what}); };
  if (!std::isfinite(margin_px)) return bad("margin_px is not finite");
  if (!std::isfinite(occlusion_margin_m) || occlusion_margin_m < 0)
    return bad("occlusion_margin_m must be a finite distance of 0 m or more");
  if (!std::isfinite(min_cos_grazing) || min_cos_grazing < 0 || min_cos_grazing > 1)
    return bad("min_cos_grazing must be a cosine in [0, 1]");
  return Ok{};
}

bool FacesView(const KeyframeView& view, const Eigen::Vector3d& p_in_cad,
               const Eigen::Vector3d& normal_in_cad, const VisibilityOptions& options) {
  const Eigen::Vector3d to_camera = view.centre - p_in_cad;
  return !(to_camera.dot(normal_in_cad) < options.min_cos_grazing * to_camera.norm());
}

VisibilityResult ProjectIntoView(const KeyframeView& view, const Eigen::Vector3d& p_in_cad,
                                 const VisibilityOptions& options) {
  const Eigen::Vector3d p_in_cam = view.InCamera(p_in_cad);
  VisibilityResult r;
  if (options.guard_field_of_view) {
    PLUMBLINE_CHECK(view.projector, "the guarded projection needs the view's ImageProjector");
    const auto px = view.projector->Project(p_in_cam, options.margin_px);
    if (!px) {
      r.why = p_in_cam.z() > 0 ? Visible::kOutside : Visible::kBehind;
      return r;
    }
    r.pixel = *px;
    return r;
  }
  const auto px = view.camera->Project(p_in_cam);
  if (!px) {
    r.why = Visible::kBehind;
    return r;
  }
  // Camera::IsInside shrunk by the margin (with margin 0 exactly IsInside).
  const double m = options.margin_px;
  const Camera& c = *view.camera;
  if (!(px->x() >= m - 0.5 && px->y() >= m - 0.5 && px->x() < c.width - 0.5 - m &&
        px->y() < c.height - 0.5 - m)) {
    r.why = Visible::kOutside;
    return r;
  }
  r.pixel = *px;
  return r;
}

bool Unoccluded(const RayCaster& scene, const KeyframeView& view, const Eigen::Vector3d& p_in_cad,
                const VisibilityOptions& options) {
  const Eigen::Vector3d d = p_in_cad - view.centre;
  return !scene.Occluded(view.centre, d, 0.0, d.norm() - options.occlusion_margin_m);
}

VisibilityResult Visibility(const RayCaster& scene, const KeyframeView& view,
                            const Eigen::Vector3d& p_in_cad,
                            const std::optional<Eigen::Vector3d>& normal_in_cad,
                            const VisibilityOptions& options) {
  if (normal_in_cad && !FacesView(view, p_in_cad, *normal_in_cad, options)) {
    VisibilityResult r;
    r.why = Visible::kGrazing;
    return r;
  }
  VisibilityResult r = ProjectIntoView(view, p_in_cad, options);
  if (r.why == Visible::kYes && !Unoccluded(scene, view, p_in_cad, options))
    r.why = Visible::kOccluded;
  return r;
}

}  // namespace plumbline
