// LocateStepEdge (edge_locator.hpp). Why centroids of pixel differences along rows or columns:
// a step edge integrated over a pixel (or over the renderers' regular 2x2 sub-samples) gives
// differences between neighbouring pixels whose centroid is the step's position exactly, at any
// sub-pixel phase and for any slant (the blur kernel's spectrum vanishes at the sampling
// frequency); a parabola through the largest difference, or interpolating across a slanted
// normal, is biased by up to a few tenths of a pixel depending on the phase.
#include "plumbline/eval/edge_locator.hpp"

#include <algorithm>
#include <cmath>

#include "plumbline/util/result.hpp"

namespace plumbline {
namespace {

bool NearVertical(const Eigen::Vector2d& d) { return std::abs(d.y()) >= std::abs(d.x()); }

}  // namespace

void FitLine(const std::vector<Eigen::Vector2d>& points, Eigen::Vector2d* point,
             Eigen::Vector2d* direction, double* max_residual, double* rms_residual) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& p : points) mean += p;
  mean /= std::max<size_t>(1, points.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& p : points) cov += (p - mean) * (p - mean).transpose();
  // The direction is the eigenvector of the larger eigenvalue (closed form for 2x2).
  const double a = cov(0, 0), b = cov(0, 1), c = cov(1, 1);
  const double angle = 0.5 * std::atan2(2 * b, a - c);
  const Eigen::Vector2d d(std::cos(angle), std::sin(angle)), n(-d.y(), d.x());
  double worst = 0, sum2 = 0;
  for (const auto& p : points) {
    const double r = (p - mean).dot(n);
    worst = std::max(worst, std::abs(r));
    sum2 += r * r;
  }
  *point = mean;
  *direction = d;
  *max_residual = worst;
  *rms_residual = points.empty() ? 0 : std::sqrt(sum2 / points.size());
}

int ScanLineOf(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const EdgeSample& sample) {
  return static_cast<int>(std::lround(NearVertical(b - a) ? sample.point.y() : sample.point.x()));
}

EdgeFit LocateStepEdge(const GreyImageView& image, const Eigen::Vector2d& a,
                       const Eigen::Vector2d& b, bool bright_left,
                       const EdgeLocatorOptions& options, const std::vector<int>* only_lines) {
  const Status valid = options.Check();
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  PLUMBLINE_CHECK(image.pixels && image.width > 1 && image.height > 1,
                  "edge locator needs an image");
  PLUMBLINE_CHECK(options.search_px > 0 && options.scan_step_px > 0,
                  "edge locator options out of range");
  EdgeFit fit;
  const double length = (b - a).norm();
  if (length < 2) return fit;
  const Eigen::Vector2d d = (b - a) / length;
  const Eigen::Vector2d left(d.y(), -d.x());
  const Eigen::Vector2d bright = bright_left ? left : Eigen::Vector2d(-left);
  const bool rows = NearVertical(d);
  const int t_axis = rows ? 1 : 0,
            s_axis = 1 - t_axis;  // t: scan-line index, s: along the scan line
  // +1 when the bright side is at the smaller s, so that oriented differences of the expected
  // step are positive.
  const double sign = bright[s_axis] < 0 ? 1.0 : -1.0;
  const double margin = std::max(options.end_margin * length, options.min_end_margin_px);
  const double reach = options.search_px;
  const int context = static_cast<int>(std::ceil(reach)) + 2;
  const double slope = d[s_axis] / d[t_axis];
  const double max_spread = std::sqrt(1.0 / 6 + slope * slope / 12) + options.max_extra_spread_px;
  const int sharp_half_width = static_cast<int>(std::ceil(0.5 * (1 + std::abs(slope)) + 0.5));

  const int t_lo = static_cast<int>(std::ceil(std::min(a[t_axis], b[t_axis])));
  const int t_hi = static_cast<int>(std::floor(std::max(a[t_axis], b[t_axis])));
  std::vector<double> diff;
  std::vector<Eigen::Vector2d> points;
  double offset_sum = 0;
  for (int t = t_lo; t <= t_hi; t += options.scan_step_px) {
    if (only_lines && !std::binary_search(only_lines->begin(), only_lines->end(), t)) continue;
    const double along = (t - a[t_axis]) / d[t_axis];
    if (along < margin || along > length - margin) continue;
    const double s_expected = a[s_axis] + along * d[s_axis];
    ++fit.counts.lines;
    // Pixels k0 .. k1 along the scan line; difference i sits at s = k0 + i + 0.5.
    const int k0 = static_cast<int>(std::floor(s_expected)) - context;
    const int k1 = static_cast<int>(std::ceil(s_expected)) + context;
    auto pixel = [&](int k) { return rows ? image.at(k, t) : image.at(t, k); };
    bool masked = false;
    for (int k = k0; k <= k1 && !masked; ++k)
      masked = rows ? !image.usable(k, t) : !image.usable(t, k);
    if (masked) {
      ++fit.counts.masked;
      continue;
    }
    diff.resize(k1 - k0);
    for (int k = k0; k < k1; ++k) diff[k - k0] = sign * (pixel(k) - pixel(k + 1));
    // The largest difference of either sign whose position is within reach of the expected line.
    int peak = -1, trough = -1;
    for (int i = 0; i < static_cast<int>(diff.size()); ++i) {
      if (std::abs(k0 + i + 0.5 - s_expected) > reach) continue;
      if (peak < 0 || diff[i] > diff[peak]) peak = i;
      if (trough < 0 || diff[i] < diff[trough]) trough = i;
    }
    if (peak < 0 || diff[peak] <= 0 || -diff[trough] > diff[peak]) {
      ++fit.counts.wrong_polarity;
      continue;
    }
    // The contiguous peak: neighbours above a tenth of its height, and at least every difference a
    // sharp step of this slant can touch (its ramp across a scan line is 1 + |slope| px wide), so
    // that small tails are not cut off on one side only.
    const double floor = 0.1 * diff[peak];
    const int last = static_cast<int>(diff.size()) - 1;
    int lo = std::max(0, peak - sharp_half_width), hi = std::min(last, peak + sharp_half_width);
    while (lo > 0 && diff[lo - 1] > floor) --lo;
    while (hi < last && diff[hi + 1] > floor) ++hi;
    double step = 0, moment = 0;
    for (int i = lo; i <= hi; ++i) {
      step += diff[i];
      moment += diff[i] * (k0 + i + 0.5);
    }
    if (step < options.min_step) {
      ++fit.counts.weak;
      continue;
    }
    // A rival: another local maximum of the same sign above max_rival of the peak, separated from
    // it by a dip (inside the contiguous peak: a shoulder, two steps merged by the blur).
    // Outside the peak, any difference of either sign that large is another edge within reach (a
    // mortar joint or a brick sliver against the frame, the frame's inner edge): no clean step.
    bool rival = false;
    for (int i = 0; i < static_cast<int>(diff.size()) && !rival; ++i)
      rival = (i < lo || i > hi) && std::abs(diff[i]) > options.max_rival * diff[peak];
    for (int i = 1; i + 1 < static_cast<int>(diff.size()) && !rival; ++i) {
      if (i == peak || diff[i] < options.max_rival * diff[peak]) continue;
      if (diff[i] < diff[i - 1] || diff[i] < diff[i + 1]) continue;
      double dip = diff[i];
      for (int j = std::min(i, peak); j <= std::max(i, peak); ++j) dip = std::min(dip, diff[j]);
      rival = dip < 0.8 * diff[i];
    }
    if (rival) {
      ++fit.counts.rival;
      continue;
    }
    const double s = moment / step;
    double variance = 0;
    for (int i = lo; i <= hi; ++i) variance += diff[i] * std::pow(k0 + i + 0.5 - s, 2);
    if (std::sqrt(variance / step) > max_spread) {
      ++fit.counts.spread;
      continue;
    }
    Eigen::Vector2d p;
    p[t_axis] = t;
    p[s_axis] = s;
    points.push_back(p);
    fit.samples.push_back({p, step, along});
    offset_sum += (p - a).dot(-bright);
  }
  // Second pass: steps well under the edge's median are against something else than the wall.
  if (!fit.samples.empty() && options.min_relative_step > 0) {
    std::vector<double> steps;
    for (const auto& smp : fit.samples) steps.push_back(smp.step);
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    const double keep = options.min_relative_step * steps[steps.size() / 2];
    std::vector<EdgeSample> kept;
    points.clear();
    offset_sum = 0;
    for (const auto& smp : fit.samples)
      if (smp.step >= keep) {
        kept.push_back(smp);
        points.push_back(smp.point);
        offset_sum += (smp.point - a).dot(-bright);
      } else {
        ++fit.counts.weak;
      }
    fit.samples = std::move(kept);
  }
  fit.counts.located = static_cast<int>(points.size());
  if (static_cast<int>(points.size()) < std::max(2, options.min_samples)) return fit;
  FitLine(points, &fit.point, &fit.direction, &fit.raw_max_residual_px, &fit.rms_residual_px);
  fit.offset_px = offset_sum / points.size();
  // The straightness figure on crossings averaged over smooth_lines consecutive scan lines.
  const Eigen::Vector2d normal(-fit.direction.y(), fit.direction.x());
  const int half = std::max(0, options.smooth_lines / 2);
  const int need = std::max(1, (2 * half + 1 + 1) / 2);
  fit.max_residual_px = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    double sum = 0;
    int n = 0;
    for (size_t j = i >= static_cast<size_t>(half) ? i - half : 0;
         j < points.size() && j <= i + half; ++j)
      if (std::abs(points[j][t_axis] - points[i][t_axis]) <= half * options.scan_step_px + 1e-9) {
        sum += (points[j] - fit.point).dot(normal);
        ++n;
      }
    if (n >= need) fit.max_residual_px = std::max(fit.max_residual_px, std::abs(sum / n));
  }
  fit.ok = true;
  return fit;
}

}  // namespace plumbline
