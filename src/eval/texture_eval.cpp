#include "plumbline/eval/texture_eval.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numbers>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "edge_straightness.hpp"
#include "plumbline/cad/visibility.hpp"
#include "plumbline/geometry/image_projector.hpp"
#include "plumbline/synth/building.hpp"
#include "plumbline/synth/renderer.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline {
namespace {

// cam_from_cad of a camera at `centre` looking at `target`, image x horizontal (y down).
Rigid3d LookAt(const Eigen::Vector3d& centre, const Eigen::Vector3d& target,
               const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - centre).normalized();
  Eigen::Vector3d x = z.cross(up);
  if (x.norm() < 1e-6) x = z.unitOrthogonal();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  Eigen::Matrix3d cad_from_cam;
  cad_from_cam << x, y, z;
  const Eigen::Matrix3d cam_from_cad = cad_from_cam.transpose();
  return Rigid3d(Eigen::Quaterniond(cam_from_cad), -(cam_from_cad * centre));
}

std::vector<float> Grey(const std::vector<std::uint8_t>& rgb) {
  std::vector<float> g(rgb.size() / 3);
  for (size_t i = 0; i < g.size(); ++i)
    g[i] = 0.299f * rgb[3 * i] + 0.587f * rgb[3 * i + 1] + 0.114f * rgb[3 * i + 2];
  return g;
}

// Mean SSIM (grey, Gaussian 11x11, sigma 1.5, Wang et al. 2004 constants) over the mask.
double MeanSsim(const std::vector<float>& a, const std::vector<float>& b,
                const std::vector<std::uint8_t>& mask, int w, int h) {
  cv::Mat x(h, w, CV_32F, const_cast<float*>(a.data())),
      y(h, w, CV_32F, const_cast<float*>(b.data()));
  const double c1 = std::pow(0.01 * 255, 2), c2 = std::pow(0.03 * 255, 2);
  auto blur = [](const cv::Mat& m) {
    cv::Mat o;
    cv::GaussianBlur(m, o, cv::Size(11, 11), 1.5);
    return o;
  };
  const cv::Mat mx = blur(x), my = blur(y);
  const cv::Mat sxx = blur(x.mul(x)) - mx.mul(mx), syy = blur(y.mul(y)) - my.mul(my),
                sxy = blur(x.mul(y)) - mx.mul(my);
  const cv::Mat num = (2 * mx.mul(my) + c1).mul(2 * sxy + c2);
  const cv::Mat den = (mx.mul(mx) + my.mul(my) + c1).mul(sxx + syy + c2);
  cv::Mat ssim;
  cv::divide(num, den, ssim);
  double sum = 0;
  std::int64_t n = 0;
  for (int i = 0; i < w * h; ++i)
    if (mask[i]) {
      sum += ssim.at<float>(i / w, i % w);
      ++n;
    }
  return n ? sum / n : 0;
}

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, static_cast<size_t>(std::floor(q * (v.size() - 1) + 0.5)))];
}

void WriteRgb(const std::string& dir, const std::string& name, const std::vector<std::uint8_t>& rgb,
              int w, int h) {
  if (dir.empty()) return;
  cv::Mat image(h, w, CV_8UC3, const_cast<std::uint8_t*>(rgb.data())), bgr;
  cv::cvtColor(image, bgr, cv::COLOR_RGB2BGR);
  std::filesystem::create_directories(dir);
  cv::imwrite((std::filesystem::path(dir) / (name + ".png")).string(), bgr);
}

// PSNR over n pixels (RGB, peak 255) from their summed squared error; 99 dB for no error.
double Psnr(double squared, std::int64_t n) {
  const double mse = n > 0 ? squared / (3.0 * n) : 0;
  return n > 0 ? (mse > 0 ? 10 * std::log10(255.0 * 255.0 / mse) : 99) : 0;
}

// EvaluateTexture's sums over every view, turned into the report's figures once all are scored.
struct PooledErrors {
  // Classes: material x (on the textured quad, off it), at 2 * material + (off plane ? 1 : 0).
  std::vector<double> class_squared;
  std::vector<std::int64_t> class_pixels;
  double all_squared = 0;
  std::int64_t all_pixels = 0;
  std::int64_t facade_total = 0, hole_total = 0;
  std::vector<double> edge_max, edge_rms, edge_offset, truth_max, truth_rms;
  int truth_edges = 0;
};

// The as-built surface at each pixel centre of a view: material (-1 none) and distance along the
// ray, where the model's render hits a quad and the truth is not sky.
struct AsBuiltSurface {
  std::vector<std::int8_t> material;
  std::vector<float> distance;
};

AsBuiltSurface TraceAsBuiltSurface(const CadModel& asbuilt, const RayCaster& asbuilt_scene,
                                   const Camera& camera, const Rigid3d& cam_from_cad,
                                   const TexturedView& view,
                                   const std::vector<std::int32_t>& labels, int materials,
                                   int threads) {
  const int w = camera.width, h = camera.height;
  AsBuiltSurface surface;
  surface.material.assign(static_cast<size_t>(w) * h, -1);
  surface.distance.assign(surface.material.size(), 0.f);
  const Eigen::Vector3d centre = cam_from_cad.Center();
  const Eigen::Quaterniond cad_from_cam = cam_from_cad.rotation.conjugate();
  ParallelFor(h, threads, [&](int y) {
    for (int x = 0; x < w; ++x) {
      const size_t i = static_cast<size_t>(y) * w + x;
      if (!view.hit[i] || labels[i] < 0) continue;
      const auto hit =
          asbuilt_scene.FirstHit(centre, cad_from_cam * camera.RayFromPixel(Eigen::Vector2d(x, y)));
      if (!hit) continue;
      const CadElement& e = asbuilt.elements[hit->element];
      if (hit->triangle >= 0 && hit->triangle < static_cast<int>(e.triangle_material.size()))
        surface.material[i] = static_cast<std::int8_t>(
            std::clamp(e.triangle_material[hit->triangle], -1, materials - 1));
      surface.distance[i] = static_cast<float>(hit->distance);
    }
  });
  return surface;
}

// A view's textured facade pixels compared with the truth.
struct ScoredPixels {
  std::vector<std::uint8_t> scored;     // 1 on facade pixels the model textures
  std::vector<std::uint8_t> composite;  // the truth, with the scored pixels the model's
  double squared = 0;                   // summed squared RGB error over the scored pixels
};

// Facade pixels: a quad is hit and the as-built ray hits the building (not sky, not ground). Counts
// them and their holes into *q and adds the squared error per class into *pooled.
ScoredPixels ScoreFacadePixels(const TexturedView& view, const std::vector<std::uint8_t>& truth_rgb,
                               const std::vector<std::int32_t>& labels, const CadModel& asbuilt,
                               const AsBuiltSurface& surface, ViewQuality* q,
                               PooledErrors* pooled) {
  constexpr double kOnPlaneM = 0.02;
  ScoredPixels out;
  out.scored.assign(surface.material.size(), 0);
  out.composite = truth_rgb;
  for (size_t i = 0; i < out.scored.size(); ++i) {
    const int label = labels[i];
    if (!view.hit[i] || label < 0 || asbuilt.elements[label].type.empty()) continue;
    ++q->facade_pixels;
    if (!view.filled[i]) {
      ++q->hole_pixels;
      continue;
    }
    out.scored[i] = 1;
    double pixel_squared = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = double(view.rgb[3 * i + c]) - truth_rgb[3 * i + c];
      pixel_squared += d * d;
      out.composite[3 * i + c] = view.rgb[3 * i + c];
    }
    out.squared += pixel_squared;
    if (surface.material[i] >= 0) {
      const bool on_plane = std::abs(surface.distance[i] - view.distance[i]) <= kOnPlaneM;
      const int k = 2 * surface.material[i] + (on_plane ? 0 : 1);
      pooled->class_squared[k] += pixel_squared;
      pooled->class_pixels[k]++;
    }
  }
  return out;
}

// A view's window edges into its quality and the pooled lists.
void AddEdgePairs(const std::vector<eval_detail::EdgePair>& pairs, ViewQuality* q,
                  PooledErrors* pooled) {
  for (const auto& pair : pairs) {
    ++pooled->truth_edges;
    pooled->truth_max.push_back(pair.truth.max_residual_px);
    pooled->truth_rms.push_back(pair.truth.rms_residual_px);
    q->truth_edge_max_dev_px = std::max(q->truth_edge_max_dev_px, pair.truth.max_residual_px);
    if (!pair.model.ok) continue;
    ++q->edges;
    pooled->edge_max.push_back(pair.model.max_residual_px);
    pooled->edge_rms.push_back(pair.model.rms_residual_px);
    pooled->edge_offset.push_back(std::abs(pair.model.offset_px - pair.truth.offset_px));
    q->edge_max_dev_px = std::max(q->edge_max_dev_px, pair.model.max_residual_px);
  }
}

// The pooled PSNR, the classes, the hole fraction and the edge statistics.
void SummarisePooled(const PooledErrors& pooled, const std::vector<std::string>& material_names,
                     TextureEvalReport* report) {
  const int materials = static_cast<int>(material_names.size());
  report->pooled_psnr_db = Psnr(pooled.all_squared, pooled.all_pixels);
  for (int k = 0; k < 2 * materials; ++k)
    if (pooled.class_pixels[k] > 0)
      report->classes.push_back({material_names[k / 2] + (k % 2 ? " off plane" : " on plane"),
                                 pooled.class_pixels[k],
                                 Psnr(pooled.class_squared[k], pooled.class_pixels[k])});
  report->facade_hole_fraction =
      pooled.facade_total ? double(pooled.hole_total) / pooled.facade_total : 0;
  const std::vector<double>& edge_max = pooled.edge_max;
  report->truth_edges = pooled.truth_edges;
  report->edges = static_cast<int>(edge_max.size());
  report->edge_max_dev_px = Percentile(edge_max, 1.0);
  report->edge_p95_dev_px = Percentile(edge_max, 0.95);
  report->edge_median_dev_px = Percentile(edge_max, 0.5);
  report->edge_median_rms_px = Percentile(pooled.edge_rms, 0.5);
  report->edges_within_1px = edge_max.empty()
                                 ? 0
                                 : double(std::count_if(edge_max.begin(), edge_max.end(),
                                                        [](double d) { return d < 1; })) /
                                       edge_max.size();
  report->edge_offset_median_px = Percentile(pooled.edge_offset, 0.5);
  report->edge_offset_p95_px = Percentile(pooled.edge_offset, 0.95);
  report->truth_edge_max_dev_px = Percentile(pooled.truth_max, 1.0);
  report->truth_edge_p95_dev_px = Percentile(pooled.truth_max, 0.95);
  report->truth_edge_median_dev_px = Percentile(pooled.truth_max, 0.5);
  report->truth_edge_median_rms_px = Percentile(pooled.truth_rms, 0.5);
}

// Texel coverage against the truth: true poses, the as-built scene, every other texel.
void MeasureTexelCoverage(const Site& site, const RayCaster& asbuilt_scene,
                          const TexturedModel& model, int threads, TextureEvalReport* report) {
  const double cos_min = std::cos(80 * std::numbers::pi / 180);
  const ImageProjector projector(site.camera);
  std::vector<KeyframeView> views;
  for (const SiteKeyframeTruth& kf : site.keyframes)
    views.emplace_back(kf.cam_from_cad, site.camera, &projector);
  const VisibilityOptions visibility{
      .margin_px = 0, .occlusion_margin_m = 0.03, .min_cos_grazing = cos_min};
  std::int64_t seen = 0, textured = 0;
  for (const TexturedPlane& p : model.planes) {
    const Eigen::Matrix3d R = p.plane.cad_from_plane.R();
    const int rows = (p.height_px + 1) / 2;
    std::vector<std::int64_t> seen_rows(rows, 0), textured_rows(rows, 0);
    ParallelFor(rows, threads, [&](int r) {
      const int j = 2 * r;
      for (int i = 0; i < p.width_px; i += 2) {
        const Eigen::Vector3d x = p.plane.cad_from_plane.translation +
                                  ((i + 0.5) * model.texel_size_m) * R.col(0) +
                                  ((j + 0.5) * model.texel_size_m) * R.col(1);
        for (const KeyframeView& view : views) {
          if (!Visibility(asbuilt_scene, view, x, p.plane.outward_normal, visibility).visible())
            continue;
          seen_rows[r]++;
          if (model.atlas_mask[static_cast<size_t>(p.atlas_y + j) * model.atlas_width + p.atlas_x +
                               i])
            textured_rows[r]++;
          break;
        }
      }
    });
    for (int r = 0; r < rows; ++r) {
      seen += seen_rows[r];
      textured += textured_rows[r];
    }
  }
  report->truth_seen_texels = seen * 4;
  report->texel_coverage = seen ? double(textured) / seen : 1.0;
}

}  // namespace

std::vector<Rigid3d> NovelViewPoses(const Site& site, const RayCaster& asbuilt_scene, int count) {
  std::vector<Rigid3d> poses;
  const int k = static_cast<int>(site.keyframes.size());
  if (k == 0 || count <= 0) return poses;
  const Eigen::Vector3d up = Eigen::Vector3d::UnitY();
  // (out from the facade, up, along it) in metres: between keyframes, then off the flight path.
  const std::array<Eigen::Vector3d, 5> offsets = {
      Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(3, 1, 0), Eigen::Vector3d(-2, -0.5, 1.5),
      Eigen::Vector3d(1, 2.5, -2), Eigen::Vector3d(0, -1, 2.5)};
  for (int i = 0; i < count; ++i) {
    const int a = std::min(k - 1, static_cast<int>((i + 0.5) * k / count));
    const int b = std::min(k - 1, a + 1);
    const Rigid3d& pa = site.keyframes[a].cam_from_cad;
    const Eigen::Vector3d ca = pa.Center(), cb = site.keyframes[b].cam_from_cad.Center();
    const Eigen::Vector3d forward = pa.rotation.conjugate() * Eigen::Vector3d::UnitZ();
    const auto hit = asbuilt_scene.FirstHit(ca, forward);
    const Eigen::Vector3d target = hit ? hit->point : Eigen::Vector3d(ca + 10 * forward);
    Eigen::Vector3d out = hit ? hit->normal : Eigen::Vector3d(-forward);
    out.y() = 0;
    out = out.norm() > 1e-6 ? out.normalized() : Eigen::Vector3d(-forward);
    const Eigen::Vector3d along = out.cross(up).normalized();
    const Eigen::Vector3d& o = offsets[i % offsets.size()];
    Eigen::Vector3d centre = 0.5 * (ca + cb) + o.x() * out + o.y() * up + o.z() * along;
    centre.y() = std::max(centre.y(), 0.8);
    poses.push_back(LookAt(centre, target, up));
  }
  return poses;
}

TruthViews RenderTruthViews(const Site& site, const RayCaster& asbuilt_scene,
                            const TextureEvalOptions& options) {
  const Status valid = options.Check();  // no message channel: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  TruthViews truth;
  truth.camera = site.camera;
  truth.camera.k1 = truth.camera.k2 = truth.camera.p1 = truth.camera.p2 = truth.camera.k3 = 0;
  truth.poses = NovelViewPoses(site, asbuilt_scene, options.views);
  RenderOptions render;
  render.supersample = std::max(1, site.config.supersample);
  render.threads = options.threads;
  const ViewRays rays(truth.camera, render.supersample, render.threads);
  for (const Rigid3d& pose : truth.poses) {
    RenderedView view = RenderView(asbuilt_scene, rays, pose, render);
    std::vector<std::uint8_t> rgb(view.bgr.size());
    for (size_t i = 0; i < rgb.size(); i += 3) {
      rgb[i] = view.bgr[i + 2];
      rgb[i + 1] = view.bgr[i + 1];
      rgb[i + 2] = view.bgr[i];
    }
    WriteRgb(options.views_dir, "truth_" + std::to_string(truth.rgb.size()), rgb, view.width,
             view.height);
    truth.rgb.push_back(std::move(rgb));
    truth.labels.push_back(std::move(view.labels));
  }
  return truth;
}

TextureEvalReport EvaluateTexture(const Site& site, const CadModel& asbuilt,
                                  const RayCaster& asbuilt_scene, const TruthViews& truth,
                                  const TexturedModel& model, const TextureEvalOptions& options) {
  const Status valid = options.Check();  // no message channel: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  const auto start = std::chrono::steady_clock::now();
  TextureEvalReport report;
  const TexturedModelRenderer renderer(model);
  const Camera& camera = truth.camera;
  const int w = camera.width, h = camera.height;
  const int supersample =
      options.supersample > 0 ? options.supersample : std::max(1, site.config.supersample);
  const auto& material_names = SynthMaterialNames();
  const int materials = static_cast<int>(material_names.size());
  PooledErrors pooled;
  pooled.class_squared.assign(2 * materials, 0);
  pooled.class_pixels.assign(2 * materials, 0);
  for (size_t v = 0; v < truth.poses.size(); ++v) {
    const TexturedView view = renderer.Render(camera, truth.poses[v], options.threads, supersample);
    const AsBuiltSurface surface =
        TraceAsBuiltSurface(asbuilt, asbuilt_scene, camera, truth.poses[v], view, truth.labels[v],
                            materials, options.threads);
    ViewQuality q;
    q.cam_from_cad = truth.poses[v];
    const ScoredPixels pixels =
        ScoreFacadePixels(view, truth.rgb[v], truth.labels[v], asbuilt, surface, &q, &pooled);
    const std::int64_t n = q.facade_pixels - q.hole_pixels;
    pooled.all_squared += pixels.squared;
    pooled.all_pixels += n;
    q.psnr_db = Psnr(pixels.squared, n);
    WriteRgb(options.views_dir, options.views_prefix + "_" + std::to_string(v), view.rgb, w, h);
    const std::vector<float> grey_truth = Grey(truth.rgb[v]), grey_model = Grey(pixels.composite);
    q.ssim = MeanSsim(grey_model, grey_truth, pixels.scored, w, h);
    const auto pairs =
        eval_detail::MeasureWindowEdges(grey_truth, grey_model, pixels.scored, truth.labels[v],
                                        camera, truth.poses[v], site, asbuilt, options);
    AddEdgePairs(pairs, &q, &pooled);
    pooled.facade_total += q.facade_pixels;
    pooled.hole_total += q.hole_pixels;
    report.mean_psnr_db += q.psnr_db / truth.poses.size();
    report.mean_ssim += q.ssim / truth.poses.size();
    report.views.push_back(q);
  }
  SummarisePooled(pooled, material_names, &report);
  MeasureTexelCoverage(site, asbuilt_scene, model, options.threads, &report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return report;
}

}  // namespace plumbline
