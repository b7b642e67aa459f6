#include "plumbline/report/snapshot_camera.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "plumbline/util/option_rules.hpp"

namespace plumbline {
namespace {

constexpr double kDeg = std::numbers::pi / 180;
// BCF 2.1's FieldOfView range (visinfo.xsd).
constexpr double kMinFov21 = 45, kMaxFov21 = 60;

// Whether the centred normalised rectangle [-a, a] x [-b, b] lies inside the photo: its boundary,
// sampled, distorts to pixels inside the image.
bool InsidePhoto(const Camera& camera, double a, double b) {
  constexpr int kSamples = 64;
  for (int i = 0; i <= kSamples; ++i) {
    const double s = -1 + 2.0 * i / kSamples;
    for (const Eigen::Vector2d& xy : {Eigen::Vector2d(s * a, -b), Eigen::Vector2d(s * a, b),
                                      Eigen::Vector2d(-a, s * b), Eigen::Vector2d(a, s * b)}) {
      const auto pixel = camera.Project(Eigen::Vector3d(xy.x(), xy.y(), 1));
      if (!pixel || !camera.IsInside(*pixel)) return false;
    }
  }
  return true;
}

// The largest centred rectangle of the photo's pinhole proportions inside the undistorted photo,
// as normalised half-extents (bisection on its scale).
Eigen::Vector2d CentredHalfExtents(const Camera& camera) {
  const double a0 = std::min(camera.cx + 0.5, camera.width - 0.5 - camera.cx) / camera.fx;
  const double b0 = std::min(camera.cy + 0.5, camera.height - 0.5 - camera.cy) / camera.fy;
  double lo = 0, hi = 1.5;
  for (int i = 0; i < 40; ++i) {
    const double mid = (lo + hi) / 2;
    (InsidePhoto(camera, mid * a0, mid * b0) ? lo : hi) = mid;
  }
  return {lo * a0, lo * b0};
}

SnapshotView Lay(const Eigen::Vector2d& half, double focal_px, BcfVersion version) {
  SnapshotView v;
  v.focal_px = focal_px;
  const int photo_w = std::max(1, static_cast<int>(std::floor(2 * half.x() * focal_px)));
  int photo_h = std::max(1, static_cast<int>(std::floor(2 * half.y() * focal_px)));
  v.width = photo_w;
  v.height = photo_h;
  if (version == BcfVersion::k2_1) {
    const double fov = 2 * std::atan(photo_h / (2 * focal_px)) / kDeg;
    if (fov < kMinFov21) {
      v.height = static_cast<int>(std::ceil(2 * focal_px * std::tan(kMinFov21 / 2 * kDeg)));
      if ((v.height - photo_h) % 2) ++v.height;  // equal padding above and below: still centred
      v.padded = true;
    } else if (fov > kMaxFov21) {
      v.height = static_cast<int>(std::floor(2 * focal_px * std::tan(kMaxFov21 / 2 * kDeg)));
      if ((photo_h - v.height) % 2) --v.height;
      photo_h = v.height;
      v.cropped = true;
    }
  }
  v.photo_x0 = 0;
  v.photo_x1 = photo_w;
  v.photo_y0 = (v.height - photo_h) / 2;
  v.photo_y1 = v.photo_y0 + photo_h;
  return v;
}

}  // namespace

Status SnapshotOptions::Check() const {
  return option_rules::FirstError(
      {option_rules::CountAtLeast("max_long_side_px", max_long_side_px, 16)});
}

double SnapshotView::VerticalFovDeg() const {
  return 2 * std::atan(height / (2 * focal_px)) / kDeg;
}

Eigen::Vector2d SnapshotView::Pixel(const Eigen::Vector3d& p_in_cam) const {
  return Centre() + focal_px * p_in_cam.head<2>() / p_in_cam.z();
}

Result<SnapshotView> PlanSnapshot(const Camera& camera, const SnapshotOptions& options) {
  if (Status s = options.Check(); !s) return s.error();
  if (const std::string why = camera.Validate(); !why.empty())
    return Error{"camera " + std::to_string(camera.id) + ": " + why};
  const Eigen::Vector2d half = CentredHalfExtents(camera);
  if (half.minCoeff() <= 0)
    return Error{"camera " + std::to_string(camera.id) +
                 ": no centred part of the image survives undistortion"};
  // Square pixels at the photo's vertical focal length, then scaled to the long-side limit
  // (twice: padding can change which side is long).
  double focal_px = camera.fy;
  SnapshotView v = Lay(half, focal_px, options.version);
  for (int i = 0; i < 2; ++i) {
    const int long_side = std::max(v.width, v.height);
    if (long_side <= options.max_long_side_px) break;
    focal_px *= options.max_long_side_px / static_cast<double>(long_side) * (1 - 1e-9);
    v = Lay(half, focal_px, options.version);
  }
  return v;
}

Eigen::Vector2d SnapshotPixelOfPhotoPixel(const Camera& camera, const SnapshotView& view,
                                          const Eigen::Vector2d& photo_pixel) {
  const Eigen::Vector2d xy = camera.NormalizedFromPixel(photo_pixel);
  return view.Pixel(Eigen::Vector3d(xy.x(), xy.y(), 1));
}

BcfPerspectiveCamera BcfCameraOf(const Rigid3d& cam_from_cad, const Eigen::Matrix3d& ifc_from_cad,
                                 const SnapshotView& view) {
  const Eigen::Matrix3d cad_from_cam = cam_from_cad.R().transpose();
  BcfPerspectiveCamera c;
  c.viewpoint = ifc_from_cad * (-(cad_from_cam * cam_from_cad.translation));
  c.direction = ifc_from_cad * cad_from_cam.col(2);  // the camera looks along +z
  c.up = ifc_from_cad * -cad_from_cam.col(1);        // image rows grow along +y: up is -y
  c.field_of_view_deg = view.VerticalFovDeg();
  c.aspect_ratio = static_cast<double>(view.width) / view.height;
  return c;
}

std::optional<Eigen::Vector2d> ProjectThroughBcf(const BcfPerspectiveCamera& camera, int width,
                                                 int height, const Eigen::Vector3d& p_in_ifc) {
  const Eigen::Vector3d forward = camera.direction.normalized();
  const Eigen::Vector3d up = (camera.up - camera.up.dot(forward) * forward).normalized();
  const Eigen::Vector3d right = forward.cross(up);
  const Eigen::Vector3d d = p_in_ifc - camera.viewpoint;
  const double z = d.dot(forward);
  if (z <= 0) return std::nullopt;
  const double f = height / 2.0 / std::tan(camera.field_of_view_deg / 2 * kDeg);
  return Eigen::Vector2d((width - 1) / 2.0 + f * d.dot(right) / z,
                         (height - 1) / 2.0 - f * d.dot(up) / z);
}

}  // namespace plumbline

namespace plumbline {

BcfPerspectiveCamera BcfCameraLookingAt(const Eigen::AlignedBox3d& box,
                                        const Eigen::Vector3d& model_centre,
                                        double field_of_view_deg, double aspect_ratio) {
  const Eigen::Vector3d centre = box.center(), size = box.sizes();
  // The element faces across its thinner horizontal extent, outwards from the model's centre.
  Eigen::Vector3d normal =
      size.x() < size.y() ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  if (normal.dot(centre - model_centre) < 0) normal = -normal;
  const double half_fov = field_of_view_deg / 2 * std::numbers::pi / 180;
  const double extent = std::max({size.z(), size.x() / aspect_ratio, size.y() / aspect_ratio});
  // Half the field's height covers the element: distance = extent / tan(half fov).
  const double distance = std::max(extent, 0.1) / std::tan(half_fov) + size.head<2>().minCoeff();
  BcfPerspectiveCamera c;
  c.viewpoint = centre + distance * normal;
  c.direction = -normal;
  c.up = Eigen::Vector3d::UnitZ();
  c.field_of_view_deg = field_of_view_deg;
  c.aspect_ratio = aspect_ratio;
  return c;
}

}  // namespace plumbline
