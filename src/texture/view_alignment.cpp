// Photometric per-keyframe alignment (view_alignment.hpp). Per large plane: a coarse footprint of
// each candidate view (which cells of a grid over the rectangle it sees on the facade surface),
// pairs of views with their most-overlapping partners in each direction, one to a few square
// patches per pair where both see the surface (view_alignment_patches.cpp); both views are
// resampled into each patch (bilinear, grey, half a texel per sample) and their shift measured by
// masked Lucas-Kanade (translation; gain and bias normalised out). Then one least-squares solve
// over all planes' measurements, robustified by dropping the outliers once
// (view_alignment_solve.cpp).
#include "view_alignment.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <map>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Dense>
#include <opencv2/imgproc.hpp>

#include "plane_texture.hpp"
#include "plumbline/cad/visibility.hpp"
#include "plumbline/geometry/image_projector.hpp"
#include "plumbline/image/bilinear.hpp"
#include "plumbline/util/parallel.hpp"
#include "view_alignment_stages.hpp"

namespace plumbline::texture_detail {
namespace alignment {

bool SeesSurface(const RayCaster& scene, const KeyframeView& v, const PlaneFrame& f,
                 const Eigen::Vector3d& p, double cos_min, double margin_px) {
  // A ray's first CAD hit this close to the plane point sees it.
  constexpr double kSurfaceMarginM = 0.05;
  const VisibilityOptions in_view{.margin_px = margin_px, .min_cos_grazing = cos_min};
  if (!FacesView(v, p, f.outward, in_view) || !ProjectIntoView(v, p, in_view).visible())
    return false;
  // Not an occlusion test (Unoccluded): the first hit must be the surface itself, not the glass or
  // the reveals behind an opening.
  const Eigen::Vector3d to_camera = v.centre - p;
  const double d = to_camera.norm();
  const auto hit = scene.FirstHit(v.centre, -to_camera / d, 0, d + kSurfaceMarginM);
  return hit && hit->distance > d - kSurfaceMarginM;
}

PatchGeometry PatchGeometryOf(const TextureOptions& options) {
  PatchGeometry g;
  g.cos_min = std::cos(options.align_max_view_angle_deg * std::numbers::pi / 180);
  g.sample = 0.5 * options.texel_size_m;
  g.n = std::max(32, static_cast<int>(std::lround(options.align_patch_m / g.sample)));
  g.patch_m = g.n * g.sample;
  g.cell = g.patch_m / kCellsPerPatch;
  return g;
}

namespace {

constexpr int kMaskStride = 16;          // samples per surface test inside a patch
constexpr double kMinCorrelation = 0.5;  // normalised cross-correlation of the aligned patches
constexpr double kMaxShiftSamples = 4;   // a larger measured shift did not converge
constexpr double kMinValidFraction =
    0.25;                              // of a patch's samples seen on the surface by both views
constexpr double kMinIsotropy = 0.05;  // smaller / larger eigenvalue of the gradients' tensor
constexpr int kMaxLkIterations = 20;
constexpr double kLkStepSamples = 0.005;  // converged when a step is below this
// Samples this close to where a view does not see the surface are not measured on: the as-built
// deviates from the design by centimetres (its window openings are wider than the CAD's).
constexpr double kClearanceM = 0.2;
constexpr int kChunk = 64;  // jobs measured between progress reports and cancellation checks

// The pixel of p through the field-of-view guard alone: the linearisation at a patch centre may
// reach past the image border.
std::optional<Eigen::Vector2d> ProjectGuarded(const KeyframeView& v, const Eigen::Vector3d& p) {
  const VisibilityResult r = ProjectIntoView(v, p, {.margin_px = -1e6});
  return r.visible() ? std::optional<Eigen::Vector2d>(r.pixel) : std::nullopt;
}

// The corrected pixel of every kNodeStep-th sample of a patch (and one past its far edges), where
// the guarded projection (ProjectIntoView's, margin 1 px) passes. Within a cell of four such nodes
// the samples' pixels are interpolated bilinearly. The projection's curvature over a cell (2 cm on
// the facade) is estimated, from its second derivative at drone distances, to move a pixel by well
// under 0.01 px; measured on the paper site, the solved corrections moved by 1e-4 px (residual
// 0.17622 px before and after). The projection was about half of the patch's time (perf).
constexpr int kNodeStep = 4;

struct PatchNodes {
  int count = 0;                                  // per side
  std::vector<Eigen::Vector2d> px;                // row by row
  std::vector<char> ok;                           // projection passed
  Eigen::Vector3d origin_in_cam, step_x, step_y;  // sample (0, 0) and one sample along each axis
};

PatchNodes ProjectNodes(const KeyframeView& v, const ViewCorrection& correction,
                        const PlaneFrame& f, double x0, double y0, double sample, int n) {
  PLUMBLINE_CHECK(v.projector, "the patch projection needs the view's ImageProjector");
  PatchNodes nodes;
  nodes.count = (n + kNodeStep - 1) / kNodeStep + 1;
  nodes.origin_in_cam = v.InCamera(f.At(x0 + 0.5 * sample, y0 + 0.5 * sample));
  nodes.step_x = v.InCamera(f.At(sample, 0)) - v.InCamera(f.At(0, 0));
  nodes.step_y = v.InCamera(f.At(0, sample)) - v.InCamera(f.At(0, 0));
  nodes.px.resize(nodes.count * nodes.count);
  nodes.ok.resize(nodes.count * nodes.count);
  for (int b = 0; b < nodes.count; ++b)
    for (int a = 0; a < nodes.count; ++a) {
      const Eigen::Vector3d p_in_cam =
          nodes.origin_in_cam + (a * kNodeStep) * nodes.step_x + (b * kNodeStep) * nodes.step_y;
      const auto px = v.projector->Project(p_in_cam, 1.0);
      const int k = b * nodes.count + a;
      nodes.ok[k] = px.has_value();
      if (px) nodes.px[k] = *px + correction.At(*px);
    }
  return nodes;
}

// The n x n patch with top-left (x0, y0) (plane metres) of view v's image, grey (CV_32F), and the
// samples v sees on the surface (CV_8U, 255).
void RenderPatch(const cv::Mat& bgr, const KeyframeView& v, const ViewCorrection& correction,
                 const PlaneFrame& f, const RayCaster& scene, double x0, double y0, double sample,
                 int n, double cos_min, cv::Mat* grey, cv::Mat* mask) {
  grey->create(n, n, CV_32F);
  *mask = cv::Mat(n, n, CV_8U, cv::Scalar(0));
  const PatchNodes nodes = ProjectNodes(v, correction, f, x0, y0, sample, n);
  for (int j = 0; j < n; ++j) {
    float* g = grey->ptr<float>(j);
    std::uint8_t* m = mask->ptr<std::uint8_t>(j);
    const int b = j / kNodeStep;
    const double fy = static_cast<double>(j % kNodeStep) / kNodeStep;
    for (int i = 0; i < n; ++i) {
      const int a = i / kNodeStep, k = b * nodes.count + a;
      std::optional<Eigen::Vector2d> q;
      if (nodes.ok[k] && nodes.ok[k + 1] && nodes.ok[k + nodes.count] &&
          nodes.ok[k + nodes.count + 1]) {
        const double fx = static_cast<double>(i % kNodeStep) / kNodeStep;
        q = (1 - fy) * ((1 - fx) * nodes.px[k] + fx * nodes.px[k + 1]) +
            fy * ((1 - fx) * nodes.px[k + nodes.count] + fx * nodes.px[k + nodes.count + 1]);
      } else if (const auto px = v.projector->Project(
                     nodes.origin_in_cam + i * nodes.step_x + j * nodes.step_y, 1.0)) {
        q = *px + correction.At(*px);  // near the image's border: each sample projected
      }
      if (!q) {
        g[i] = 0;
        continue;
      }
      const cv::Vec3f c = SampleBilinear(bgr, q->x(), q->y());
      g[i] = 0.114f * c[0] + 0.587f * c[1] + 0.299f * c[2];
      m[i] = 255;
    }
  }
  // The surface test on blocks of kMaskStride samples, over the patch grown by the clearance, and
  // then the clearance taken off every block that fails: the as-built openings are wider than the
  // design's (a window's glass and reveals seen past the CAD opening would move with parallax).
  const double block_m = kMaskStride * sample;
  const int grow = static_cast<int>(std::ceil(kClearanceM / block_m));
  const int blocks = (n + kMaskStride - 1) / kMaskStride + 2 * grow;
  cv::Mat surface(blocks, blocks, CV_8U);
  for (int bj = 0; bj < blocks; ++bj)
    for (int bi = 0; bi < blocks; ++bi) {
      const double x = x0 + (bi - grow + 0.5) * block_m, y = y0 + (bj - grow + 0.5) * block_m;
      surface.at<std::uint8_t>(bj, bi) =
          SeesSurface(scene, v, f, f.At(x, y), cos_min, -1e6) ? 255 : 0;
    }
  if (grow > 0)
    cv::erode(surface, surface,
              cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * grow + 1, 2 * grow + 1)));
  for (int bj = grow; bj < blocks - grow; ++bj)
    for (int bi = grow; bi < blocks - grow; ++bi)
      if (!surface.at<std::uint8_t>(bj, bi))
        (*mask)(cv::Rect((bi - grow) * kMaskStride, (bj - grow) * kMaskStride, kMaskStride,
                         kMaskStride) &
                cv::Rect(0, 0, n, n)) = 0;
}

// A grey patch's bilinear value; MeasureShift samples at least 4 samples inside the patch (its
// mask's border exceeds the largest shift), where the sampler's clamping never acts.
inline float Bilinear(const cv::Mat& img, double x, double y) {
  return InterpolateBilinear<float>(x, y, img.cols, img.rows,
                                    [&](int i, int j) { return img.ptr<float>(j)[i]; });
}

// The shift t (samples) with a(x) ~ gain * b(x + t) + bias over the mask, and the normalised
// cross-correlation reached; nullopt when it does not converge, the patch's texture is
// one-directional or the correlation is poor. Gain and bias are taken out once (both patches
// normalised over the mask); then Gauss-Newton from zero with a's gradients (the Hessian is fixed,
// each step one bilinear lookup of b per sample: b(x + t) ~ a(x) near the solution).
std::optional<Eigen::Vector2d> MeasureShift(const cv::Mat& a_in, const cv::Mat& b_in,
                                            const cv::Mat& mask, double* rho) {
  std::vector<cv::Point> pts;
  cv::findNonZero(mask, pts);
  if (pts.size() < 100) return std::nullopt;
  cv::Scalar mean_a, std_a, mean_b, std_b;
  cv::meanStdDev(a_in, mean_a, std_a, mask);
  cv::meanStdDev(b_in, mean_b, std_b, mask);
  if (std_a[0] < 1 || std_b[0] < 1) return std::nullopt;  // no texture
  cv::Mat a, b;
  a_in.convertTo(a, CV_32F, 1 / std_a[0], -mean_a[0] / std_a[0]);
  b_in.convertTo(b, CV_32F, 1 / std_b[0], -mean_b[0] / std_b[0]);
  cv::Mat gx, gy;
  cv::Sobel(a, gx, CV_32F, 1, 0, 1, 0.5);  // central differences
  cv::Sobel(a, gy, CV_32F, 0, 1, 1, 0.5);
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  for (const cv::Point& q : pts) {
    const double x = gx.at<float>(q), y = gy.at<float>(q);
    H(0, 0) += x * x, H(0, 1) += x * y, H(1, 1) += y * y;
  }
  H(1, 0) = H(0, 1);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(H);
  if (eig.eigenvalues()[0] < kMinIsotropy * eig.eigenvalues()[1] || eig.eigenvalues()[0] <= 0)
    return std::nullopt;
  const Eigen::Matrix2d H_inv = H.inverse();
  Eigen::Vector2d t = Eigen::Vector2d::Zero();
  bool converged = false;
  for (int it = 0; it < kMaxLkIterations && !converged; ++it) {
    Eigen::Vector2d g = Eigen::Vector2d::Zero();
    for (const cv::Point& q : pts) {
      const double r = Bilinear(b, q.x + t.x(), q.y + t.y()) - a.at<float>(q);
      g.x() += gx.at<float>(q) * r;
      g.y() += gy.at<float>(q) * r;
    }
    const Eigen::Vector2d d = -H_inv * g;
    t += d;
    if (!t.allFinite() || t.norm() > kMaxShiftSamples) return std::nullopt;
    converged = d.norm() < kLkStepSamples;
  }
  if (!converged) return std::nullopt;
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (const cv::Point& q : pts) {
    const double va = a.at<float>(q), vb = Bilinear(b, q.x + t.x(), q.y + t.y());
    sa += va, sb += vb, saa += va * va, sbb += vb * vb, sab += va * vb;
  }
  const double n = static_cast<double>(pts.size());
  const double cov = sab - sa * sb / n, var_a = saa - sa * sa / n, var_b = sbb - sb * sb / n;
  *rho = var_a > 0 && var_b > 0 ? cov / std::sqrt(var_a * var_b) : 0;
  if (*rho < kMinCorrelation) return std::nullopt;
  return t;
}

// What every patch measurement of one pass reads.
struct MeasureInputs {
  const RayCaster& scene;
  const std::vector<KeyframeView>& views;  // per keyframe
  const std::vector<PlaneFrame>& frames;   // per Job::plane
  const ViewCorrections& corrections;      // applied while measuring
  const PatchGeometry& geometry;
};

// A view's patch, rendered (RenderPatch) and smoothed: smoothing widens Gauss-Newton's reach and
// averages the JPEG noise.
struct RenderedPatch {
  cv::Mat grey;  // CV_32F, smoothed; empty where the view's image could not be read
  cv::Mat mask;  // CV_8U
};

RenderedPatch RenderSmoothed(const cv::Mat& image, int view, const Job& job,
                             const MeasureInputs& in) {
  RenderedPatch r;
  RenderPatch(image, in.views[view], in.corrections.keyframes[view], in.frames[job.plane], in.scene,
              job.x0, job.y0, in.geometry.sample, in.geometry.n, in.geometry.cos_min, &r.grey,
              &r.mask);
  cv::GaussianBlur(r.grey, r.grey, cv::Size(7, 7), 1.0);
  return r;
}

// The shift (samples) of a job's patch from view u to view v; nullopt where too few samples are
// seen on the surface by both or MeasureShift finds none. The mask shrinks by the blur's reach and
// the largest shift so that no sample outside either view counts.
std::optional<Eigen::Vector2d> MeasurePatchShift(const RenderedPatch& u, const RenderedPatch& v,
                                                 int n) {
  cv::Mat mask = u.mask & v.mask;
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  const int border = static_cast<int>(kMaxShiftSamples) + 4;
  mask(cv::Rect(0, 0, n, border)) = 0;
  mask(cv::Rect(0, n - border, n, border)) = 0;
  mask(cv::Rect(0, 0, border, n)) = 0;
  mask(cv::Rect(n - border, 0, border, n)) = 0;
  if (cv::countNonZero(mask) < kMinValidFraction * n * n) return std::nullopt;
  double rho = 0;
  return MeasureShift(u.grey, v.grey, mask, &rho);
}

// The linearisation at the patch centre: registered pixels and d pixel / d plane point of both
// views into *meas; false where a view's projection there is guarded off or degenerate.
bool LineariseAtCentre(const Job& job, const std::vector<KeyframeView>& views, const PlaneFrame& f,
                       double patch_m, Measurement* meas) {
  const double cx = job.x0 + 0.5 * patch_m, cy = job.y0 + 0.5 * patch_m, h = 0.01;
  double scale_sum = 0;
  for (int side = 0; side < 2; ++side) {
    const KeyframeView& v = views[side == 0 ? job.u : job.v];
    auto project = [&](double x, double y) { return ProjectGuarded(v, f.At(x, y)); };
    const auto c = project(cx, cy), xp = project(cx + h, cy), xm = project(cx - h, cy),
               yp = project(cx, cy + h), ym = project(cx, cy - h);
    if (!c || !xp || !xm || !yp || !ym) return false;
    Eigen::Matrix2d J;
    J.col(0) = (*xp - *xm) / (2 * h);
    J.col(1) = (*yp - *ym) / (2 * h);
    if (std::abs(J.determinant()) < 1e-6) return false;
    (side == 0 ? meas->px_u : meas->px_v) = *c;
    (side == 0 ? meas->Jinv_u : meas->Jinv_v) = J.inverse();
    scale_sum += std::sqrt(std::abs(J.determinant()));
  }
  meas->pixels_per_m = 0.5 * scale_sum;
  return true;
}

std::optional<Measurement> MeasureJob(const RenderedPatch& u, const RenderedPatch& v,
                                      const Job& job, const MeasureInputs& in) {
  const auto t = MeasurePatchShift(u, v, in.geometry.n);
  if (!t) return std::nullopt;
  Measurement meas;
  meas.u = job.u;
  meas.v = job.v;
  meas.s_m = *t * in.geometry.sample;
  if (!LineariseAtCentre(job, in.views, in.frames[job.plane], in.geometry.patch_m, &meas))
    return std::nullopt;
  return meas;
}

void ReportProgress(const TextureOptions& options, int done, int total) {
  if (options.progress) options.progress("align", done, total);
}

int ChunkCount(const std::vector<Job>& jobs) {
  return (static_cast<int>(jobs.size()) + kChunk - 1) / kChunk;
}

// Every job measured (nullopt where it gave no measurement), kChunk jobs at a time between
// progress reports and cancellation checks. A chunk renders each (view, patch) it needs once: a
// view's patch is shared by its pairs with different partners (over all of the paper site's jobs
// 968 renders were 506 distinct; a chunk shares fewer). A job whose image cannot be read gives no
// measurement, and the error (naming the file) is added to *unreadable once. Errors: cancelled.
Result<std::vector<std::optional<Measurement>>> MeasurePass(
    const std::vector<Job>& jobs, const MeasureInputs& in, const TextureOptions& options,
    KeyframeImageCache& images, int pass, int passes, std::vector<std::string>* unreadable) {
  const int chunks = ChunkCount(jobs);
  std::vector<std::optional<Measurement>> measured(jobs.size());
  std::mutex load_mutex;
  using Key = std::tuple<int, int, double, double>;  // plane, view, x0, y0
  for (int chunk = 0; chunk < chunks; ++chunk) {
    ReportProgress(options, pass * chunks + chunk, passes * chunks);
    if (options.cancelled && options.cancelled()) return Error{kCancelledMessage};
    const int first = chunk * kChunk,
              last = std::min<int>(first + kChunk, static_cast<int>(jobs.size()));
    std::map<Key, int> index;
    std::vector<std::pair<int, int>> renders;  // (job, view) of each distinct patch
    std::vector<std::array<int, 2>> slots(last - first);
    for (int i = first; i < last; ++i)
      for (int side = 0; side < 2; ++side) {
        const Job& job = jobs[i];
        const int view = side == 0 ? job.u : job.v;
        auto [it, added] = index.try_emplace(Key{job.plane, view, job.x0, job.y0},
                                             static_cast<int>(renders.size()));
        if (added) renders.emplace_back(i, view);
        slots[i - first][side] = it->second;
      }
    // The chunk's images first, each decoded by one thread, so that no render waits on another's
    // decode (the cache makes a second asker wait).
    std::vector<int> views;
    for (const auto& [i, view] : renders) views.push_back(view);
    std::sort(views.begin(), views.end());
    views.erase(std::unique(views.begin(), views.end()), views.end());
    ParallelFor(static_cast<int>(views.size()), options.threads,
                [&](int k) { (void)images.Get(views[k]); });
    std::vector<RenderedPatch> rendered(renders.size());
    ParallelFor(static_cast<int>(renders.size()), options.threads, [&](int k) {
      const auto [i, view] = renders[k];
      auto image = images.Get(view);
      if (!image) {
        std::lock_guard<std::mutex> lock(load_mutex);
        if (std::find(unreadable->begin(), unreadable->end(), image.error().message) ==
            unreadable->end())
          unreadable->push_back(image.error().message);
        return;
      }
      rendered[k] = RenderSmoothed(**image, view, jobs[i], in);
    });
    ParallelFor(last - first, options.threads, [&](int i) {
      const RenderedPatch& u = rendered[slots[i][0]];
      const RenderedPatch& v = rendered[slots[i][1]];
      if (u.grey.empty() || v.grey.empty()) return;
      measured[first + i] = MeasureJob(u, v, jobs[first + i], in);
    });
  }
  std::sort(unreadable->begin(), unreadable->end());  // the threads' order is not the files'
  return measured;
}

// Every keyframe's view through its camera's projector (one per keyframe in *projectors, which
// must not grow afterwards) and its zero correction about the camera's principal point.
ViewCorrections KeyframeViewsOf(const SpatialDatabase& db, int keyframe_count,
                                std::vector<ImageProjector>* projectors,
                                std::vector<KeyframeView>* views) {
  ViewCorrections corrections;
  corrections.keyframes.resize(keyframe_count);
  projectors->reserve(keyframe_count);
  for (int k = 0; k < keyframe_count; ++k) {
    const Camera& camera = db.CameraOf(k);
    projectors->emplace_back(camera);
    const auto& g = db.Geometry(k);
    views->emplace_back(g.R, g.t, g.centre, camera, &projectors->back());
    corrections.keyframes[k].principal_px = Eigen::Vector2d(camera.cx, camera.cy);
    corrections.keyframes[k].focal_px = 0.5 * (camera.fx + camera.fy);
  }
  return corrections;
}

// The new corrections from a pass's solution; views without a kept measurement get none.
// *kept and *view_aligned: the measurements kept and the views they align. Returns the kept
// measurements' residual RMS (px).
double ApplySolution(const std::vector<Measurement>& all, const Solution& s, int dim,
                     ViewCorrections* corrections, std::vector<Measurement>* kept,
                     std::vector<char>* view_aligned) {
  std::fill(view_aligned->begin(), view_aligned->end(), 0);
  kept->clear();
  for (size_t i = 0; i < all.size(); ++i)
    if (s.keep[i]) {
      kept->push_back(all[i]);
      (*view_aligned)[all[i].u] = (*view_aligned)[all[i].v] = 1;
    }
  double sum_sq = 0;
  int count = 0;
  for (size_t i = 0; i < all.size(); ++i)
    if (s.keep[i]) sum_sq += s.residual[i] * s.residual[i], ++count;
  const double residual_rms_px = count ? std::sqrt(sum_sq / count) : 0;
  for (int k = 0; k < static_cast<int>(corrections->keyframes.size()); ++k) {
    ViewCorrection& c = corrections->keyframes[k];
    c.shift_px.setZero();
    c.scale_px = c.roll_px = 0;
    if (s.slot[k] < 0 || !(*view_aligned)[k]) continue;
    const Eigen::VectorXd p = s.theta.segment(s.slot[k] * dim, dim);
    c.shift_px = p.head<2>();
    if (dim == 4) c.scale_px = p[2], c.roll_px = p[3];
  }
  return residual_rms_px;
}

// The report's counts and shift statistics from the last pass.
void FillReport(const std::vector<Measurement>& kept, const std::vector<char>& view_aligned,
                const ViewCorrections& corrections, ViewAlignmentReport* r) {
  std::set<std::pair<int, int>> pairs_used;
  for (const auto& m : kept) pairs_used.emplace(m.u, m.v);
  r->patches_used = static_cast<int>(kept.size());
  r->pairs_used = static_cast<int>(pairs_used.size());
  std::vector<double> shifts;
  for (int k = 0; k < static_cast<int>(view_aligned.size()); ++k)
    if (view_aligned[k]) {
      const ViewCorrection& c = corrections.keyframes[k];
      r->views.push_back({k, c.shift_px.x(), c.shift_px.y(), c.scale_px, c.roll_px});
      shifts.push_back(c.shift_px.norm());
    }
  r->views_aligned = static_cast<int>(shifts.size());
  if (!shifts.empty()) {
    std::sort(shifts.begin(), shifts.end());
    r->median_shift_px = shifts[shifts.size() / 2];
    r->max_shift_px = shifts.back();
  }
}

}  // namespace
}  // namespace alignment

Result<ViewCorrections> AlignViews(const SpatialDatabase& db,
                                   const std::vector<TexturePlane>& planes,
                                   const TextureOptions& options, KeyframeImageCache& images,
                                   ViewAlignmentReport* report) {
  using namespace alignment;
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  ViewAlignmentReport local;
  ViewAlignmentReport& r = report ? *report : local;
  r = ViewAlignmentReport{};
  r.ran = true;

  // Footprints, pairs and patches per plane.
  const int keyframe_count = static_cast<int>(db.project().keyframe_cam_from_cad.size());
  std::vector<ImageProjector> projectors;
  std::vector<KeyframeView> views;
  ViewCorrections corrections = KeyframeViewsOf(db, keyframe_count, &projectors, &views);
  const RayCaster& scene = db.scene();
  const PatchGeometry geometry = PatchGeometryOf(options);
  std::vector<PlaneFrame> frames;
  const std::vector<Job> jobs = PlanJobs(scene, views, planes, options, geometry, &frames);
  if (jobs.empty()) {
    r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return corrections;
  }

  const int dim = options.align_similarity ? 4 : 2;
  const int passes = 1 + std::max(0, options.align_iterations);
  const int chunks = ChunkCount(jobs);
  std::vector<Measurement> kept;
  std::vector<char> view_aligned(keyframe_count, 0);
  for (int pass = 0; pass < passes; ++pass) {
    // Measure, with the corrections of the previous pass applied; then solve.
    const MeasureInputs inputs{scene, views, frames, corrections, geometry};
    auto measured = MeasurePass(jobs, inputs, options, images, pass, passes, &r.unreadable_images);
    if (!measured) return measured.error();
    std::vector<Measurement> all;
    for (auto& m : *measured)
      if (m) all.push_back(*m);
    r.patches_measured = static_cast<int>(all.size());
    const Solution solution = SolveCorrections(all, corrections, keyframe_count, dim);
    r.residual_rms_px = ApplySolution(all, solution, dim, &corrections, &kept, &view_aligned);
  }
  ReportProgress(options, passes * chunks, passes * chunks);
  FillReport(kept, view_aligned, corrections, &r);
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return corrections;
}

}  // namespace plumbline::texture_detail
