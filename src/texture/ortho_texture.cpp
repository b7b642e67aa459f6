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
#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <span>
#include <string>
#include <utility>
#include <vector>

#include <opencv2/imgproc.hpp>
#include <opencv2/stitching/detail/blenders.hpp>

#include "plane_texture.hpp"
#include "plumbline/cad/visibility.hpp"
#include "plumbline/geometry/image_projector.hpp"
#include "plumbline/util/parallel.hpp"
#include "view_alignment.hpp"
#include "view_cull.hpp"
#include "window_openings.hpp"

namespace plumbline::texture_detail {
namespace {

struct View {
  int keyframe = -1;
  KeyframeView view;  // the spatial database's pose, through the camera's guarded projector
  double focal = 0;
  const ViewCorrection* correction = nullptr;  // AlignViews' image-space correction, if any
  NormalizedBounds bounds;                     // of its camera, for the tile cull (view_cull.hpp)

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

std::vector<View> ViewsOf(const SpatialDatabase& db, const TexturePlane& plane, double margin_px,
                          std::vector<ImageProjector>* projectors,
                          const ViewCorrections* corrections = nullptr) {
  projectors->clear();
  projectors->reserve(plane.keyframes.size());
  std::vector<View> views;
  std::vector<std::pair<const Camera*, NormalizedBounds>> bounds;  // per camera: a site has few
  for (int k : plane.keyframes) {
    const Camera& camera = db.CameraOf(k);
    projectors->emplace_back(camera);
    const auto& g = db.Geometry(k);
    auto known = std::find_if(bounds.begin(), bounds.end(),
                              [&](const auto& b) { return b.first == &camera; });
    if (known == bounds.end())
      known = bounds.insert(bounds.end(), {&camera, NormalizedBoundsOf(camera, margin_px)});
    const ViewCorrection* correction =
        corrections && k < static_cast<int>(corrections->keyframes.size())
            ? &corrections->keyframes[k]
            : nullptr;
    views.push_back({k, KeyframeView(g.R, g.t, g.centre, camera, &projectors->back()),
                     0.5 * (camera.fx + camera.fy), correction, known->second});
  }
  return views;
}

// Whether a view sees a texel point. A chart inside a window opening (its glass or a reveal) is
// seen only along rays that enter the wall's plane through the opening, unblocked by the CAD up to
// there; the CAD is the design, its window narrower than the one found in the texture, and would
// hide the reveals inside its wall.
struct TexelVisibility {
  const RayCaster& scene;
  const TexturePlane& plane;
  std::optional<Rigid3d> host_from_cad;  // for a chart seen through an opening
  double occlusion_margin_m = 0;         // at the ray's entry into the opening

  bool operator()(const View& v, const Eigen::Vector3d& p, double margin_m) const {
    // Rays entering up to 5 mm outside the opening count: the opening is found to a few
    // millimetres (3 mm RMS on the paper site), and the reveals' texels next to the wall face
    // would otherwise go unseen (texel coverage 99.87% with a 2 mm margin inside, 99.98% so).
    constexpr double kOpeningSlackM = 0.005;
    if (!host_from_cad) return Unoccluded(scene, v, p, margin_m);
    const auto entry =
        EntryThroughOpening(*plane.through, *host_from_cad, v.view.centre, p, kOpeningSlackM);
    if (!entry) return false;
    return Unoccluded(
        scene, v, plane.through->host_cad_from_plane * Eigen::Vector3d(entry->x(), entry->y(), 0),
        occlusion_margin_m);
  }
};

TexelVisibility VisibilityOf(const RayCaster& scene, const TexturePlane& plane,
                             double occlusion_margin_m) {
  TexelVisibility visible{scene, plane, std::nullopt, occlusion_margin_m};
  if (plane.through) visible.host_from_cad = plane.through->host_cad_from_plane.inverse();
  return visible;
}

// What every stage of OrthoTexture reads about the plane it textures.
struct OrthoInputs {
  const TexturePlane& plane;
  const TextureOptions& options;
  const RayCaster& scene;
  const TexelGrid& grid;
  const std::vector<View>& views;
  const TexelVisibility& visible;
  double cos_min = 1;      // of options.max_view_angle_deg
  double cos_grazing = 1;  // of options.cad_face_grazing_angle_deg
  double margin_px = 0;    // options.image_margin_px
};

// The label pass's outcome.
struct TexelLabels {
  cv::Mat labels;            // CV_16S: per texel its view (index into views), -1 for none
  cv::Mat offset;            // CV_32F: metres along the outward normal of the texel's sample point
  std::int64_t proxied = 0;  // texels labelled at a proud CAD face's front (offset > 0)
};

// The views that may see some point of a tile, best score bound first (view_cull.hpp).
struct Candidates {
  std::vector<int> views;     // indices into OrthoInputs::views
  std::vector<double> bound;  // each one's ScoreBound over the tile, descending
};

// Texels are labelled in square tiles, each against the views that may see some point of it.
constexpr int kTile = 16;

// The texels [i0, i1) x [j0, j1) of the grid.
struct Tile {
  int i0 = 0, j0 = 0, i1 = 0, j1 = 0;
};

Tile TileAt(const TexelGrid& grid, int tx, int ty) {
  return {tx * kTile, ty * kTile, std::min(grid.width, (tx + 1) * kTile),
          std::min(grid.height, (ty + 1) * kTile)};
}

// How far out along the normal a texel's sample point can move: to a proud face's front (up to
// proud_reach_m and the 7 mm LabelUnseenTexel adds).
double ProudReach(const OrthoInputs& in) {
  return in.options.proud_reach_m > 0 && !in.plane.through ? in.options.proud_reach_m + 0.01 : 0.0;
}

// The corners of tile t's sample points: its texel centres, and those points up to reach out along
// the normal (*n of them, 4 or 8).
std::array<Eigen::Vector3d, 8> TileHull(const TexelGrid& grid, const Tile& t, double reach,
                                        int* n) {
  std::array<Eigen::Vector3d, 8> corners;
  *n = 0;
  for (int i : {t.i0, t.i1 - 1})
    for (int j : {t.j0, t.j1 - 1}) {
      corners[(*n)++] = grid.Centre(i, j);
      if (reach > 0) corners[(*n)++] = grid.Centre(i, j) + reach * grid.outward;
    }
  return corners;
}

// The views that may see a sample point of tile t within cos_limit (TileHull's, up to reach out).
Candidates TileViews(const OrthoInputs& in, const Tile& t, double cos_limit, double reach) {
  const TexelGrid& grid = in.grid;
  int n = 0;
  const std::array<Eigen::Vector3d, 8> corners = TileHull(grid, t, reach, &n);
  const std::span<const Eigen::Vector3d> hull(corners.data(), n);
  std::vector<std::pair<double, int>> found;
  for (int v = 0; v < static_cast<int>(in.views.size()); ++v) {
    const View& view = in.views[v];
    if (MaySee(view.view, view.bounds, hull, grid.outward, cos_limit))
      found.emplace_back(ScoreBound(view.view, hull, grid.outward, view.focal), v);
  }
  std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  Candidates out;
  for (const auto& [bound, v] : found) {
    out.views.push_back(v);
    out.bound.push_back(bound);
  }
  return out;
}

// The least cosine any BestView call of the label pass uses.
double LeastCosine(const OrthoInputs& in) {
  return in.plane.plane < 0 ? std::min(in.cos_min, in.cos_grazing) : in.cos_min;
}

// The views of candidates that see p within cos_limit, best score first, scored lazily: in the
// order of their bounds, no further than where the next bound falls below the best score in hand.
// Its order is the one scoring every view would give (ties to the lower view index).
class ViewRanking {
 public:
  void Start(const OrthoInputs& in, const Candidates& candidates, const Eigen::Vector3d& p,
             double cos_limit) {
    in_ = &in;
    candidates_ = &candidates;
    p_ = p;
    cos_limit_ = cos_limit;
    scored_.clear();
    next_ = 0;
  }
  const Eigen::Vector3d& point() const { return p_; }

  // The best-scoring view not yet rejected, or -1 when none is left.
  int Top() {
    double best_score = 0;
    for (const auto& [s, v] : scored_) best_score = std::max(best_score, s);
    Eigen::Vector2d px;
    const size_t n = candidates_->views.size();
    for (; next_ < n && candidates_->bound[next_] >= best_score; ++next_) {
      const int v = candidates_->views[next_];
      if (const double s = ViewScore(in_->views[v], in_->grid, p_, cos_limit_, in_->margin_px, &px);
          s > 0) {
        scored_.emplace_back(s, v);
        best_score = std::max(best_score, s);
      }
    }
    if (scored_.empty()) return -1;
    top_ =
        std::max_element(scored_.begin(), scored_.end(),
                         [](const auto& a, const auto& b) {
                           return a.first < b.first || (a.first == b.first && a.second > b.second);
                         }) -
        scored_.begin();
    return scored_[top_].second;
  }
  // The view Top returned is occluded: the next one.
  void RejectTop() {
    scored_[top_] = scored_.back();
    scored_.pop_back();
  }

 private:
  const OrthoInputs* in_ = nullptr;
  const Candidates* candidates_ = nullptr;
  Eigen::Vector3d p_ = Eigen::Vector3d::Zero();
  double cos_limit_ = 1;
  std::vector<std::pair<double, int>> scored_;
  size_t next_ = 0;
  std::ptrdiff_t top_ = 0;
};

// The best-scoring view of candidates that sees p within cos_limit and unoccluded by margin_m, or
// -1. Occlusion rays are cast best view first, so a texel usually costs one ray.
int BestView(const OrthoInputs& in, const Candidates& candidates, const Eigen::Vector3d& p,
             double margin_m, double cos_limit, ViewRanking* ranking) {
  ranking->Start(in, candidates, p, cos_limit);
  for (int v; (v = ranking->Top()) >= 0; ranking->RejectTop())
    if (in.visible(in.views[v], p, margin_m)) return v;
  return -1;
}

// Texel (i, j)'s view of candidates when none sees it within max_view_angle_deg, or -1: the
// grazing views of a CAD face chart or a reveal, else a proud CAD face's front (then *offset_m
// takes how far its sample point moved out along the normal and *proxied counts it).
int LabelUnseenTexel(const OrthoInputs& in, const Candidates& candidates, int i, int j,
                     ViewRanking* ranking, float* offset_m, std::int64_t* proxied) {
  const TexelGrid& grid = in.grid;
  const TextureOptions& options = in.options;
  const Eigen::Vector3d p = grid.Centre(i, j);
  int v = -1;
  // A CAD face chart (a column's side) is often seen only edge-on by a drone flying along the
  // facade: a texel no view sees within max_view_angle_deg takes the best grazing view. So
  // do the reveals of a window opening (plane -1 too), which every view sees obliquely.
  if (in.plane.plane < 0 && in.cos_grazing < in.cos_min)
    v = BestView(in, candidates, p, options.occlusion_margin_m, in.cos_grazing, ranking);
  if (v < 0 && options.proud_reach_m > 0 && !in.plane.through) {
    if (const auto hit =
            in.scene.FirstHit(p + 0.005 * grid.outward, grid.outward, 0, options.proud_reach_m)) {
      const float along = static_cast<float>(hit->distance + 0.005 + 0.002);
      v = BestView(in, candidates, p + along * grid.outward, 0.004, in.cos_min, ranking);
      if (v >= 0) {
        *offset_m = along;
        (*proxied)++;
      }
    }
  }
  return v;
}

// Each texel's best view within max_view_angle_deg, for the texels of a tile at once: every round
// casts each unresolved texel's occlusion ray towards its best view not yet found occluded, the
// rays towards one view as one coherent stream (RayCaster::OccludedTowards). The same views as
// BestView one texel at a time. *view: per texel of the tile, row by row, its view or -1.
void BestViewsOfTile(const OrthoInputs& in, const Candidates& candidates, const Tile& t,
                     std::vector<ViewRanking>* rankings, std::vector<int>* view) {
  const int w = t.i1 - t.i0, count = w * (t.j1 - t.j0);
  if (static_cast<int>(rankings->size()) < count) rankings->resize(count);
  view->assign(count, -1);
  std::vector<std::pair<int, int>> pending;  // (its best view, texel)
  std::vector<int> unresolved(count);
  for (int k = 0; k < count; ++k) {
    (*rankings)[k].Start(in, candidates, in.grid.Centre(t.i0 + k % w, t.j0 + k / w), in.cos_min);
    unresolved[k] = k;
  }
  std::vector<Eigen::Vector3d> targets;
  while (!unresolved.empty()) {
    pending.clear();
    for (int k : unresolved)
      if (const int v = (*rankings)[k].Top(); v >= 0) pending.emplace_back(v, k);
    std::sort(pending.begin(), pending.end());
    unresolved.clear();
    for (size_t a = 0, b; a < pending.size(); a = b) {
      const int v = pending[a].first;
      for (b = a; b < pending.size() && pending[b].first == v; ++b) {
      }
      targets.clear();
      for (size_t r = a; r < b; ++r) targets.push_back((*rankings)[pending[r].second].point());
      std::unique_ptr<bool[]> occluded(new bool[targets.size()]);
      in.scene.OccludedTowards(in.views[v].view.centre, targets, in.options.occlusion_margin_m,
                               std::span<bool>(occluded.get(), targets.size()));
      for (size_t r = a; r < b; ++r) {
        const int k = pending[r].second;
        if (!occluded[r - a]) {
          (*view)[k] = v;
        } else {
          (*rankings)[k].RejectTop();
          unresolved.push_back(k);
        }
      }
    }
  }
}

// 1. Labels. A texel that no view sees because a CAD element stands proud of the plane in front
// of it (a slab edge or a column with no fitted plane of its own) takes the colour of that
// element's front face: its sample point moves out along the normal to the face, so that the
// planar model shows the proud face where it stands instead of a hole.
TexelLabels LabelTexels(const OrthoInputs& in) {
  const TexelGrid& grid = in.grid;
  TexelLabels out;
  out.labels = cv::Mat(grid.height, grid.width, CV_16S, cv::Scalar(-1));
  out.offset = cv::Mat(grid.height, grid.width, CV_32F, cv::Scalar(0));
  std::vector<std::int64_t> proxied_rows(grid.height, 0);
  const int tiles_x = (grid.width + kTile - 1) / kTile;
  const int tiles_y = (grid.height + kTile - 1) / kTile;
  const double cos_limit = LeastCosine(in), reach = ProudReach(in);
  ParallelFor(tiles_y, in.options.threads, [&](int ty) {
    std::vector<ViewRanking> rankings;
    std::vector<int> view;
    for (int tx = 0; tx < tiles_x; ++tx) {
      const Tile t = TileAt(grid, tx, ty);
      // The texel centres' views, their bounds tight; the fallbacks' (grazing views, proud faces'
      // fronts) only for a tile that needs them.
      const Candidates candidates = TileViews(in, t, in.cos_min, 0.0);
      std::optional<Candidates> fallback;
      const int w = t.i1 - t.i0;
      // A chart seen through an opening tests its rays one by one (TexelVisibility).
      if (in.plane.through) {
        view.assign(w * (t.j1 - t.j0), -1);
        if (rankings.empty()) rankings.resize(1);
        for (size_t k = 0; k < view.size(); ++k)
          view[k] = BestView(in, candidates, grid.Centre(t.i0 + k % w, t.j0 + k / w),
                             in.options.occlusion_margin_m, in.cos_min, &rankings[0]);
      } else {
        BestViewsOfTile(in, candidates, t, &rankings, &view);
      }
      for (int j = t.j0; j < t.j1; ++j) {
        std::int16_t* row = out.labels.ptr<std::int16_t>(j);
        float* row_offset = out.offset.ptr<float>(j);
        for (int i = t.i0; i < t.i1; ++i) {
          int v = view[(j - t.j0) * w + (i - t.i0)];
          if (v < 0) {
            if (!fallback) fallback = TileViews(in, t, cos_limit, reach);
            v = LabelUnseenTexel(in, *fallback, i, j, &rankings[0], &row_offset[i],
                                 &proxied_rows[j]);
          }
          row[i] = static_cast<std::int16_t>(v);
        }
      }
    }
  });
  for (auto n : proxied_rows) out.proxied += n;
  return out;
}

// Where texel (i, j) is sampled: its centre, moved out to a proud face's front where labelled so.
Eigen::Vector3d SamplePoint(const TexelGrid& grid, const cv::Mat& offset, int i, int j) {
  return Eigen::Vector3d(grid.Centre(i, j) + offset.at<float>(j, i) * grid.outward);
}

// Each view's label region (*region, per view), for sampling and the blender; returns the views
// that label any texel.
std::vector<int> LabelRegions(const cv::Mat& labels, int view_count,
                              std::vector<cv::Rect>* region) {
  region->assign(view_count, cv::Rect());
  std::vector<std::int64_t> count(view_count, 0);
  for (int j = 0; j < labels.rows; ++j) {
    const std::int16_t* row = labels.ptr<std::int16_t>(j);
    for (int i = 0; i < labels.cols; ++i)
      if (row[i] >= 0) {
        (*region)[row[i]] |= cv::Rect(i, j, 1, 1);
        count[row[i]]++;
      }
  }
  std::vector<int> used;
  for (int v = 0; v < view_count; ++v)
    if (count[v] > 0) used.push_back(v);
  return used;
}

// 2. The hard mosaic, one view at a time (its image decoded once); grey where no view labels a
// texel. Errors: an unreadable keyframe image.
Result<cv::Mat> HardMosaic(const OrthoInputs& in, const TexelLabels& labels,
                           const std::vector<cv::Rect>& region, const std::vector<int>& used,
                           KeyframeImageCache& images) {
  const TexelGrid& grid = in.grid;
  cv::Mat mosaic(grid.height, grid.width, CV_8UC3, cv::Scalar::all(128));
  std::string load_error;
  std::mutex load_mutex;
  ParallelFor(static_cast<int>(used.size()), in.options.threads, [&](int u) {
    const int v = used[u];
    auto image = images.Get(in.views[v].keyframe);
    if (!image) {
      std::lock_guard<std::mutex> lock(load_mutex);
      load_error = image.error().message;
      return;
    }
    const cv::Mat& img = **image;
    const cv::Rect r = region[v];
    for (int j = r.y; j < r.y + r.height; ++j) {
      const std::int16_t* row = labels.labels.ptr<std::int16_t>(j);
      cv::Vec3b* dst = mosaic.ptr<cv::Vec3b>(j);
      for (int i = r.x; i < r.x + r.width; ++i) {
        if (row[i] != v) continue;
        const Eigen::Vector3d p = SamplePoint(grid, labels.offset, i, j);
        Eigen::Vector2d px =
            ProjectIntoView(in.views[v].view, p, {.margin_px = in.margin_px}).pixel;
        const cv::Vec3f c = SampleTexel(img, in.views[v], grid, p, px, in.options.texel_samples);
        dst[i] = cv::Vec3b(cv::saturate_cast<uchar>(c[0]), cv::saturate_cast<uchar>(c[1]),
                           cv::saturate_cast<uchar>(c[2]));
      }
    }
  });
  if (!load_error.empty()) return Error{load_error};
  return mosaic;
}

// The blender's levels: a reveal is a dozen texels wide, so fewer bands than the walls get.
int BandsFor(const TexturePlane& plane, const TexelGrid& grid, int blend_bands) {
  int bands = blend_bands;
  while (plane.through && bands > 0 && (2 << bands) > std::min(grid.width, grid.height)) --bands;
  return bands;
}

// One view's input to the multi-band blender, over rect.
struct SeamFeed {
  cv::Mat bgr;   // CV_16SC3
  cv::Mat mask;  // CV_8U, 255 on the view's label region
  cv::Rect rect;
};

// A feed of view v over feed->rect: its mosaic texels where `mine` (CV_8U over the rect) is set,
// its own samples where `own` is set and it sees the facade (so that the blended bands never mix
// in a column that hides the wall from it), the hole-filled context elsewhere.
void FillSeamFeed(const OrthoInputs& in, const TexelLabels& labels, const cv::Mat& mosaic,
                  const cv::Mat& context, int v, const cv::Mat& mine, const cv::Mat& own,
                  const cv::Mat& img, SeamFeed* out) {
  const TexelGrid& grid = in.grid;
  const View& view = in.views[v];
  const cv::Rect r = out->rect;
  cv::Mat feed(r.size(), CV_16SC3);
  // A texel the view may sample, waiting for its occlusion ray.
  struct Candidate {
    int i, j;
    Eigen::Vector3d p;
    Eigen::Vector2d px;
    bool proud;  // sampled at a proud face's front: its ray stops 4 mm short
  };
  std::vector<Candidate> pending;
  std::vector<Eigen::Vector3d> targets;
  auto sample = [&](const Candidate& c) {
    const cv::Vec3f colour = SampleTexel(img, view, grid, c.p, c.px, in.options.texel_samples);
    feed.at<cv::Vec3s>(c.j - r.y, c.i - r.x) =
        cv::Vec3s(static_cast<short>(colour[0] + 0.5f), static_cast<short>(colour[1] + 0.5f),
                  static_cast<short>(colour[2] + 0.5f));
  };
  // Tile by tile: where the view cannot see the tile, its texels are the mosaic's or the context's;
  // the occlusion rays of the rest go out as one stream per margin (RayCaster::OccludedTowards).
  for (int ty = r.y / kTile; ty <= (r.y + r.height - 1) / kTile; ++ty)
    for (int tx = r.x / kTile; tx <= (r.x + r.width - 1) / kTile; ++tx) {
      const Tile t = TileAt(grid, tx, ty);
      int n = 0;
      const std::array<Eigen::Vector3d, 8> corners = TileHull(grid, t, ProudReach(in), &n);
      const bool may_see =
          MaySee(view.view, view.bounds, std::span(corners.data(), n), grid.outward, in.cos_min);
      pending.clear();
      for (int j = std::max(t.j0, r.y); j < std::min(t.j1, r.y + r.height); ++j) {
        const cv::Vec3b* mos = mosaic.ptr<cv::Vec3b>(j);
        const cv::Vec3b* ctx = context.ptr<cv::Vec3b>(j);
        cv::Vec3s* dst = feed.ptr<cv::Vec3s>(j - r.y);
        const std::uint8_t* m = mine.ptr<std::uint8_t>(j - r.y);
        const std::uint8_t* o = own.ptr<std::uint8_t>(j - r.y);
        for (int i = std::max(t.i0, r.x); i < std::min(t.i1, r.x + r.width); ++i) {
          const cv::Vec3b& c = m[i - r.x] ? mos[i] : ctx[i];
          dst[i - r.x] = cv::Vec3s(c[0], c[1], c[2]);
          if (m[i - r.x] || !may_see || !o[i - r.x]) continue;
          Candidate candidate{
              i, j, SamplePoint(grid, labels.offset, i, j), {}, labels.offset.at<float>(j, i) > 0};
          if (ViewScore(view, grid, candidate.p, in.cos_min, in.margin_px, &candidate.px) > 0)
            pending.push_back(candidate);
        }
      }
      if (in.plane.through) {  // rays through the opening, one by one (TexelVisibility)
        for (const Candidate& c : pending)
          if (in.visible(view, c.p, c.proud ? 0.004 : in.options.occlusion_margin_m)) sample(c);
        continue;
      }
      for (const bool proud : {false, true}) {
        targets.clear();
        for (const Candidate& c : pending)
          if (c.proud == proud) targets.push_back(c.p);
        if (targets.empty()) continue;
        std::unique_ptr<bool[]> occluded(new bool[targets.size()]);
        in.scene.OccludedTowards(view.view.centre, targets,
                                 proud ? 0.004 : in.options.occlusion_margin_m,
                                 std::span<bool>(occluded.get(), targets.size()));
        size_t k = 0;
        for (const Candidate& c : pending)
          if (c.proud == proud && !occluded[k++]) sample(c);
      }
    }
  out->bgr = feed;
  out->mask = mine.clone();
}

// View v's feeds: one per cluster of its labels (texels within twice the blur's reach of one
// another), each over the cluster's box grown by the reach. A view's labels are often a block and
// a few slivers far from it (a slab edge's row, a column's side), whose one box would be several
// times the block; the multi-band blender's time goes with the boxes' area (8.6 times the plane's
// on the paper site's largest wall in one box per view, 5.0 times in clusters).
std::vector<SeamFeed> FeedsOfView(const OrthoInputs& in, const TexelLabels& labels,
                                  const cv::Rect& region, int v, const cv::Mat& mosaic,
                                  const cv::Mat& context, int reach, const cv::Mat& img) {
  const cv::Rect whole(0, 0, in.grid.width, in.grid.height);
  const cv::Rect r = cv::Rect(region.x - reach, region.y - reach, region.width + 2 * reach,
                              region.height + 2 * reach) &
                     whole;
  const cv::Mat labelled = labels.labels(r) == v;
  // Own samples are wanted within the blur's reach of the labels only; farther out the context
  // serves.
  cv::Mat near, cluster, stats, centroids;
  cv::dilate(labelled, near,
             cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * reach + 1, 2 * reach + 1)));
  const int clusters = cv::connectedComponentsWithStats(near, cluster, stats, centroids, 8, CV_32S);
  std::vector<SeamFeed> feeds;
  for (int c = 1; c < clusters; ++c) {
    const cv::Rect box(stats.at<int>(c, cv::CC_STAT_LEFT), stats.at<int>(c, cv::CC_STAT_TOP),
                       stats.at<int>(c, cv::CC_STAT_WIDTH), stats.at<int>(c, cv::CC_STAT_HEIGHT));
    const cv::Mat mine = labelled(box) & (cluster(box) == c);
    SeamFeed feed;
    feed.rect = box + r.tl();
    FillSeamFeed(in, labels, mosaic, context, v, mine, near(box), img, &feed);
    feeds.push_back(std::move(feed));
  }
  return feeds;
}

// Every used view's feeds, in the order of used.
std::vector<SeamFeed> SeamFeeds(const OrthoInputs& in, const TexelLabels& labels,
                                const std::vector<cv::Rect>& region, const std::vector<int>& used,
                                const cv::Mat& mosaic, const cv::Mat& context, int bands,
                                KeyframeImageCache& images) {
  const int reach = (1 << bands) + 2;
  std::vector<std::vector<SeamFeed>> per_view(used.size());
  ParallelFor(static_cast<int>(used.size()), in.options.threads, [&](int u) {
    const int v = used[u];
    auto image = images.Get(in.views[v].keyframe);
    if (!image) return;  // reported by step 2 already
    per_view[u] = FeedsOfView(in, labels, region[v], v, mosaic, context, reach, **image);
  });
  std::vector<SeamFeed> feeds;
  for (auto& f : per_view)
    for (SeamFeed& feed : f) feeds.push_back(std::move(feed));
  return feeds;
}

// The feeds blended over whole (CV_16SC3); the feeds are released as they go in.
cv::Mat BlendFeeds(std::vector<SeamFeed>* feeds, int bands, const cv::Rect& whole) {
  cv::detail::MultiBandBlender blender(false, bands);
  blender.prepare(whole);
  for (SeamFeed& feed : *feeds) {
    blender.feed(feed.bgr, feed.mask, feed.rect.tl());
    feed.bgr.release();
    feed.mask.release();
  }
  cv::Mat blended, blended_mask;
  blender.blend(blended, blended_mask);
  return blended;
}

}  // namespace

void CountSeenTexels(const SpatialDatabase& db, const TexturePlane& plane,
                     const TextureOptions& options, const cv::Mat& textured, int stride,
                     std::int64_t* seen, std::int64_t* textured_seen) {
  const TexelGrid grid = GridOf(plane, options.texel_size_m);
  std::vector<ImageProjector> projectors;
  const std::vector<View> views = ViewsOf(db, plane, options.image_margin_px, &projectors);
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
  const std::vector<View> views =
      ViewsOf(db, plane, options.image_margin_px, &projectors, corrections);
  const TexelVisibility visible = VisibilityOf(db.scene(), plane, options.occlusion_margin_m);
  const double cos_min = std::cos(options.max_view_angle_deg * std::numbers::pi / 180);
  const double cos_grazing = std::cos(options.cad_face_grazing_angle_deg * std::numbers::pi / 180);
  const OrthoInputs in{.plane = plane,
                       .options = options,
                       .scene = db.scene(),
                       .grid = grid,
                       .views = views,
                       .visible = visible,
                       .cos_min = cos_min,
                       .cos_grazing = cos_grazing,
                       .margin_px = options.image_margin_px};

  // 1. Labels, and each view's label region for sampling and the blender.
  const TexelLabels labels = LabelTexels(in);
  std::vector<cv::Rect> region;
  const std::vector<int> used =
      LabelRegions(labels.labels, static_cast<int>(views.size()), &region);
  out.report.views_used = static_cast<int>(used.size());
  out.mask = cv::Mat(labels.labels >= 0);
  out.report.textured_texels = cv::countNonZero(out.mask);
  out.report.seen_texels = out.report.textured_texels - labels.proxied;

  // 2. The hard mosaic.
  const Result<cv::Mat> mosaic = HardMosaic(in, labels, region, used, images);
  if (!mosaic) return mosaic.error();
  const int bands = BandsFor(plane, grid, options.blend_bands);
  if (bands <= 0 || used.size() <= 1) {
    out.bgr = *mosaic;
    return out;
  }

  // 3. Multi-band seams. Each view's feed covers its region grown by the blur's reach.
  const cv::Mat context = FillHoles(*mosaic, out.mask);
  std::vector<SeamFeed> feeds =
      SeamFeeds(in, labels, region, used, *mosaic, context, bands, images);
  const cv::Rect whole(0, 0, grid.width, grid.height);
  const cv::Mat blended = BlendFeeds(&feeds, bands, whole);
  blended(whole).convertTo(out.bgr, CV_8UC3);
  mosaic->copyTo(out.bgr, ~out.mask);  // holes stay grey
  return out;
}

}  // namespace plumbline::texture_detail
