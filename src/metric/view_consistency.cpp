#include "view_consistency.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <mutex>
#include <thread>

#include "plumbline/cad/visibility.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline::view_consistency {
namespace {

// A full-resolution pixel as a half-resolution one: half pixel i is centred on full 2i + 0.5.
Eigen::Vector2d ToHalf(const Eigen::Vector2d& full) {
  return (full - Eigen::Vector2d(0.5, 0.5)) / 2;
}

// Samples of `image` (half resolution) at the projections of `points` through `k`'s pose; false
// when one falls outside.
bool Sample(const SpatialDatabase& db, std::size_t k, const HalfImage& image,
            const std::vector<Eigen::Vector3d>& points, std::vector<double>* out) {
  const auto& g = db.Geometry(k);
  const Camera& cam = db.CameraOf(k);
  out->clear();
  for (const Eigen::Vector3d& x : points) {
    const auto px = cam.Project(g.R * x + g.t);
    if (!px) return false;
    const Eigen::Vector2d h = ToHalf(*px);
    if (!image.Contains(h.x(), h.y(), 1)) return false;
    // GrayImage::Sample without its clamps, which cannot act a pixel inside the border: the same
    // value, in the same float arithmetic (this loop was a third of plumbline register).
    const int x0 = static_cast<int>(h.x()), y0 = static_cast<int>(h.y());
    const float fx = static_cast<float>(h.x() - x0), fy = static_cast<float>(h.y() - y0);
    const std::size_t i0 = static_cast<std::size_t>(y0) * image.width + x0;
    const std::size_t i1 = i0 + image.width;
    const float top = image.value(i0) * (1 - fx) + image.value(i0 + 1) * fx;
    const float bottom = image.value(i1) * (1 - fx) + image.value(i1 + 1) * fx;
    out->push_back(top * (1 - fy) + bottom * fy);
  }
  return true;
}

// Zero-mean, unit-norm in place; false for a flat patch (nothing to compare).
bool Normalise(std::vector<double>& v) {
  double mean = 0;
  for (double x : v) mean += x;
  mean /= v.size();
  double norm = 0;
  for (double& x : v) x -= mean, norm += x * x;
  if (norm < 4.0 * v.size()) return false;  // below 2 grey levels of spread
  norm = std::sqrt(norm);
  for (double& x : v) x /= norm;
  return true;
}

// Every keyframe's pose, as the visibility test takes it.
std::vector<KeyframeView> KeyframeViews(const SpatialDatabase& db) {
  std::vector<KeyframeView> views;
  for (std::size_t k = 0; k < db.project().map.keyframes.size(); ++k) {
    const auto& g = db.Geometry(k);
    views.emplace_back(g.R, g.t, g.centre, db.CameraOf(k));
  }
  return views;
}

// A neighbour sees the point in its image (Camera::IsInside) and unoccluded; the occlusion is
// tested 1 cm in front of the surface, the ray stopping 2 cm short of that.
const VisibilityOptions kVisibility{
    .margin_px = 0, .occlusion_margin_m = 0.02, .guard_field_of_view = false};

}  // namespace

HalfImage HalfResolution(const GrayImage& image) {
  HalfImage h;
  h.width = image.width / 2;
  h.height = image.height / 2;
  h.sums.resize(static_cast<std::size_t>(h.width) * h.height);
  const auto level = [&](int x, int y) {
    return static_cast<int>(std::lround(std::clamp(image.at(x, y), 0.0f, 255.0f)));
  };
  for (int y = 0; y < h.height; ++y)
    for (int x = 0; x < h.width; ++x)
      h.sums[static_cast<std::size_t>(y) * h.width + x] =
          static_cast<std::uint16_t>(level(2 * x, 2 * y) + level(2 * x + 1, 2 * y) +
                                     level(2 * x, 2 * y + 1) + level(2 * x + 1, 2 * y + 1));
  return h;
}

namespace {

// One keyframe's comparisons, in the order they are made: (pair, NCC) for each point compared.
using Comparisons = std::vector<std::pair<std::pair<std::size_t, std::size_t>, double>>;

Comparisons CompareKeyframe(const SpatialDatabase& db, const std::vector<HalfImage>& images,
                            const std::vector<KeyframeView>& views, std::size_t k,
                            const Options& o) {
  Comparisons out;
  const std::size_t n = db.project().map.keyframes.size();
  const double cos_max = std::cos(o.max_view_angle_deg * M_PI / 180);
  const int r = o.patch_radius, s = o.search_radius;
  std::vector<double> a, b;
  if (images[k].empty()) return out;
  const auto& gk = db.Geometry(k);
  // Where keyframe k's pose says it sees the model: a grid of pixels cast onto it. Sampling
  // what the model predicts (not only where k found features) also tests where k's image shows
  // sky or another wall while the model says wall: the corners of the building.
  const Camera& cam_k = db.CameraOf(k);
  const int cols = 8, rows = std::max(2, o.samples_per_keyframe / cols);
  for (int gy = 0; gy < rows; ++gy)
    for (int gx = 0; gx < cols; ++gx) {
      const Eigen::Vector2d pixel((gx + 0.5) * cam_k.width / cols,
                                  (gy + 0.5) * cam_k.height / rows);
      const Eigen::Vector3d ray_in_cad = gk.R.transpose() * cam_k.RayFromPixel(pixel);
      const auto hit = db.scene().FirstHit(gk.centre, ray_in_cad);
      if (!hit) continue;
      const Eigen::Vector3d c = hit->point;
      Eigen::Vector3d normal = hit->normal;
      if (normal.dot(gk.centre - c) < 0) normal = -normal;  // the side keyframe k sees
      const Eigen::Vector3d ray_k = (c - gk.centre).normalized();
      // The surface grid: spacing from keyframe k's pixel footprint at the point.
      const double step = o.sample_spacing_px * (c - gk.centre).norm() / db.CameraOf(k).fx;
      const Eigen::Vector3d t1 = normal.unitOrthogonal(), t2 = normal.cross(t1);
      std::vector<Eigen::Vector3d> points;  // one buffer for every grid of this sample
      auto grid = [&](int du, int dv) -> const std::vector<Eigen::Vector3d>& {
        points.clear();
        for (int v = -r; v <= r; ++v)
          for (int u = -r; u <= r; ++u)
            points.push_back(c + 0.005 * normal + step * ((u + du) * t1 + (v + dv) * t2));
        return points;
      };
      if (!Sample(db, k, images[k], grid(0, 0), &a)) continue;
      const bool flat_k = !Normalise(a);
      // Neighbours: keyframes that see the point from nearly the same side, nearest first.
      std::vector<std::pair<double, std::size_t>> near;
      for (std::size_t j = 0; j < n; ++j) {
        if (j == k || images[j].empty()) continue;
        const auto& gj = db.Geometry(j);
        const Eigen::Vector3d to = c - gj.centre;
        if (normal.dot(-to) <= 0 || to.normalized().dot(ray_k) < cos_max) continue;
        if (!ProjectIntoView(views[j], c, kVisibility).visible()) continue;
        near.push_back({(gj.centre - gk.centre).norm(), j});
      }
      std::sort(near.begin(), near.end());
      int compared = 0;
      for (const auto& [distance, j] : near) {
        if (compared >= o.neighbours) break;
        if (!Unoccluded(db.scene(), views[j], c + 0.01 * normal, kVisibility)) continue;
        // Flat in one and textured in the other is a disagreement (0); flat in both says nothing.
        if (!Sample(db, j, images[j], grid(0, 0), &b)) continue;
        const bool flat_j = !Normalise(b);
        ++compared;
        const std::pair<std::size_t, std::size_t> pair{std::min(k, j), std::max(k, j)};
        if (flat_k || flat_j) {
          if (flat_k != flat_j) out.push_back({pair, 0.0});
          continue;
        }
        double best = -1;
        for (int dv = -s; dv <= s; ++dv)
          for (int du = -s; du <= s; ++du) {
            if (!Sample(db, j, images[j], grid(du, dv), &b) || !Normalise(b)) continue;
            double dot = 0;
            for (std::size_t q = 0; q < a.size(); ++q) dot += a[q] * b[q];
            best = std::max(best, dot);
          }
        if (best > -1) out.push_back({pair, best});
      }
    }
  return out;
}

}  // namespace

PairScores ComparePairs(const SpatialDatabase& db, const std::vector<HalfImage>& images,
                        const Options& o) {
  const Status valid = o.Check();  // no message channel: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  const std::size_t n = db.project().map.keyframes.size();
  const std::vector<KeyframeView> views = KeyframeViews(db);
  // Each keyframe's comparisons on as many threads as there are cores, then gathered in keyframe
  // order: the scores and their order are those of one thread.
  std::vector<Comparisons> per_keyframe(n);
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  const auto work = [&] {
    for (std::size_t k; (k = next++) < n;) {
      try {
        per_keyframe[k] = CompareKeyframe(db, images, views, k, o);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  const unsigned threads = static_cast<unsigned>(std::clamp(ThreadCount(o.threads), 1, 8));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads && t < n; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  PairScores scores;
  for (const Comparisons& list : per_keyframe)
    for (const auto& [pair, ncc] : list) scores[pair].push_back(ncc);
  return scores;
}

}  // namespace plumbline::view_consistency
