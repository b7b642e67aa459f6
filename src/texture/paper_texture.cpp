// The paper's texturing (section 5.6), as a comparison mode: the keyframes that see the plane, in
// capture order, every n-th of them stitched with cv::Stitcher, and the mosaic "texture mapped to
// its corresponding plane" boundary.
//
// The paper does not say how the mosaic is placed on the plane. Here: the stitched keyframes are
// undistorted first (the stitcher assumes pinhole images); ORB features of each stitched keyframe
// are matched to the mosaic's; a keyframe pixel whose ray from the registered pose hits the CAD
// model on the plane (within 5 cm) gives the plane point of its matched mosaic pixel; a RANSAC
// homography through all such pairs maps the mosaic onto the plane's texel grid (warpPerspective).
// SCANS mode is the stitcher's affine model, meant for flat scenes such as a facade.
#include <cmath>
#include <optional>
#include <sstream>
#include <string>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/stitching.hpp>

#include "mosaic_check.hpp"
#include "plane_texture.hpp"
#include "plumbline/cad/visibility.hpp"
#include "plumbline/geometry/image_projector.hpp"

namespace plumbline::texture_detail {
namespace {

const char* StitcherStatusName(cv::Stitcher::Status s) {
  switch (s) {
    case cv::Stitcher::OK:
      return "OK";
    case cv::Stitcher::ERR_NEED_MORE_IMGS:
      return "ERR_NEED_MORE_IMGS (the keyframes did not match each other)";
    case cv::Stitcher::ERR_HOMOGRAPHY_EST_FAIL:
      return "ERR_HOMOGRAPHY_EST_FAIL";
    case cv::Stitcher::ERR_CAMERA_PARAMS_ADJUST_FAIL:
      return "ERR_CAMERA_PARAMS_ADJUST_FAIL";
  }
  return "unknown status";
}

// Fraction of a grid over the plane rectangle that keyframe k sees, unoccluded.
double VisibleFraction(const SpatialDatabase& db, const TexturePlane& plane, int k) {
  const ImageProjector projector(db.CameraOf(k));
  const auto& g = db.Geometry(k);
  const KeyframeView view(g.R, g.t, g.centre, db.CameraOf(k), &projector);
  const VisibilityOptions visibility{.margin_px = 0, .occlusion_margin_m = 0.03};
  constexpr int kSide = 8;
  int seen = 0;
  for (int a = 0; a < kSide; ++a)
    for (int b = 0; b < kSide; ++b) {
      const Eigen::Vector3d p =
          plane.cad_from_plane *
          Eigen::Vector3d(plane.width_m * (a + 0.5) / kSide, plane.height_m * (b + 0.5) / kSide, 0);
      if (Visibility(db.scene(), view, p, std::nullopt, visibility).visible()) ++seen;
    }
  return seen / double(kSide * kSide);
}

cv::Mat CameraMatrix(const Camera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0, c.cx, 0, c.fy, c.cy, 0, 0, 1);
}

// A stitched mosaic, and its width and height as predicted before compositing.
struct Mosaic {
  cv::Mat pano;
  Eigen::Vector2d stitcher_px = Eigen::Vector2d::Zero();  // by the stitcher's transforms
  Eigen::Vector2d poses_px = Eigen::Vector2d::Zero();     // by the registered poses
};

// The plane's keyframes (capture order) that see enough of it to stitch.
std::vector<int> SeeingKeyframes(const SpatialDatabase& db, const TexturePlane& plane,
                                 const TextureOptions& options) {
  std::vector<int> seeing;
  for (int k : plane.keyframes)
    if (VisibleFraction(db, plane, k) >= options.paper_min_visible) seeing.push_back(k);
  return seeing;
}

// The chosen keyframes' images undistorted (the stitcher assumes pinhole images).
Result<std::vector<cv::Mat>> UndistortedImages(const SpatialDatabase& db,
                                               const std::vector<int>& chosen,
                                               KeyframeImageCache& images) {
  std::vector<cv::Mat> undistorted;
  for (int k : chosen) {
    auto image = images.Get(k);
    if (!image) return image.error();
    const Camera& c = db.CameraOf(k);
    cv::Mat u;
    const cv::Mat distortion = (cv::Mat_<double>(1, 5) << c.k1, c.k2, c.p1, c.p2, c.k3);
    cv::undistort(**image, u, CameraMatrix(c), distortion);
    undistorted.push_back(u);
  }
  return undistorted;
}

// The mosaic's width and height the registered poses predict, in the first keyframe's undistorted
// pixels times compose_scale: a grid of each keyframe's pixels through its pose onto the plane
// (kept within the rectangle grown by its larger side: rays past the facade's horizon have no
// place on it) and into the first keyframe.
Eigen::Vector2d PosesMosaicExtent(const SpatialDatabase& db, const TexturePlane& plane,
                                  const std::vector<int>& keyframes, double compose_scale) {
  const Eigen::Vector3d n = plane.outward_normal, plane_point = plane.cad_from_plane.translation;
  const Rigid3d plane_from_cad = plane.cad_from_plane.inverse();
  const double grow = std::max(plane.width_m, plane.height_m);
  const auto& first = db.Geometry(keyframes.front());
  const Camera& first_cam = db.CameraOf(keyframes.front());
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = -lo;
  constexpr int kSide = 9;
  for (int k : keyframes) {
    const Camera& cam = db.CameraOf(k);
    const auto& g = db.Geometry(k);
    for (int a = 0; a < kSide; ++a)
      for (int b = 0; b < kSide; ++b) {
        const double x = cam.width * a / (kSide - 1.0), y = cam.height * b / (kSide - 1.0);
        const Eigen::Vector3d ray_in_cad =
            g.R.transpose() * Eigen::Vector3d((x - cam.cx) / cam.fx, (y - cam.cy) / cam.fy, 1);
        const double denom = n.dot(ray_in_cad), t = n.dot(plane_point - g.centre) / denom;
        if (std::abs(denom) < 1e-9 || !(t > 0)) continue;
        const Eigen::Vector3d p_in_cad = g.centre + t * ray_in_cad;
        const Eigen::Vector3d p_in_plane = plane_from_cad * p_in_cad;
        if (p_in_plane.x() < -grow || p_in_plane.y() < -grow ||
            p_in_plane.x() > plane.width_m + grow || p_in_plane.y() > plane.height_m + grow)
          continue;
        const Eigen::Vector3d p_in_first = first.R * p_in_cad + first.t;
        if (!(p_in_first.z() > 0)) continue;
        const Eigen::Vector2d px(first_cam.fx * p_in_first.x() / p_in_first.z() + first_cam.cx,
                                 first_cam.fy * p_in_first.y() / p_in_first.z() + first_cam.cy);
        lo = lo.cwiseMin(px), hi = hi.cwiseMax(px);
      }
  }
  if (!(hi.x() >= lo.x())) return Eigen::Vector2d::Zero();
  return compose_scale * (hi - lo);
}

// cv::Stitcher's scale for an image of `area` pixels at `megapix` (negative: full size).
double StitcherScale(double megapix, double area) {
  return megapix < 0 ? 1.0 : std::min(1.0, std::sqrt(megapix * 1e6 / area));
}

// After estimateTransform: the stitcher's transforms of its kept images against the mosaic the
// registered poses predict for the plane (mosaic_check.hpp); nullopt when plausible, else why not.
std::optional<std::string> CheckTransforms(const SpatialDatabase& db, const TexturePlane& plane,
                                           const std::vector<int>& chosen,
                                           const std::vector<cv::Mat>& undistorted,
                                           const cv::Stitcher& stitcher, Mosaic* out) {
  const std::vector<int> kept = stitcher.component();
  const std::vector<cv::detail::CameraParams> cameras = stitcher.cameras();
  if (kept.empty() || kept.size() != cameras.size())
    return std::string("cv::Stitcher kept no keyframe");
  const double area = undistorted[kept[0]].size().area();
  const double work_scale = StitcherScale(stitcher.registrationResol(), area);
  const double compose_scale = StitcherScale(stitcher.compositingResol(), area);
  std::vector<StitchedImage> images;
  std::vector<int> kept_keyframes;
  for (size_t i = 0; i < kept.size(); ++i) {
    StitchedImage image;
    cv::Mat affine;
    cameras[i].R.convertTo(affine, CV_64F);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) image.affine(r, c) = affine.at<double>(r, c);
    image.size_px =
        work_scale * Eigen::Vector2d(undistorted[kept[i]].cols, undistorted[kept[i]].rows);
    images.push_back(image);
    kept_keyframes.push_back(chosen[kept[i]]);
  }
  out->stitcher_px = StitcherMosaicExtent(images, compose_scale / work_scale);
  out->poses_px = PosesMosaicExtent(db, plane, kept_keyframes, compose_scale);
  if (auto why = CheckMosaicTransforms(images, compose_scale / work_scale, out->poses_px))
    return "cv::Stitcher's mosaic refused: " + *why;
  return std::nullopt;
}

// The mosaic of the undistorted keyframes (one keyframe is its own mosaic); nullopt when stitched,
// else why the stitcher failed or its mosaic was refused. stitch() split into its two steps, so
// that implausible transforms are refused before compositing.
std::optional<std::string> StitchMosaic(const SpatialDatabase& db, const TexturePlane& plane,
                                        const std::vector<int>& chosen,
                                        const std::vector<cv::Mat>& undistorted,
                                        const TextureOptions& options, Mosaic* out) {
  if (undistorted.size() == 1) {
    out->pano = undistorted[0];
    return std::nullopt;
  }
  try {
    cv::Ptr<cv::Stitcher> stitcher = cv::Stitcher::create(cv::Stitcher::SCANS);
    // The default 1.0 keeps only pairs the matcher is sure of; keyframes ten apart overlap
    // little.
    stitcher->setPanoConfidenceThresh(options.paper_confidence);
    if (options.paper_compose_megapix > 0)
      stitcher->setCompositingResol(options.paper_compose_megapix);
    cv::Stitcher::Status status = stitcher->estimateTransform(undistorted);
    if (status == cv::Stitcher::OK) {
      if (auto why = CheckTransforms(db, plane, chosen, undistorted, *stitcher, out)) return why;
      status = stitcher->composePanorama(out->pano);
    }
    if (status != cv::Stitcher::OK)
      return std::string("cv::Stitcher failed on ") + std::to_string(undistorted.size()) +
             " keyframes: " + StitcherStatusName(status);
  } catch (const cv::Exception& e) {
    return std::string("cv::Stitcher threw: ") + e.what();
  }
  return CheckPanoramaSize(out->pano.cols, out->pano.rows);
}

// The texel coordinates of keyframe pixel px (undistorted): its ray from the registered pose to
// the plane, kept when the CAD model's first hit is the plane's surface inside the rectangle.
std::optional<cv::Point2f> TexelOfPixel(const SpatialDatabase& db, const TexturePlane& plane,
                                        const Rigid3d& plane_from_cad, const Camera& cam,
                                        const SpatialDatabase::KeyframeGeometry& g,
                                        const cv::Point2f& px, double texel) {
  const Eigen::Vector3d n = plane.outward_normal, plane_point = plane.cad_from_plane.translation;
  const Eigen::Vector3d ray_in_cad =
      g.R.transpose() * Eigen::Vector3d((px.x - cam.cx) / cam.fx, (px.y - cam.cy) / cam.fy, 1);
  const double denom = n.dot(ray_in_cad);
  if (std::abs(denom) < 1e-9) return std::nullopt;
  const double t = n.dot(plane_point - g.centre) / denom;
  if (!(t > 0)) return std::nullopt;
  const auto hit = db.scene().FirstHit(g.centre, ray_in_cad);
  const double ray_norm = ray_in_cad.norm();
  if (!hit || std::abs(hit->distance - t * ray_norm) > 0.05)
    return std::nullopt;  // not the plane's surface
  const Eigen::Vector3d p_in_plane = plane_from_cad * (g.centre + t * ray_in_cad);
  if (p_in_plane.x() < 0 || p_in_plane.y() < 0 || p_in_plane.x() > plane.width_m ||
      p_in_plane.y() > plane.height_m)
    return std::nullopt;
  return cv::Point2f(static_cast<float>(p_in_plane.x() / texel - 0.5),
                     static_cast<float>(p_in_plane.y() / texel - 0.5));
}

// Mosaic pixels and the texel coordinates they show, through the stitched keyframes' poses.
struct MosaicMatches {
  std::vector<cv::Point2f> from_pano, to_texel;
};

MosaicMatches MatchMosaicToPlane(const SpatialDatabase& db, const TexturePlane& plane,
                                 const std::vector<int>& chosen,
                                 const std::vector<cv::Mat>& undistorted, const cv::Mat& pano,
                                 double texel) {
  cv::Ptr<cv::ORB> orb = cv::ORB::create(4000);
  cv::Mat pano_grey;
  cv::cvtColor(pano, pano_grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::KeyPoint> pano_keys;
  cv::Mat pano_desc;
  cv::Ptr<cv::ORB> pano_orb = cv::ORB::create(static_cast<int>(4000 * chosen.size()));
  pano_orb->detectAndCompute(pano_grey, cv::noArray(), pano_keys, pano_desc);
  MosaicMatches matches;
  const Rigid3d plane_from_cad = plane.cad_from_plane.inverse();
  cv::BFMatcher matcher(cv::NORM_HAMMING);
  for (size_t c = 0; c < chosen.size() && !pano_desc.empty(); ++c) {
    cv::Mat grey;
    cv::cvtColor(undistorted[c], grey, cv::COLOR_BGR2GRAY);
    std::vector<cv::KeyPoint> keys;
    cv::Mat desc;
    orb->detectAndCompute(grey, cv::noArray(), keys, desc);
    if (desc.empty()) continue;
    std::vector<std::vector<cv::DMatch>> knn;
    matcher.knnMatch(desc, pano_desc, knn, 2);
    const Camera& cam = db.CameraOf(chosen[c]);
    const auto& g = db.Geometry(chosen[c]);
    for (const auto& m : knn) {
      if (m.size() < 2 || m[0].distance > 0.75f * m[1].distance) continue;
      const cv::Point2f px = keys[m[0].queryIdx].pt;
      const auto to_texel = TexelOfPixel(db, plane, plane_from_cad, cam, g, px, texel);
      if (!to_texel) continue;
      matches.from_pano.push_back(pano_keys[m[0].trainIdx].pt);
      matches.to_texel.push_back(*to_texel);
    }
  }
  return matches;
}

// The mosaic's valid pixels warped onto the texel grid; untextured texels stay mid grey.
void WarpMosaic(const cv::Mat& pano, const cv::Mat& texel_from_pano, PlaneTexture* out) {
  cv::Mat pano_valid;
  cv::Mat any_channel;
  cv::cvtColor(pano, any_channel, cv::COLOR_BGR2GRAY);
  pano_valid = any_channel > 0;
  cv::erode(pano_valid, pano_valid, cv::Mat(), cv::Point(-1, -1), 2);
  cv::warpPerspective(pano, out->bgr, texel_from_pano, out->bgr.size(), cv::INTER_LINEAR,
                      cv::BORDER_CONSTANT, cv::Scalar::all(128));
  cv::warpPerspective(pano_valid, out->mask, texel_from_pano, out->mask.size(), cv::INTER_NEAREST,
                      cv::BORDER_CONSTANT, cv::Scalar(0));
  out->bgr.setTo(cv::Scalar::all(128), ~out->mask);
  out->report.textured_texels = cv::countNonZero(out->mask);
}

}  // namespace

Result<PlaneTexture> PaperTexture(const SpatialDatabase& db, const TexturePlane& plane,
                                  const TextureOptions& options, KeyframeImageCache& images) {
  PlaneTexture out;
  const double texel = options.texel_size_m;
  const int width = TexelsAlong(plane.width_m, texel), height = TexelsAlong(plane.height_m, texel);
  out.report.plane = plane.plane;
  out.report.name = plane.ChartName();
  out.report.width_px = width;
  out.report.height_px = height;
  out.report.texels = static_cast<std::int64_t>(width) * height;
  out.report.candidate_views = static_cast<int>(plane.keyframes.size());
  out.bgr = cv::Mat(height, width, CV_8UC3, cv::Scalar::all(128));
  out.mask = cv::Mat(height, width, CV_8U, cv::Scalar(0));
  auto fail = [&](const std::string& why) {
    out.report.ok = false;
    out.report.message = why;
    return out;
  };

  const std::vector<int> seeing = SeeingKeyframes(db, plane, options);
  std::vector<int> chosen;
  for (size_t i = 0; i < seeing.size(); i += std::max(1, options.paper_stride))
    chosen.push_back(seeing[i]);
  if (chosen.empty()) return fail("no keyframe sees enough of the plane to stitch");
  out.report.views_used = static_cast<int>(chosen.size());

  auto undistorted = UndistortedImages(db, chosen, images);
  if (!undistorted) return undistorted.error();
  Mosaic mosaic;
  const std::optional<std::string> refused =
      StitchMosaic(db, plane, chosen, *undistorted, options, &mosaic);
  out.report.mosaic_stitcher_px = mosaic.stitcher_px;
  out.report.mosaic_poses_px = mosaic.poses_px;
  if (refused) return fail(*refused);
  const cv::Mat& pano = mosaic.pano;
  out.report.mosaic_px = Eigen::Vector2d(pano.cols, pano.rows);

  const MosaicMatches matches = MatchMosaicToPlane(db, plane, chosen, *undistorted, pano, texel);
  const std::vector<cv::Point2f>& from_pano = matches.from_pano;
  if (from_pano.size() < 8)
    return fail("too few feature matches between the mosaic and the plane (" +
                std::to_string(from_pano.size()) + ")");
  cv::Mat inliers;
  const cv::Mat texel_from_pano =
      cv::findHomography(from_pano, matches.to_texel, cv::RANSAC, 4.0, inliers);
  if (texel_from_pano.empty() || cv::countNonZero(inliers) < 8)
    return fail("no homography from the mosaic to the plane (" + std::to_string(from_pano.size()) +
                " matches)");

  WarpMosaic(pano, texel_from_pano, &out);
  std::ostringstream msg;
  msg << chosen.size() << " of " << seeing.size() << " keyframes stitched, mosaic " << pano.cols
      << "x" << pano.rows << ", homography from " << cv::countNonZero(inliers) << "/"
      << from_pano.size() << " matches";
  out.report.message = msg.str();
  return out;
}

}  // namespace plumbline::texture_detail
