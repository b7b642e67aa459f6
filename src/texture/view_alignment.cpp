// Photometric per-keyframe alignment (view_alignment.hpp). Per large plane: a coarse footprint of
// each candidate view (which cells of a grid over the rectangle it sees on the facade surface),
// pairs of views with their most-overlapping partners in each direction, one to a few square
// patches per pair where both see the surface; both views are resampled into each patch
// (bilinear, grey, half a texel per sample) and their shift measured by masked Lucas-Kanade
// (translation; gain and bias normalised out). Then one least-squares solve over all planes'
// measurements, robustified by dropping the outliers once.
#include "view_alignment.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <mutex>
#include <numbers>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <opencv2/imgproc.hpp>

#include "plane_texture.hpp"
#include "plumbline/cad/visibility.hpp"
#include "plumbline/geometry/image_projector.hpp"
#include "plumbline/image/bilinear.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline::texture_detail {
namespace {

constexpr int kCellsPerPatch = 4;  // footprint grid: a patch spans 4 x 4 cells
constexpr int kMaskStride = 16;    // samples per surface test inside a patch
constexpr double kSurfaceMarginM =
    0.05;  // a ray's first CAD hit this close to the plane point sees it
constexpr double kPriorWeight = 0.01;    // per parameter, against one measurement's unit weight
constexpr double kMinCorrelation = 0.5;  // normalised cross-correlation of the aligned patches
constexpr double kMaxShiftSamples = 4;   // a larger measured shift did not converge
constexpr double kMinValidFraction =
    0.25;                              // of a patch's samples seen on the surface by both views
constexpr double kMinIsotropy = 0.05;  // smaller / larger eigenvalue of the gradients' tensor
constexpr double kOutlierFactor = 3;   // residual over this times the median is dropped
constexpr int kMaxLkIterations = 20;
constexpr double kLkStepSamples = 0.005;  // converged when a step is below this
// Samples this close to where a view does not see the surface are not measured on: the as-built
// deviates from the design by centimetres (its window openings are wider than the CAD's).
constexpr double kClearanceM = 0.2;

struct PlaneFrame {
  Eigen::Vector3d origin, right, down, outward;
  Eigen::Vector3d At(double x, double y) const { return origin + x * right + y * down; }
};

// Whether view v sees the facade surface at plane point p: on the outer side within cos_min, inside
// the image by margin_px, and the first CAD hit on its ray near p (neither occluded nor looking
// into an opening, whose glass and reveals lie off the plane and move with parallax).
bool SeesSurface(const RayCaster& scene, const KeyframeView& v, const PlaneFrame& f,
                 const Eigen::Vector3d& p, double cos_min, double margin_px) {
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

// The pixel of p through the field-of-view guard alone: the linearisation at a patch centre may
// reach past the image border.
std::optional<Eigen::Vector2d> ProjectGuarded(const KeyframeView& v, const Eigen::Vector3d& p) {
  const VisibilityResult r = ProjectIntoView(v, p, {.margin_px = -1e6});
  return r.visible() ? std::optional<Eigen::Vector2d>(r.pixel) : std::nullopt;
}

// The n x n patch with top-left (x0, y0) (plane metres) of view v's image, grey (CV_32F), and the
// samples v sees on the surface (CV_8U, 255).
void RenderPatch(const cv::Mat& bgr, const KeyframeView& v, const ViewCorrection& correction,
                 const PlaneFrame& f, const RayCaster& scene, double x0, double y0, double sample,
                 int n, double cos_min, cv::Mat* grey, cv::Mat* mask) {
  grey->create(n, n, CV_32F);
  *mask = cv::Mat(n, n, CV_8U, cv::Scalar(0));
  for (int j = 0; j < n; ++j) {
    float* g = grey->ptr<float>(j);
    std::uint8_t* m = mask->ptr<std::uint8_t>(j);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d p = f.At(x0 + (i + 0.5) * sample, y0 + (j + 0.5) * sample);
      const VisibilityResult px = ProjectIntoView(v, p, {.margin_px = 1});
      if (!px.visible()) {
        g[i] = 0;
        continue;
      }
      const Eigen::Vector2d q = px.pixel + correction.At(px.pixel);
      const cv::Vec3f c = SampleBilinear(bgr, q.x(), q.y());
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

// A patch of a pair of views to measure on.
struct Job {
  int plane = -1;         // into the planes measured on
  int u = -1, v = -1;     // into views
  double x0 = 0, y0 = 0;  // plane metres, top-left
};

// One accepted measurement: O_u(x) ~ O_v(x + s) at plane point x.
struct Measurement {
  int u = -1, v = -1;
  Eigen::Vector2d s_m = Eigen::Vector2d::Zero();  // plane metres (x right, y down)
  Eigen::Vector2d px_u = Eigen::Vector2d::Zero(),
                  px_v = Eigen::Vector2d::Zero();  // the centre's pixels
  Eigen::Matrix2d Jinv_u = Eigen::Matrix2d::Identity(),
                  Jinv_v = Eigen::Matrix2d::Identity();  // d plane / d pixel
  double pixels_per_m = 1;
};

Eigen::Matrix<double, 2, Eigen::Dynamic> Basis(const Eigen::Vector2d& px, const ViewCorrection& c,
                                               int dim) {
  Eigen::Matrix<double, 2, Eigen::Dynamic> B =
      Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, dim);
  B(0, 0) = B(1, 1) = 1;
  if (dim == 4) {
    const Eigen::Vector2d q = (px - c.principal_px) / c.focal_px;
    B(0, 2) = q.x(), B(0, 3) = -q.y();
    B(1, 2) = q.y(), B(1, 3) = q.x();
  }
  return B;
}

}  // namespace

Result<ViewCorrections> AlignViews(const SpatialDatabase& db,
                                   const std::vector<TexturePlane>& planes,
                                   const TextureOptions& options, KeyframeImageCache& images,
                                   ViewAlignmentReport* report) {
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  ViewAlignmentReport local;
  ViewAlignmentReport& r = report ? *report : local;
  r = ViewAlignmentReport{};
  r.ran = true;
  const auto progress = [&](int done, int total) {
    if (options.progress) options.progress("align", done, total);
  };

  const int keyframe_count = static_cast<int>(db.project().keyframe_cam_from_cad.size());
  ViewCorrections corrections;
  corrections.keyframes.resize(keyframe_count);
  std::vector<ImageProjector> projectors;
  projectors.reserve(keyframe_count);
  std::vector<KeyframeView> views;
  for (int k = 0; k < keyframe_count; ++k) {
    const Camera& camera = db.CameraOf(k);
    projectors.emplace_back(camera);
    const auto& g = db.Geometry(k);
    views.emplace_back(g.R, g.t, g.centre, camera, &projectors.back());
    corrections.keyframes[k].principal_px = Eigen::Vector2d(camera.cx, camera.cy);
    corrections.keyframes[k].focal_px = 0.5 * (camera.fx + camera.fy);
  }
  const RayCaster& scene = db.scene();
  const double cos_min = std::cos(options.align_max_view_angle_deg * std::numbers::pi / 180);
  const double sample = 0.5 * options.texel_size_m;
  const int n = std::max(32, static_cast<int>(std::lround(options.align_patch_m / sample)));
  const double patch_m = n * sample, cell = patch_m / kCellsPerPatch;

  // Footprints, pairs and patches per plane.
  std::vector<PlaneFrame> frames;
  std::vector<Job> jobs;
  for (const TexturePlane& plane : planes) {
    if (plane.plane < 0 || plane.width_m * plane.height_m < options.align_min_plane_area_m2)
      continue;
    const int nx = static_cast<int>(plane.width_m / cell),
              ny = static_cast<int>(plane.height_m / cell);
    if (nx < kCellsPerPatch || ny < kCellsPerPatch) continue;
    const Eigen::Matrix3d R = plane.cad_from_plane.R();
    const PlaneFrame f{plane.cad_from_plane.translation, R.col(0), R.col(1), plane.outward_normal};
    const int plane_index = static_cast<int>(frames.size());
    frames.push_back(f);
    // Cells are centred in the rectangle (the remainder split on both sides).
    const double ox = 0.5 * (plane.width_m - nx * cell), oy = 0.5 * (plane.height_m - ny * cell);
    const int m = static_cast<int>(plane.keyframes.size());
    std::vector<std::vector<std::uint8_t>> seen(m, std::vector<std::uint8_t>(nx * ny, 0));
    ParallelFor(m, options.threads, [&](int a) {
      const KeyframeView& v = views[plane.keyframes[a]];
      for (int cy = 0; cy < ny; ++cy)
        for (int cx = 0; cx < nx; ++cx)
          seen[a][cy * nx + cx] =
              SeesSurface(scene, v, f, f.At(ox + (cx + 0.5) * cell, oy + (cy + 0.5) * cell),
                          cos_min, 4)
                  ? 1
                  : 0;
    });
    // Partners: the most-overlapping view in each direction (right, down, left, up: where the
    // partner's footprint lies from this one's), then, up to options.align_partners, the
    // most-overlapping of the rest. Keyframes of one pass overlap most, and without the directions
    // the passes would never be measured against each other (each pass's shift on the facade left
    // free: 1-2 px between passes on the paper site). More partners of the same pass are farther
    // away, seen at a larger angle: on the paper site they made the estimate worse (docs).
    std::vector<Eigen::Vector2d> centroid(m, Eigen::Vector2d::Zero());
    for (int a = 0; a < m; ++a) {
      int count = 0;
      for (int i = 0; i < nx * ny; ++i)
        if (seen[a][i]) centroid[a] += Eigen::Vector2d(i % nx, i / nx), ++count;
      if (count) centroid[a] /= count;
    }
    std::set<std::pair<int, int>> pairs;
    for (int a = 0; a < m; ++a) {
      std::vector<std::pair<int, int>> overlap;  // (cells, partner)
      for (int b = 0; b < m; ++b) {
        if (b == a) continue;
        int c = 0;
        for (int i = 0; i < nx * ny; ++i) c += seen[a][i] & seen[b][i];
        if (c >= kCellsPerPatch * kCellsPerPatch) overlap.emplace_back(c, b);
      }
      std::sort(overlap.rbegin(), overlap.rend());
      std::vector<int> chosen;
      std::array<bool, 4> sector_taken{};
      for (const auto& [c, b] : overlap) {
        const Eigen::Vector2d d = centroid[b] - centroid[a];
        const int sector =
            std::abs(d.x()) >= std::abs(d.y()) ? (d.x() >= 0 ? 0 : 2) : (d.y() >= 0 ? 1 : 3);
        if (!sector_taken[sector]) sector_taken[sector] = true, chosen.push_back(b);
      }
      for (const auto& [c, b] : overlap) {
        if (static_cast<int>(chosen.size()) >= std::max(options.align_partners, 0)) break;
        if (std::find(chosen.begin(), chosen.end(), b) == chosen.end()) chosen.push_back(b);
      }
      for (int b : chosen) pairs.emplace(std::min(a, b), std::max(a, b));
    }
    // Patches: positions on a half-patch lattice where both see at least 3/4 of the cells; the
    // best first, then the farthest from those chosen (roll and scale need spread).
    constexpr int kMinCells = kCellsPerPatch * kCellsPerPatch * 3 / 4;
    for (const auto& [a, b] : pairs) {
      std::vector<std::array<int, 3>> candidates;  // (cells, cx, cy)
      for (int cy = 0; cy + kCellsPerPatch <= ny; cy += kCellsPerPatch / 2)
        for (int cx = 0; cx + kCellsPerPatch <= nx; cx += kCellsPerPatch / 2) {
          int c = 0;
          for (int y = cy; y < cy + kCellsPerPatch; ++y)
            for (int x = cx; x < cx + kCellsPerPatch; ++x)
              c += seen[a][y * nx + x] & seen[b][y * nx + x];
          if (c >= kMinCells) candidates.push_back({c, cx, cy});
        }
      if (candidates.empty()) continue;
      double mx = 0, my = 0;
      for (const auto& c : candidates) mx += c[1], my += c[2];
      mx /= candidates.size(), my /= candidates.size();
      std::vector<std::array<int, 3>> chosen;
      auto best =
          std::max_element(candidates.begin(), candidates.end(), [&](const auto& p, const auto& q) {
            if (p[0] != q[0]) return p[0] < q[0];
            return std::hypot(p[1] - mx, p[2] - my) > std::hypot(q[1] - mx, q[2] - my);
          });
      chosen.push_back(*best);
      while (static_cast<int>(chosen.size()) < options.align_patches_per_pair) {
        double farthest = kCellsPerPatch - 0.5;
        const std::array<int, 3>* pick = nullptr;
        for (const auto& c : candidates) {
          double d = 1e9;
          for (const auto& h : chosen) d = std::min(d, std::hypot(c[1] - h[1], c[2] - h[2]));
          if (d > farthest) farthest = d, pick = &c;
        }
        if (!pick) break;
        chosen.push_back(*pick);
      }
      for (const auto& c : chosen)
        jobs.push_back({plane_index, plane.keyframes[a], plane.keyframes[b], ox + c[1] * cell,
                        oy + c[2] * cell});
    }
  }
  if (jobs.empty()) {
    r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return corrections;
  }

  const int dim = options.align_similarity ? 4 : 2;
  const int passes = 1 + std::max(0, options.align_iterations);
  constexpr int kChunk = 16;
  const int chunks = (static_cast<int>(jobs.size()) + kChunk - 1) / kChunk;
  std::vector<Measurement> kept;
  std::vector<char> view_aligned(keyframe_count, 0);
  for (int pass = 0; pass < passes; ++pass) {
    // Measure, with the corrections of the previous pass applied.
    std::vector<std::optional<Measurement>> measured(jobs.size());
    std::string load_error;
    std::mutex load_mutex;
    for (int chunk = 0; chunk < chunks; ++chunk) {
      progress(pass * chunks + chunk, passes * chunks);
      if (options.cancelled && options.cancelled()) return Error{kCancelledMessage};
      const int first = chunk * kChunk,
                last = std::min<int>(first + kChunk, static_cast<int>(jobs.size()));
      ParallelFor(last - first, options.threads, [&](int i) {
        const Job& job = jobs[first + i];
        const PlaneFrame& f = frames[job.plane];
        auto image_u = images.Get(job.u);
        auto image_v = images.Get(job.v);
        if (!image_u || !image_v) {
          std::lock_guard<std::mutex> lock(load_mutex);
          load_error = (!image_u ? image_u : image_v).error().message;
          return;
        }
        cv::Mat grey_u, grey_v, mask_u, mask_v;
        RenderPatch(**image_u, views[job.u], corrections.keyframes[job.u], f, scene, job.x0, job.y0,
                    sample, n, cos_min, &grey_u, &mask_u);
        RenderPatch(**image_v, views[job.v], corrections.keyframes[job.v], f, scene, job.x0, job.y0,
                    sample, n, cos_min, &grey_v, &mask_v);
        // Smoothing widens Gauss-Newton's reach and averages the JPEG noise; the mask shrinks by
        // the blur's reach and the largest shift so that no sample outside either view counts.
        cv::GaussianBlur(grey_u, grey_u, cv::Size(7, 7), 1.0);
        cv::GaussianBlur(grey_v, grey_v, cv::Size(7, 7), 1.0);
        cv::Mat mask = mask_u & mask_v;
        cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
        const int border = static_cast<int>(kMaxShiftSamples) + 4;
        mask(cv::Rect(0, 0, n, border)) = 0;
        mask(cv::Rect(0, n - border, n, border)) = 0;
        mask(cv::Rect(0, 0, border, n)) = 0;
        mask(cv::Rect(n - border, 0, border, n)) = 0;
        if (cv::countNonZero(mask) < kMinValidFraction * n * n) return;
        double rho = 0;
        const auto t = MeasureShift(grey_u, grey_v, mask, &rho);
        if (!t) return;
        Measurement meas;
        meas.u = job.u;
        meas.v = job.v;
        meas.s_m = *t * sample;
        // The linearisation at the patch centre: registered pixels and d pixel / d plane point.
        const double cx = job.x0 + 0.5 * patch_m, cy = job.y0 + 0.5 * patch_m, h = 0.01;
        double scale_sum = 0;
        for (int side = 0; side < 2; ++side) {
          const KeyframeView& v = views[side == 0 ? job.u : job.v];
          auto project = [&](double x, double y) { return ProjectGuarded(v, f.At(x, y)); };
          const auto c = project(cx, cy), xp = project(cx + h, cy), xm = project(cx - h, cy),
                     yp = project(cx, cy + h), ym = project(cx, cy - h);
          if (!c || !xp || !xm || !yp || !ym) return;
          Eigen::Matrix2d J;
          J.col(0) = (*xp - *xm) / (2 * h);
          J.col(1) = (*yp - *ym) / (2 * h);
          if (std::abs(J.determinant()) < 1e-6) return;
          (side == 0 ? meas.px_u : meas.px_v) = *c;
          (side == 0 ? meas.Jinv_u : meas.Jinv_v) = J.inverse();
          scale_sum += std::sqrt(std::abs(J.determinant()));
        }
        meas.pixels_per_m = 0.5 * scale_sum;
        measured[first + i] = meas;
      });
      if (!load_error.empty()) return Error{load_error};
    }

    // Solve J_v^-1 e_v(p_v) - J_u^-1 e_u(p_u) = s + J_v^-1 c_v(p_v) - J_u^-1 c_u(p_u) for every
    // measurement (c: the corrections it was measured with), rows scaled to image pixels, with a
    // weak prior on every parameter; then once more without the outliers.
    std::vector<Measurement> all;
    for (auto& m : measured)
      if (m) all.push_back(*m);
    r.patches_measured = static_cast<int>(all.size());
    std::vector<int> slot(keyframe_count, -1);
    int slots = 0;
    for (const auto& m : all)
      for (int k : {m.u, m.v})
        if (slot[k] < 0) slot[k] = slots++;
    struct Row {  // A_u theta_u + A_v theta_v = b, image pixels
      Eigen::Matrix<double, 2, Eigen::Dynamic> A_u, A_v;
      Eigen::Vector2d b;
    };
    std::vector<Row> rows;
    rows.reserve(all.size());
    for (const auto& m : all) {
      const ViewCorrection &cu = corrections.keyframes[m.u], &cv_ = corrections.keyframes[m.v];
      const double w = m.pixels_per_m;
      Row row;
      row.A_u = -w * m.Jinv_u * Basis(m.px_u, cu, dim);
      row.A_v = w * m.Jinv_v * Basis(m.px_v, cv_, dim);
      row.b = w * (m.s_m + m.Jinv_v * cv_.At(m.px_v) - m.Jinv_u * cu.At(m.px_u));
      rows.push_back(std::move(row));
    }
    std::vector<char> keep(all.size(), 1);
    Eigen::VectorXd theta = Eigen::VectorXd::Zero(slots * dim);
    std::vector<double> residual(all.size(), 0);
    for (int round = 0; round < 2; ++round) {
      // Normal equations, sparse: each measurement couples two views only (a site of thousands of
      // keyframes would not fit a dense matrix).
      const int n = slots * dim;
      std::vector<Eigen::Triplet<double>> triplets;
      triplets.reserve(n + 4 * dim * dim * all.size());
      for (int k = 0; k < n; ++k) triplets.emplace_back(k, k, kPriorWeight);
      Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
      auto add_block = [&](int r0, int c0, const Eigen::MatrixXd& block) {
        for (int r = 0; r < block.rows(); ++r)
          for (int c = 0; c < block.cols(); ++c) triplets.emplace_back(r0 + r, c0 + c, block(r, c));
      };
      for (size_t i = 0; i < all.size(); ++i) {
        if (!keep[i]) continue;
        const int iu = slot[all[i].u] * dim, iv = slot[all[i].v] * dim;
        const Row& row = rows[i];
        add_block(iu, iu, row.A_u.transpose() * row.A_u);
        add_block(iv, iv, row.A_v.transpose() * row.A_v);
        add_block(iu, iv, row.A_u.transpose() * row.A_v);
        add_block(iv, iu, row.A_v.transpose() * row.A_u);
        g.segment(iu, dim) += row.A_u.transpose() * row.b;
        g.segment(iv, dim) += row.A_v.transpose() * row.b;
      }
      Eigen::SparseMatrix<double> H(n, n);
      H.setFromTriplets(triplets.begin(), triplets.end());  // duplicates are summed
      Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
      theta = solver.info() == Eigen::Success ? Eigen::VectorXd(solver.solve(g))
                                              : Eigen::VectorXd::Zero(n);
      std::vector<double> kept_residuals;
      for (size_t i = 0; i < all.size(); ++i) {
        const Row& row = rows[i];
        residual[i] = (row.A_u * theta.segment(slot[all[i].u] * dim, dim) +
                       row.A_v * theta.segment(slot[all[i].v] * dim, dim) - row.b)
                          .norm();
        if (keep[i]) kept_residuals.push_back(residual[i]);
      }
      if (round == 1 || kept_residuals.empty()) break;
      std::nth_element(kept_residuals.begin(), kept_residuals.begin() + kept_residuals.size() / 2,
                       kept_residuals.end());
      const double limit =
          std::max(kOutlierFactor * kept_residuals[kept_residuals.size() / 2], 0.05);
      for (size_t i = 0; i < all.size(); ++i) keep[i] = residual[i] <= limit;
    }
    // The new corrections; views without a kept measurement get none.
    std::fill(view_aligned.begin(), view_aligned.end(), 0);
    kept.clear();
    for (size_t i = 0; i < all.size(); ++i)
      if (keep[i]) {
        kept.push_back(all[i]);
        view_aligned[all[i].u] = view_aligned[all[i].v] = 1;
      }
    double sum_sq = 0;
    int count = 0;
    for (size_t i = 0; i < all.size(); ++i)
      if (keep[i]) sum_sq += residual[i] * residual[i], ++count;
    r.residual_rms_px = count ? std::sqrt(sum_sq / count) : 0;
    for (int k = 0; k < keyframe_count; ++k) {
      ViewCorrection& c = corrections.keyframes[k];
      c.shift_px.setZero();
      c.scale_px = c.roll_px = 0;
      if (slot[k] < 0 || !view_aligned[k]) continue;
      const Eigen::VectorXd p = theta.segment(slot[k] * dim, dim);
      c.shift_px = p.head<2>();
      if (dim == 4) c.scale_px = p[2], c.roll_px = p[3];
    }
  }
  progress(passes * chunks, passes * chunks);

  std::set<std::pair<int, int>> pairs_used;
  for (const auto& m : kept) pairs_used.emplace(m.u, m.v);
  r.patches_used = static_cast<int>(kept.size());
  r.pairs_used = static_cast<int>(pairs_used.size());
  std::vector<double> shifts;
  for (int k = 0; k < keyframe_count; ++k)
    if (view_aligned[k]) {
      const ViewCorrection& c = corrections.keyframes[k];
      r.views.push_back({k, c.shift_px.x(), c.shift_px.y(), c.scale_px, c.roll_px});
      shifts.push_back(c.shift_px.norm());
    }
  r.views_aligned = static_cast<int>(shifts.size());
  if (!shifts.empty()) {
    std::sort(shifts.begin(), shifts.end());
    r.median_shift_px = shifts[shifts.size() / 2];
    r.max_shift_px = shifts.back();
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return corrections;
}

}  // namespace plumbline::texture_detail
