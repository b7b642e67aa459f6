// "Can keyframe k see point p": the one visibility test of the core (shared/STYLE.md, turn 2
// review). It sits beside the ray caster so that every module above cad, synth included, uses it.
//
// A point p (CAD frame, metres) is visible from a keyframe when, tested in this order:
//   1. with a surface normal: the surface faces the camera no more obliquely than min_cos_grazing;
//   2. p is in front of the camera and projects (lens distortion included) at least margin_px
//      inside the image;
//   3. no CAD surface lies on the ray from the camera centre to p, up to occlusion_margin_m short
//      of p.
// Each stage is also a function of its own, for callers that score views between the stages (the
// texture's best view first, then one occlusion ray).
#pragma once

#include <cmath>
#include <numbers>
#include <optional>

#include <Eigen/Core>

#include "plumbline/cad/ray_caster.hpp"
#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/image_projector.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

// A keyframe as the visibility test sees it: its pose, its centre (computed once) and its camera.
struct KeyframeView {
  // From a pose: points move into the camera frame as cam_from_cad * p. `projector`, of the same
  // camera, is needed by the guarded projection only (VisibilityOptions::guard_field_of_view);
  // build it once per camera, its construction undistorts the image corners.
  KeyframeView(const Rigid3d& cam_from_cad, const Camera& camera,
               const ImageProjector* projector = nullptr);
  // From a pose already expanded to its rotation matrix (the spatial database's per-keyframe
  // geometry): points move as R p + t, bit for bit as the loops that precompute R always did (the
  // quaternion product rounds differently).
  KeyframeView(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, const Eigen::Vector3d& centre,
               const Camera& camera, const ImageProjector* projector = nullptr);

  // p (CAD frame) in the camera frame.
  Eigen::Vector3d InCamera(const Eigen::Vector3d& p_in_cad) const {
    return R_ ? Eigen::Vector3d(*R_ * p_in_cad + cam_from_cad.translation)
              : cam_from_cad * p_in_cad;
  }

  Rigid3d cam_from_cad;
  Eigen::Vector3d centre;  // the camera centre in the CAD frame, metres
  const Camera* camera = nullptr;
  const ImageProjector* projector = nullptr;

 private:
  std::optional<Eigen::Matrix3d> R_;  // cam_from_cad's rotation, when built from a matrix
};

// The margins of the test. Every caller names the ones it uses (docs: the table of call sites).
struct VisibilityOptions {
  // How far inside the image the projection must fall, pixels; the image spans [-0.5, width - 0.5)
  // x [-0.5, height - 0.5) (pixel centres at integers). Negative: a band that far outside the
  // image counts too (view alignment's far-reaching footprints).
  double margin_px = 0;
  // The occlusion ray stops this short of the point, metres, so that the point's own surface (and
  // the frame of a window whose corner is tested) does not hide it.
  double occlusion_margin_m = 0.02;
  // With a normal: the least cosine between the surface normal and the direction to the camera
  // centre (cos 80 deg: a view more oblique than 80 degrees sees the surface too foreshortened).
  double min_cos_grazing = std::cos(80 * std::numbers::pi / 180);
  // Project through the camera's ImageProjector, which rejects points far outside the field of
  // view before the distortion polynomial can fold them back into the image (its image test
  // includes the far edge, width - 0.5 - margin_px); false: Camera::Project and the half-open
  // image above. The view must then carry a projector.
  bool guard_field_of_view = true;

  // Ok, or which value is out of range: margins finite, the occlusion margin not negative, the
  // cosine in [0, 1] (a surface seen from behind is never visible).
  Status Check() const;
};

// Why a point is or is not visible, the first test that failed (in the order of the file comment).
enum class Visible { kYes, kBehind, kOutside, kGrazing, kOccluded };

struct VisibilityResult {
  Visible why = Visible::kYes;
  // The distorted pixel of p; set when the projection passed (kYes, kOccluded).
  Eigen::Vector2d pixel = Eigen::Vector2d::Zero();

  bool visible() const { return why == Visible::kYes; }
};

// Stage 1: whether the surface through p with unit outward normal n faces the camera at least as
// squarely as options.min_cos_grazing: (centre - p) . n >= min_cos_grazing * |centre - p|.
bool FacesView(const KeyframeView& view, const Eigen::Vector3d& p_in_cad,
               const Eigen::Vector3d& normal_in_cad, const VisibilityOptions& options);

// Stage 2: where p falls in the keyframe's image: kYes with its pixel, kBehind (not in front of
// the camera) or kOutside (outside the guarded field of view, or not margin_px inside the image).
VisibilityResult ProjectIntoView(const KeyframeView& view, const Eigen::Vector3d& p_in_cad,
                                 const VisibilityOptions& options);

// Stage 3: true when no CAD surface lies on the ray from the camera centre to p, up to
// options.occlusion_margin_m short of p.
bool Unoccluded(const RayCaster& scene, const KeyframeView& view, const Eigen::Vector3d& p_in_cad,
                const VisibilityOptions& options);

// The three stages; stage 1 only with a normal. The options are not checked here, point by point:
// check them once where they are made from user input.
VisibilityResult Visibility(const RayCaster& scene, const KeyframeView& view,
                            const Eigen::Vector3d& p_in_cad,
                            const std::optional<Eigen::Vector3d>& normal_in_cad,
                            const VisibilityOptions& options);

}  // namespace plumbline
