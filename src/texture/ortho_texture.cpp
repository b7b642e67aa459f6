// The default texturing method (texture.hpp, "ortho"). Per plane:
//  1. label pass: every texel centre is projected into each candidate keyframe (registered pose,
//     lens distortion); views that see it in the image, not too obliquely, are scored by
//     resolution times obliqueness, f cos^2(theta) / distance (pixels per metre on the facade,
//     f cos / d, weighted once more by cos); the best-scoring view whose ray from the camera centre
//     is not blocked by the CAD model wins the texel. Occlusion rays are cast best view first, so
//     a texel usually costs one ray.
//  2. hard mosaic: each texel the mean of texel_samples^2 bilinear samples over its square in its
//     view's (distorted) image.
//  3. seams: each view is fed to a multi-band blender with its label region as mask and, around it,
//     its own samples where it sees the facade (the mosaic elsewhere), so that the blended bands
//     never mix in a column that hides the wall from that view.
#include <cmath>
#include <numbers>
#include <optional>

#include <opencv2/imgproc.hpp>
#include <opencv2/stitching/detail/blenders.hpp>

#include "plane_texture.hpp"
#include "plumbline/cad/visibility.hpp"
#include "plumbline/geometry/image_projector.hpp"
#include "plumbline/util/parallel.hpp"
#include "view_alignment.hpp"
#include "window_openings.hpp"

namespace plumbline::texture_detail {
namespace {

struct View {
  int keyframe = -1;
  KeyframeView view;  // the spatial database's pose, through the camera's guarded projector
  double focal = 0;
  const ViewCorrection* correction = nullptr;  // AlignViews' image-space correction, if any

  // Where the texture samples a point that projects to px (view_alignment.hpp).
  Eigen::Vector2d Corrected(const Eigen::Vector2d& px) const {
    return correction ? px + correction->At(px) : px;
  }
};

// The texel grid of a plane in the CAD frame.
struct TexelGrid {
  int width = 0, height = 0;
  double texel = 0;
  Eigen::Vector3d origin, right, down, outward;
  Eigen::Vector3d Centre(int i, int j) const {
    return origin + ((i + 0.5) * texel) * right + ((j + 0.5) * texel) * down;
  }
};

// Whether view v sees texel point p, and how well (score > 0), ignoring occlusion. The obliqueness
// is tested here, not by the visibility test: its cosine is the score's.
double ViewScore(const View& v, const TexelGrid& grid, const Eigen::Vector3d& p, double cos_min,
                 double margin, Eigen::Vector2d* pixel) {
  const Eigen::Vector3d to_camera = v.view.centre - p;
  const double distance = to_camera.norm();
  const double cos_angle = to_camera.dot(grid.outward) / distance;
  if (cos_angle < cos_min) return 0;
  const VisibilityResult px = ProjectIntoView(v.view, p, {.margin_px = margin});
  if (!px.visible()) return 0;
  if (v.correction) {
    // Colour is sampled at the corrected pixel: that one must be inside the image too (the
    // projector's rule, far edge included).
    const Eigen::Vector2d at = v.Corrected(px.pixel);
    const Camera& camera = *v.view.camera;
    if (at.x() < margin - 0.5 || at.y() < margin - 0.5 || at.x() > camera.width - 0.5 - margin ||
        at.y() > camera.height - 0.5 - margin)
      return 0;
  }
  *pixel = px.pixel;
  return v.focal * cos_angle * cos_angle / distance;
}

bool Unoccluded(const RayCaster& scene, const View& v, const Eigen::Vector3d& p, double margin_m) {
  return plumbline::Unoccluded(scene, v.view, p, {.occlusion_margin_m = margin_m});
}

// The texel's colour in a view: the mean of samples_per_axis^2 bilinear samples spread over the
// texel's square (a box prefilter: the source pixels are finer than a texel at the sites'
// distances, and a single bilinear sample would alias brick grain and mortar into the texture).
cv::Vec3f SampleTexel(const cv::Mat& img, const View& v, const TexelGrid& grid,
                      const Eigen::Vector3d& p, const Eigen::Vector2d& centre_px,
                      int samples_per_axis) {
  if (samples_per_axis <= 1) {
    const Eigen::Vector2d at = v.Corrected(centre_px);
    return SampleBilinear(img, at.x(), at.y());
  }
  cv::Vec3f sum(0, 0, 0);
  int n = 0;
  for (int sy = 0; sy < samples_per_axis; ++sy)
    for (int sx = 0; sx < samples_per_axis; ++sx) {
      const Eigen::Vector3d q = p +
                                (((sx + 0.5) / samples_per_axis - 0.5) * grid.texel) * grid.right +
                                (((sy + 0.5) / samples_per_axis - 0.5) * grid.texel) * grid.down;
      const VisibilityResult px = ProjectIntoView(v.view, q, {.margin_px = 0});
      const Eigen::Vector2d at = v.Corrected(px.visible() ? px.pixel : centre_px);
      sum += SampleBilinear(img, at.x(), at.y());
      ++n;
    }
  return sum / static_cast<float>(n);
}

TexelGrid GridOf(const TexturePlane& plane, double texel) {
  TexelGrid grid;
  grid.texel = texel;
  grid.width = TexelsAlong(plane.width_m, texel);
  grid.height = TexelsAlong(plane.height_m, texel);
  const Eigen::Matrix3d cad_from_plane_R = plane.cad_from_plane.R();
  grid.origin = plane.cad_from_plane.translation;
  grid.right = cad_from_plane_R.col(0);
  grid.down = cad_from_plane_R.col(1);
  grid.outward = plane.outward_normal;
  return grid;
}

std::vector<View> ViewsOf(const SpatialDatabase& db, const TexturePlane& plane,
                          std::vector<ImageProjector>* projectors,
                          const ViewCorrections* corrections = nullptr) {
  projectors->clear();
  projectors->reserve(plane.keyframes.size());
  std::vector<View> views;
  for (int k : plane.keyframes) {
    projectors->emplace_back(db.CameraOf(k));
    const auto& g = db.Geometry(k);
    views.push_back({k, KeyframeView(g.R, g.t, g.centre, db.CameraOf(k), &projectors->back()),
                     0.5 * (db.CameraOf(k).fx + db.CameraOf(k).fy)});
    if (corrections && k < static_cast<int>(corrections->keyframes.size()))
      views.back().correction = &corrections->keyframes[k];
  }
  return views;
}

}  // namespace

void CountSeenTexels(const SpatialDatabase& db, const TexturePlane& plane,
                     const TextureOptions& options, const cv::Mat& textured, int stride,
                     std::int64_t* seen, std::int64_t* textured_seen) {
  const TexelGrid grid = GridOf(plane, options.texel_size_m);
  std::vector<ImageProjector> projectors;
  const std::vector<View> views = ViewsOf(db, plane, &projectors);
  const double cos_min = std::cos(options.max_view_angle_deg * std::numbers::pi / 180);
  const int rows = (grid.height + stride - 1) / stride;
  std::vector<std::int64_t> seen_rows(rows, 0), textured_rows(rows, 0);
  ParallelFor(rows, options.threads, [&](int r) {
    const int j = r * stride;
    Eigen::Vector2d px;
    for (int i = 0; i < grid.width; i += stride) {
      const Eigen::Vector3d p = grid.Centre(i, j);
      for (const View& v : views)
        if (ViewScore(v, grid, p, cos_min, options.image_margin_px, &px) > 0 &&
            Unoccluded(db.scene(), v, p, options.occlusion_margin_m)) {
          seen_rows[r]++;
          if (textured.at<std::uint8_t>(j, i)) textured_rows[r]++;
          break;
        }
    }
  });
  std::int64_t s = 0, t = 0;
  for (int r = 0; r < rows; ++r) {
    s += seen_rows[r];
    t += textured_rows[r];
  }
  const double scale = static_cast<double>(grid.width) * grid.height /
                       (static_cast<double>((grid.width + stride - 1) / stride) * rows);
  *seen = static_cast<std::int64_t>(std::llround(s * scale));
  *textured_seen = static_cast<std::int64_t>(std::llround(t * scale));
}

Result<PlaneTexture> OrthoTexture(const SpatialDatabase& db, const TexturePlane& plane,
                                  const TextureOptions& options, KeyframeImageCache& images,
                                  const ViewCorrections* corrections) {
  PlaneTexture out;
  const TexelGrid grid = GridOf(plane, options.texel_size_m);
  out.report.plane = plane.plane;
  out.report.name = plane.ChartName();
  out.report.width_px = grid.width;
  out.report.height_px = grid.height;
  out.report.texels = static_cast<std::int64_t>(grid.width) * grid.height;
  out.report.candidate_views = static_cast<int>(plane.keyframes.size());

  std::vector<ImageProjector> projectors;
  const std::vector<View> views = ViewsOf(db, plane, &projectors, corrections);
  const int view_count = static_cast<int>(views.size());
  const double cos_min = std::cos(options.max_view_angle_deg * std::numbers::pi / 180);
  const double cos_grazing = std::cos(options.cad_face_grazing_angle_deg * std::numbers::pi / 180);
  const double margin_px = options.image_margin_px;
  const RayCaster& scene = db.scene();
  // A chart inside a window opening (its glass or a reveal) is seen only along rays that enter the
  // wall's plane through the opening, unblocked by the CAD up to there; the CAD is the design, its
  // window narrower than the one found in the texture, and would hide the reveals inside its wall.
  std::optional<Rigid3d> host_from_cad;
  if (plane.through) host_from_cad = plane.through->host_cad_from_plane.inverse();
  // Rays entering up to 5 mm outside the opening count: the opening is found to a few
  // millimetres (3 mm RMS on the paper site), and the reveals' texels next to the wall face would
  // otherwise go unseen (texel coverage 99.87% with a 2 mm margin inside, 99.98% so).
  constexpr double kOpeningSlackM = 0.005;
  auto visible = [&](const View& v, const Eigen::Vector3d& p, double margin_m) {
    if (!host_from_cad) return Unoccluded(scene, v, p, margin_m);
    const auto entry =
        EntryThroughOpening(*plane.through, *host_from_cad, v.view.centre, p, kOpeningSlackM);
    if (!entry) return false;
    return Unoccluded(
        scene, v, plane.through->host_cad_from_plane * Eigen::Vector3d(entry->x(), entry->y(), 0),
        options.occlusion_margin_m);
  };

  // 1. Labels. A texel that no view sees because a CAD element stands proud of the plane in front
  // of it (a slab edge or a column with no fitted plane of its own) takes the colour of that
  // element's front face: its sample point moves out along the normal to the face, so that the
  // planar model shows the proud face where it stands instead of a hole.
  cv::Mat labels(grid.height, grid.width, CV_16S, cv::Scalar(-1));
  cv::Mat offset(grid.height, grid.width, CV_32F,
                 cv::Scalar(0));  // metres along the outward normal
  std::vector<std::int64_t> proxied_rows(grid.height, 0);
  ParallelFor(grid.height, options.threads, [&](int j) {
    std::vector<std::pair<double, int>> scored;
    scored.reserve(view_count);
    std::int16_t* row = labels.ptr<std::int16_t>(j);
    float* row_offset = offset.ptr<float>(j);
    Eigen::Vector2d px;
    auto best_view = [&](const Eigen::Vector3d& p, double margin_m, double cos_limit) {
      scored.clear();
      for (int v = 0; v < view_count; ++v)
        if (const double s = ViewScore(views[v], grid, p, cos_limit, margin_px, &px); s > 0)
          scored.emplace_back(s, v);
      // Best first; the first unoccluded view wins.
      while (!scored.empty()) {
        auto best = std::max_element(scored.begin(), scored.end());
        if (visible(views[best->second], p, margin_m)) return best->second;
        *best = scored.back();
        scored.pop_back();
      }
      return -1;
    };
    for (int i = 0; i < grid.width; ++i) {
      const Eigen::Vector3d p = grid.Centre(i, j);
      int v = best_view(p, options.occlusion_margin_m, cos_min);
      // A CAD face chart (a column's side) is often seen only edge-on by a drone flying along the
      // facade: a texel no view sees within max_view_angle_deg takes the best grazing view. So
      // do the reveals of a window opening (plane -1 too), which every view sees obliquely.
      if (v < 0 && plane.plane < 0 && cos_grazing < cos_min)
        v = best_view(p, options.occlusion_margin_m, cos_grazing);
      if (v < 0 && options.proud_reach_m > 0 && !plane.through) {
        if (const auto hit =
                scene.FirstHit(p + 0.005 * grid.outward, grid.outward, 0, options.proud_reach_m)) {
          const float along = static_cast<float>(hit->distance + 0.005 + 0.002);
          v = best_view(p + along * grid.outward, 0.004, cos_min);
          if (v >= 0) {
            row_offset[i] = along;
            proxied_rows[j]++;
          }
        }
      }
      row[i] = static_cast<std::int16_t>(v);
    }
  });
  auto sample_point = [&](int i, int j) {
    return Eigen::Vector3d(grid.Centre(i, j) + offset.at<float>(j, i) * grid.outward);
  };

  // Each view's label region, for sampling and the blender.
  std::vector<cv::Rect> region(view_count);
  std::vector<std::int64_t> count(view_count, 0);
  for (int j = 0; j < grid.height; ++j) {
    const std::int16_t* row = labels.ptr<std::int16_t>(j);
    for (int i = 0; i < grid.width; ++i)
      if (row[i] >= 0) {
        region[row[i]] |= cv::Rect(i, j, 1, 1);
        count[row[i]]++;
      }
  }
  std::vector<int> used;
  for (int v = 0; v < view_count; ++v)
    if (count[v] > 0) used.push_back(v);
  out.report.views_used = static_cast<int>(used.size());
  out.mask = cv::Mat(labels >= 0);
  out.report.textured_texels = cv::countNonZero(out.mask);
  std::int64_t proxied = 0;
  for (auto n : proxied_rows) proxied += n;
  out.report.seen_texels = out.report.textured_texels - proxied;

  // 2. The hard mosaic, one view at a time (its image decoded once).
  cv::Mat mosaic(grid.height, grid.width, CV_8UC3, cv::Scalar::all(128));
  std::string load_error;
  std::mutex load_mutex;
  ParallelFor(static_cast<int>(used.size()), options.threads, [&](int u) {
    const int v = used[u];
    auto image = images.Get(views[v].keyframe);
    if (!image) {
      std::lock_guard<std::mutex> lock(load_mutex);
      load_error = image.error().message;
      return;
    }
    const cv::Mat& img = **image;
    const cv::Rect r = region[v];
    for (int j = r.y; j < r.y + r.height; ++j) {
      const std::int16_t* row = labels.ptr<std::int16_t>(j);
      cv::Vec3b* dst = mosaic.ptr<cv::Vec3b>(j);
      for (int i = r.x; i < r.x + r.width; ++i) {
        if (row[i] != v) continue;
        const Eigen::Vector3d p = sample_point(i, j);
        Eigen::Vector2d px = ProjectIntoView(views[v].view, p, {.margin_px = margin_px}).pixel;
        const cv::Vec3f c = SampleTexel(img, views[v], grid, p, px, options.texel_samples);
        dst[i] = cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                           cv::saturate_cast<uchar>(c[2]));
      }
    }
  });
  if (!load_error.empty()) return Error{load_error};
  // A reveal is a dozen texels wide: fewer bands than the walls get.
  int bands = options.blend_bands;
  while (plane.through && bands > 0 && (2 << bands) > std::min(grid.width, grid.height)) --bands;
  if (bands <= 0 || used.size() <= 1) {
    out.bgr = mosaic;
    return out;
  }

  // 3. Multi-band seams. Each view's feed covers its region grown by the blur's reach.
  const cv::Mat context = FillHoles(mosaic, out.mask);
  const int reach = (1 << bands) + 2;
  const cv::Rect whole(0, 0, grid.width, grid.height);
  std::vector<cv::Mat> feeds(used.size()), feed_masks(used.size());
  std::vector<cv::Rect> feed_rects(used.size());
  ParallelFor(static_cast<int>(used.size()), options.threads, [&](int u) {
    const int v = used[u];
    const cv::Rect r = cv::Rect(region[v].x - reach, region[v].y - reach,
                                region[v].width + 2 * reach, region[v].height + 2 * reach) &
                       whole;
    feed_rects[u] = r;
    auto image = images.Get(views[v].keyframe);
    if (!image) return;  // reported by step 2 already
    const cv::Mat& img = **image;
    cv::Mat feed(r.size(), CV_16SC3), mask(r.size(), CV_8U, cv::Scalar(0));
    Eigen::Vector2d px;
    for (int j = r.y; j < r.y + r.height; ++j) {
      const std::int16_t* row = labels.ptr<std::int16_t>(j);
      const cv::Vec3b* mos = mosaic.ptr<cv::Vec3b>(j);
      const cv::Vec3b* ctx = context.ptr<cv::Vec3b>(j);
      cv::Vec3s* dst = feed.ptr<cv::Vec3s>(j - r.y);
      std::uint8_t* m = mask.ptr<std::uint8_t>(j - r.y);
      for (int i = r.x; i < r.x + r.width; ++i) {
        if (row[i] == v) {
          dst[i - r.x] = cv::Vec3s(mos[i][0], mos[i][1], mos[i][2]);
          m[i - r.x] = 255;
          continue;
        }
        const Eigen::Vector3d p = sample_point(i, j);
        const double margin_m = offset.at<float>(j, i) > 0 ? 0.004 : options.occlusion_margin_m;
        if (ViewScore(views[v], grid, p, cos_min, margin_px, &px) > 0 &&
            visible(views[v], p, margin_m)) {
          const cv::Vec3f c = SampleTexel(img, views[v], grid, p, px, options.texel_samples);
          dst[i - r.x] = cv::Vec3s(static_cast<short>(c[0] + 0.5f), static_cast<short>(c[1] + 0.5f),
                                   static_cast<short>(c[2] + 0.5f));
        } else {
          dst[i - r.x] = cv::Vec3s(ctx[i][0], ctx[i][1], ctx[i][2]);
        }
      }
    }
    feeds[u] = feed;
    feed_masks[u] = mask;
  });
  cv::detail::MultiBandBlender blender(false, bands);
  blender.prepare(whole);
  for (size_t u = 0; u < used.size(); ++u) {
    blender.feed(feeds[u], feed_masks[u], feed_rects[u].tl());
    feeds[u].release();
    feed_masks[u].release();
  }
  cv::Mat blended, blended_mask;
  blender.blend(blended, blended_mask);
  blended(whole).convertTo(out.bgr, CV_8UC3);
  mosaic.copyTo(out.bgr, ~out.mask);  // holes stay grey
  return out;
}

}  // namespace plumbline::texture_detail
