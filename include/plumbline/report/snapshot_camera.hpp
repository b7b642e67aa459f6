// The camera a BCF viewpoint carries for a photo (issue 14): the keyframe's pose taken to the IFC
// world frame, and the undistorted, centred pinhole image ("snapshot") that this camera sees.
//
// BCF cameras are ideal pinholes with the principal point at the image centre and one field of
// view, so the keyframe is resampled to such an image: same optical axis and focal length, the
// lens distortion removed, cropped symmetrically to the largest centred rectangle inside the
// undistorted photo. BCF 2.1's schema allows a field of view of 45-60 degrees only: a narrower
// photo is padded (centred, black) out to 45 degrees rather than written with a false angle; a
// wider one is cropped to 60. The angle written is the vertical one (as Solibri reads 2.1; 3.0's
// schema says so and adds AspectRatio).
#pragma once

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "plumbline/bcf/bcf.hpp"
#include "plumbline/geometry/camera.hpp"
#include "plumbline/geometry/rigid3.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct SnapshotOptions {
  int max_long_side_px = 1500;  // the snapshot is scaled down to this (BIMcollab's limit)
  BcfVersion version = BcfVersion::k2_1;
  Status Check() const;
};

// A centred pinhole image: pixel centres at integers, principal point at ((w-1)/2, (h-1)/2).
struct SnapshotView {
  int width = 0, height = 0;
  double focal_px = 0;
  // The part of the snapshot the photo covers (the rest is padding), pixels, [x0, x1) x [y0, y1).
  int photo_x0 = 0, photo_y0 = 0, photo_x1 = 0, photo_y1 = 0;
  bool padded = false, cropped = false;

  double VerticalFovDeg() const;
  Eigen::Vector2d Centre() const { return {(width - 1) / 2.0, (height - 1) / 2.0}; }
  // The snapshot pixel of a point in the camera frame (z forward), or of a normalised ray.
  Eigen::Vector2d Pixel(const Eigen::Vector3d& p_in_cam) const;
};

// The snapshot that shows `camera`'s photo as SnapshotOptions asks. Fails for an invalid camera.
Result<SnapshotView> PlanSnapshot(const Camera& camera, const SnapshotOptions& options);

// Where a pixel of the (distorted) photo lands in the snapshot.
Eigen::Vector2d SnapshotPixelOfPhotoPixel(const Camera& camera, const SnapshotView& view,
                                          const Eigen::Vector2d& photo_pixel);

// The BCF camera of a keyframe with pose cam_from_cad, its centre and axes taken to the IFC world
// frame by ifc_from_cad (a rotation; CAD and IFC both in metres), with the snapshot's field of
// view and aspect ratio.
BcfPerspectiveCamera BcfCameraOf(const Rigid3d& cam_from_cad, const Eigen::Matrix3d& ifc_from_cad,
                                 const SnapshotView& view);

// Where a BCF viewer puts an IFC-frame point on a width x height image of `camera` (pixel centres
// at integers, the principal point at the centre, `camera.field_of_view_deg` vertical). nullopt
// behind the camera. The check that the exported camera is the photo's camera uses this alone.
std::optional<Eigen::Vector2d> ProjectThroughBcf(const BcfPerspectiveCamera& camera, int width,
                                                 int height, const Eigen::Vector3d& p_in_ifc);

}  // namespace plumbline

namespace plumbline {

// A BCF camera for an element without a photo: in front of it (on the side away from the model's
// centre, across its thinnest horizontal extent), level, looking at its centre from where it fills
// about half of `field_of_view_deg`; in the IFC world frame through ifc_from_cad. Up is the IFC
// frame's +Z.
BcfPerspectiveCamera BcfCameraLookingAt(const Eigen::AlignedBox3d& element_box_in_ifc,
                                        const Eigen::Vector3d& model_centre_in_ifc,
                                        double field_of_view_deg, double aspect_ratio);

}  // namespace plumbline
