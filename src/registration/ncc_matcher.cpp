#include "plumbline/registration/ncc_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

namespace plumbline {
namespace {

// Patch of image 0 as zero-mean, unit-norm values (once per match).
struct Template {
  std::vector<float> values;
  bool ok = false;
};

Template MakeTemplate(const GrayImage& image, const Eigen::Vector2d& p, int r) {
  Template t;
  if (!image.Contains(p.x(), p.y(), r)) return t;
  const bool integral = p.x() == std::floor(p.x()) && p.y() == std::floor(p.y());
  for (int dy = -r; dy <= r; ++dy)
    for (int dx = -r; dx <= r; ++dx)
      t.values.push_back(integral
                             ? image.at(static_cast<int>(p.x()) + dx, static_cast<int>(p.y()) + dy)
                             : image.Sample(p.x() + dx, p.y() + dy));
  double mean = 0;
  for (float v : t.values) mean += v;
  mean /= static_cast<double>(t.values.size());
  double norm = 0;
  for (float& v : t.values) {
    v = static_cast<float>(v - mean);
    norm += static_cast<double>(v) * v;
  }
  if (norm < 1e-6 * t.values.size()) return t;  // flat patch: no texture to match
  const float inv = static_cast<float>(1.0 / std::sqrt(norm));
  for (float& v : t.values) v *= inv;
  t.ok = true;
  return t;
}

// NCC of a template against the integer-position patch at (x, y) of image 1.
double NccAt(const Template& t, const GrayImage& image, int x, int y, int r) {
  if (x - r < 0 || y - r < 0 || x + r >= image.width || y + r >= image.height) return -1;
  double sum = 0, sum_sq = 0, dot = 0;
  size_t k = 0;
  for (int dy = -r; dy <= r; ++dy) {
    const float* row = &image.pixels[static_cast<size_t>(y + dy) * image.width + (x - r)];
    for (int dx = 0; dx <= 2 * r; ++dx, ++k) {
      const double v = row[dx];
      sum += v;
      sum_sq += v * v;
      dot += v * t.values[k];
    }
  }
  const double n = static_cast<double>(t.values.size());
  const double var = sum_sq - sum * sum / n;
  if (var < 1e-6 * n) return -1;
  // The template is zero-mean, so sum(t * (v - mean_v)) = sum(t * v).
  return dot / std::sqrt(var);
}

// Sub-pixel position of the integer peak (bx, by) whose score is `best`.
Eigen::Vector2d SubPixelPeak(const Template& tmpl, const GrayImage& image1, int bx, int by, int r,
                             double best) {
  // Sub-pixel peak: a 2D quadratic fitted to the 3x3 scores around the best pixel (captures a
  // peak elongated along an edge better than two 1D parabolas, which remain the fallback).
  auto s_at = [&](int x, int y) { return NccAt(tmpl, image1, x, y, r); };
  double grid[3][3];
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) grid[dy + 1][dx + 1] = s_at(bx + dx, by + dy);
  // Least squares on the 3x3 stencil has closed-form coefficients.
  double gx = 0, gy = 0, gxx = 0, gyy = 0, gxy = 0;
  for (int dy = -1; dy <= 1; ++dy)
    for (int dx = -1; dx <= 1; ++dx) {
      const double v = grid[dy + 1][dx + 1];
      gx += dx * v / 6.0;
      gy += dy * v / 6.0;
      gxy += dx * dy * v / 4.0;
      gxx += (dx * dx - 2.0 / 3.0) * v / 2.0;  // second differences averaged over rows
      gyy += (dy * dy - 2.0 / 3.0) * v / 2.0;
    }
  // f = c + gx x + gy y + gxx x^2 + gxy x y + gyy y^2; vertex where the gradient vanishes.
  const double det = 4 * gxx * gyy - gxy * gxy;
  Eigen::Vector2d offset(0, 0);
  if (gxx < 0 && det > 1e-12) {
    offset = Eigen::Vector2d((-2 * gyy * gx + gxy * gy) / det, (-2 * gxx * gy + gxy * gx) / det);
  }
  if (!(offset.cwiseAbs().maxCoeff() <= 0.75)) {
    auto vertex = [](double l, double c, double rr) {
      const double denom = l - 2 * c + rr;
      return std::abs(denom) > 1e-12 ? std::clamp(0.5 * (l - rr) / denom, -0.5, 0.5) : 0.0;
    };
    offset =
        Eigen::Vector2d(vertex(grid[1][0], best, grid[1][2]), vertex(grid[0][1], best, grid[2][1]));
  }
  return Eigen::Vector2d(bx, by) + offset;
}

// The scores of the pixels searched: a grid over the image and a margin (the band reaches past the
// border by at most band_px), with the pixels scored in the order they were. It was a hash map
// keyed by the packed position; the grid gives the same answers (ties are broken by PixelKey, not
// by the order of a walk) a third of a registration sooner.
long long PixelKey(int x, int y) {
  return (static_cast<long long>(x) << 32) ^ static_cast<unsigned>(y);
}

class ScoreMap {
 public:
  ScoreMap(const GrayImage& image, int margin)
      : margin_(margin),
        width_(image.width + 2 * margin),
        height_(image.height + 2 * margin),
        has_(static_cast<size_t>(width_) * height_, 0),
        score_(new double[static_cast<size_t>(width_) * height_]) {}
  bool Inside(int x, int y) const {
    return x >= -margin_ && y >= -margin_ && x < width_ - margin_ && y < height_ - margin_;
  }
  // The score of (x, y), or nullptr when it was not scored.
  const double* Find(int x, int y) const {
    if (!Inside(x, y)) return nullptr;
    const size_t i = Index(x, y);
    return has_[i] ? &score_[i] : nullptr;
  }
  bool Has(int x, int y) const { return Find(x, y) != nullptr; }
  void Set(int x, int y, double s) {
    const size_t i = Index(x, y);
    if (!has_[i]) scored_.push_back(static_cast<int>(i));
    has_[i] = 1;
    score_[i] = s;
  }
  size_t size() const { return scored_.size(); }
  // Calls f(x, y, score) for every pixel scored.
  template <class F>
  void ForEach(F f) const {
    for (const int i : scored_) f(i % width_ - margin_, i / width_ - margin_, score_[i]);
  }

 private:
  size_t Index(int x, int y) const {
    return static_cast<size_t>(y + margin_) * width_ + static_cast<size_t>(x + margin_);
  }
  int margin_, width_, height_;
  std::vector<unsigned char> has_;
  std::unique_ptr<double[]> score_;  // set where has_ is
  std::vector<int> scored_;
};

// The epipolar curve: the click's ray at sampled depths, projected into image 1 (through the
// distortion, so the curve is exact, not a straight line of the undistorted geometry). Only the
// samples whose patch fits in image 1 are kept.
std::vector<Eigen::Vector2d> EpipolarCurve(const GrayImage& image1, const Camera& camera,
                                           const Camera& camera1, const Rigid3d& cam1_from_cam0,
                                           const Eigen::Vector2d& pixel0, const NccOptions& o) {
  const Eigen::Vector3d ray0 = camera.RayFromPixel(pixel0);
  const double baseline = std::max(1e-9, cam1_from_cam0.Center().norm());
  const double d_min = o.min_depth > 0 ? o.min_depth : 1e-3 * baseline;
  const double d_max = o.max_depth > d_min ? o.max_depth : 1e3 * baseline;
  std::vector<Eigen::Vector2d> curve;
  const int samples = 4000;
  for (int i = 0; i <= samples; ++i) {
    const double d = d_min * std::pow(d_max / d_min, static_cast<double>(i) / samples);
    const auto px = camera1.Project(cam1_from_cam0 * (d * ray0));
    if (px && image1.Contains(px->x(), px->y(), o.patch_radius)) curve.push_back(*px);
  }
  return curve;
}

// Every integer pixel within band_px of the curve, scored once.
ScoreMap ScoreBand(const Template& tmpl, const GrayImage& image1,
                   const std::vector<Eigen::Vector2d>& curve, const NccOptions& o) {
  const int band = static_cast<int>(std::ceil(o.band_px));
  ScoreMap scores(image1, band + 2);
  const double band_sq = o.band_px * o.band_px;
  Eigen::Vector2d last_kept(-1e9, -1e9);
  for (size_t i = 0; i < curve.size(); ++i) {
    if ((curve[i] - last_kept).norm() < 0.25) continue;  // dense samples: skip near-repeats
    last_kept = curve[i];
    const int cx = static_cast<int>(std::lround(curve[i].x())),
              cy = static_cast<int>(std::lround(curve[i].y()));
    for (int dy = -band; dy <= band; ++dy)
      for (int dx = -band; dx <= band; ++dx) {
        // Squared distances: libm's hypot was a quarter of a registration here.
        const double ex = cx + dx - curve[i].x(), ey = cy + dy - curve[i].y();
        if (ex * ex + ey * ey > band_sq) continue;
        if (!scores.Has(cx + dx, cy + dy))
          scores.Set(cx + dx, cy + dy, NccAt(tmpl, image1, cx + dx, cy + dy, o.patch_radius));
      }
  }
  return scores;
}

// The best-scoring pixel (ties: the smaller key, so that the hash order does not decide).
struct BestPixel {
  int x = 0, y = 0;
  double score = -2;
};
BestPixel BestScore(const ScoreMap& scores) {
  BestPixel b;
  scores.ForEach([&](int x, int y, double s) {
    if (s > b.score || (s == b.score && PixelKey(x, y) < PixelKey(b.x, b.y))) {
      b.score = s;
      b.x = x;
      b.y = y;
    }
  });
  return b;
}

// The strongest competitor: the best score outside the peak's neighbourhood that is itself a
// local maximum (so the shoulders of the main peak do not count); -1 when there is none.
double SecondScore(const ScoreMap& scores, const BestPixel& b, double min_separation_px) {
  double second = -1;
  scores.ForEach([&](int x, int y, double s) {
    const double ex = x - b.x, ey = y - b.y;
    if (ex * ex + ey * ey < min_separation_px * min_separation_px || s <= second) return;
    bool local_max = true;
    for (int dy = -1; dy <= 1 && local_max; ++dy)
      for (int dx = -1; dx <= 1 && local_max; ++dx) {
        const double* n = scores.Find(x + dx, y + dy);
        if ((dx || dy) && n && *n > s) local_max = false;
      }
    if (local_max) second = s;
  });
  return second;
}

// Every distinct peak good enough to be the match, best first (greedy, min_peak_separation_px
// apart), for the geometric choice among them when the facade repeats. The best pixel's peak is
// `best_subpixel`, already refined.
std::vector<NccPeak> DistinctPeaks(const ScoreMap& scores, const Template& tmpl,
                                   const GrayImage& image1, const BestPixel& b,
                                   const Eigen::Vector2d& best_subpixel, const NccOptions& o) {
  std::vector<std::pair<double, std::pair<int, int>>> maxima;
  scores.ForEach([&](int x, int y, double s) {
    if (s < o.min_score) return;
    const long long k = PixelKey(x, y);
    bool local_max = true;
    for (int dy = -1; dy <= 1 && local_max; ++dy)
      for (int dx = -1; dx <= 1 && local_max; ++dx) {
        const double* n = scores.Find(x + dx, y + dy);
        if ((dx || dy) && n && (*n > s || (*n == s && PixelKey(x + dx, y + dy) < k)))
          local_max = false;
      }
    if (local_max) maxima.push_back({s, {x, y}});
  });
  std::sort(maxima.begin(), maxima.end(), [](const auto& a, const auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  std::vector<NccPeak> peaks;
  for (const auto& [s, xy] : maxima) {
    if (static_cast<int>(peaks.size()) >= o.max_peaks) break;
    bool separate = true;
    for (const NccPeak& q : peaks)
      if ((Eigen::Vector2d(xy.first, xy.second) - q.pixel).squaredNorm() <
          o.min_peak_separation_px * o.min_peak_separation_px)
        separate = false;
    if (!separate) continue;
    const bool is_best = xy.first == b.x && xy.second == b.y;
    peaks.push_back({is_best ? best_subpixel
                             : SubPixelPeak(tmpl, image1, xy.first, xy.second, o.patch_radius, s),
                     s});
  }
  // The best pixel is a local maximum scoring best: it comes first whenever it is good enough.
  if (!peaks.empty() && peaks.front().pixel != best_subpixel) {
    auto it = std::find_if(peaks.begin(), peaks.end(),
                           [&](const NccPeak& q) { return q.pixel == best_subpixel; });
    if (it != peaks.end()) std::rotate(peaks.begin(), it, it + 1);
  }
  return peaks;
}

}  // namespace

double PatchNcc(const GrayImage& image0, const Eigen::Vector2d& p0, const GrayImage& image1,
                const Eigen::Vector2d& p1, int radius) {
  const Template a = MakeTemplate(image0, p0, radius), b = MakeTemplate(image1, p1, radius);
  if (!a.ok || !b.ok) return -1;
  double dot = 0;
  for (size_t i = 0; i < a.values.size(); ++i)
    dot += static_cast<double>(a.values[i]) * b.values[i];
  return dot;
}

NccMatch MatchAlongEpipolar(const GrayImage& image0, const GrayImage& image1, const Camera& camera,
                            const Rigid3d& cam1_from_cam0, const Eigen::Vector2d& pixel0,
                            const NccOptions& o) {
  return MatchAlongEpipolar(image0, image1, camera, camera, cam1_from_cam0, pixel0, o);
}

NccMatch MatchAlongEpipolar(const GrayImage& image0, const GrayImage& image1, const Camera& camera,
                            const Camera& camera1, const Rigid3d& cam1_from_cam0,
                            const Eigen::Vector2d& pixel0, const NccOptions& o) {
  NccMatch m;
  if (Status s = o.Check(); !s) {
    m.message = s.error().message;
    return m;
  }
  const int r = o.patch_radius;
  if (!camera.IsInside(pixel0) || !image0.Contains(pixel0.x(), pixel0.y(), r)) {
    m.message = "the click is outside keyframe 0 or too close to its border for an 11x11 patch";
    return m;
  }
  const Template tmpl = MakeTemplate(image0, pixel0, r);
  if (!tmpl.ok) {
    m.message = "the patch around the click is flat: nothing to match";
    return m;
  }
  const std::vector<Eigen::Vector2d> curve =
      EpipolarCurve(image1, camera, camera1, cam1_from_cam0, pixel0, o);
  if (curve.empty()) {
    m.message = "the epipolar line of the click does not cross keyframe 1";
    return m;
  }
  const ScoreMap scores = ScoreBand(tmpl, image1, curve, o);
  m.candidates = static_cast<int>(scores.size());
  const BestPixel b = BestScore(scores);
  const double best = b.score;
  const double second = SecondScore(scores, b, o.min_peak_separation_px);
  m.score = best;
  m.second_score = second;
  m.pixel = SubPixelPeak(tmpl, image1, b.x, b.y, r, best);
  m.peaks = DistinctPeaks(scores, tmpl, image1, b, m.pixel, o);
  if (best < o.min_score) {
    m.message = "no good match in keyframe 1 (best NCC " + std::to_string(best).substr(0, 5) +
                " < " + std::to_string(o.min_score).substr(0, 4) +
                "): is the corner visible there?";
    return m;
  }
  if (second > o.max_second_ratio * best) {
    m.message = "ambiguous match in keyframe 1 (two peaks, NCC " +
                std::to_string(best).substr(0, 5) + " and " + std::to_string(second).substr(0, 5) +
                "): click a more distinctive corner";
    return m;
  }
  m.ok = true;
  return m;
}

}  // namespace plumbline
