// LocateStepEdge (edge_locator.hpp). Why centroids of pixel differences along rows or columns:
// a step edge integrated over a pixel (or over the renderers' regular 2x2 sub-samples) gives
// differences between neighbouring pixels whose centroid is the step's position exactly, at any
// sub-pixel phase and for any slant (the blur kernel's spectrum vanishes at the sampling
// frequency); a parabola through the largest difference, or interpolating across a slanted
// normal, is biased by up to a few tenths of a pixel depending on the phase.
#include "plumbline/eval/edge_locator.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "plumbline/util/result.hpp"

namespace plumbline {
namespace {

bool NearVertical(const Eigen::Vector2d& d) { return std::abs(d.y()) >= std::abs(d.x()); }

// What every scan line across one segment shares.
struct ScanFrame {
  Eigen::Vector2d d;           // unit direction a -> b
  Eigen::Vector2d bright;      // unit normal towards the brighter side
  bool rows = false;           // scan along rows (a near-vertical edge), else along columns
  int t_axis = 0, s_axis = 0;  // t: scan-line index, s: along the scan line
  // +1 when the bright side is at the smaller s, so that oriented differences of the expected
  // step are positive.
  double sign = 1;
  double margin = 0;  // skipped at each end of the segment, px
  double reach = 0;
  int context = 0;  // pixels read beyond the reach either side
  double max_spread = 0;
  int sharp_half_width = 0;
};

ScanFrame MakeScanFrame(const Eigen::Vector2d& a, const Eigen::Vector2d& b, double length,
                        bool bright_left, const EdgeLocatorOptions& options) {
  ScanFrame frame;
  const Eigen::Vector2d d = (b - a) / length;
  const Eigen::Vector2d left(d.y(), -d.x());
  frame.d = d;
  frame.bright = bright_left ? left : Eigen::Vector2d(-left);
  frame.rows = NearVertical(d);
  frame.t_axis = frame.rows ? 1 : 0;
  frame.s_axis = 1 - frame.t_axis;
  frame.sign = frame.bright[frame.s_axis] < 0 ? 1.0 : -1.0;
  frame.margin = std::max(options.end_margin * length, options.min_end_margin_px);
  frame.reach = options.search_px;
  frame.context = static_cast<int>(std::ceil(frame.reach)) + 2;
  const double slope = d[frame.s_axis] / d[frame.t_axis];
  frame.max_spread = std::sqrt(1.0 / 6 + slope * slope / 12) + options.max_extra_spread_px;
  frame.sharp_half_width = static_cast<int>(std::ceil(0.5 * (1 + std::abs(slope)) + 0.5));
  return frame;
}

// The oriented differences of pixels k0 .. k1 along scan line t into *diff (difference i sits at
// s = k0 + i + 0.5); false when any of those pixels is masked or outside the image.
bool ReadDifferences(const GreyImageView& image, const ScanFrame& frame, int t, int k0, int k1,
                     std::vector<double>* diff) {
  const bool rows = frame.rows;
  auto pixel = [&](int k) { return rows ? image.at(k, t) : image.at(t, k); };
  bool masked = false;
  for (int k = k0; k <= k1 && !masked; ++k)
    masked = rows ? !image.usable(k, t) : !image.usable(t, k);
  if (masked) return false;
  diff->resize(k1 - k0);
  for (int k = k0; k < k1; ++k) (*diff)[k - k0] = frame.sign * (pixel(k) - pixel(k + 1));
  return true;
}

// The largest difference of either sign whose position is within reach of the expected line;
// -1 when there is none or the largest is of the wrong polarity.
int FindPeak(const std::vector<double>& diff, int k0, double s_expected, double reach) {
  int peak = -1, trough = -1;
  for (int i = 0; i < static_cast<int>(diff.size()); ++i) {
    if (std::abs(k0 + i + 0.5 - s_expected) > reach) continue;
    if (peak < 0 || diff[i] > diff[peak]) peak = i;
    if (trough < 0 || diff[i] < diff[trough]) trough = i;
  }
  if (peak < 0 || diff[peak] <= 0 || -diff[trough] > diff[peak]) return -1;
  return peak;
}

// A rival: another local maximum of the same sign above max_rival of the peak, separated from
// it by a dip (inside the contiguous peak lo .. hi: a shoulder, two steps merged by the blur).
// Outside the peak, any difference of either sign that large is another edge within reach (a
// mortar joint or a brick sliver against the frame, the frame's inner edge): no clean step.
bool HasRival(const std::vector<double>& diff, int peak, int lo, int hi, double max_rival) {
  bool rival = false;
  for (int i = 0; i < static_cast<int>(diff.size()) && !rival; ++i)
    rival = (i < lo || i > hi) && std::abs(diff[i]) > max_rival * diff[peak];
  for (int i = 1; i + 1 < static_cast<int>(diff.size()) && !rival; ++i) {
    if (i == peak || diff[i] < max_rival * diff[peak]) continue;
    if (diff[i] < diff[i - 1] || diff[i] < diff[i + 1]) continue;
    double dip = diff[i];
    for (int j = std::min(i, peak); j <= std::max(i, peak); ++j) dip = std::min(dip, diff[j]);
    rival = dip < 0.8 * diff[i];
  }
  return rival;
}

struct Crossing {
  double s = 0;     // along the scan line, px
  double step = 0;  // the sum of the peak's differences
};

// The step's crossing of scan line t, expected at s_expected; nullopt, with the reason counted in
// *counts, when the line is rejected. *diff_buffer is scratch space.
std::optional<Crossing> LocateOnScanLine(const GreyImageView& image, const ScanFrame& frame,
                                         const EdgeLocatorOptions& options, int t,
                                         double s_expected, std::vector<double>* diff_buffer,
                                         EdgeScanCounts* counts) {
  // Pixels k0 .. k1 along the scan line; difference i sits at s = k0 + i + 0.5.
  const int k0 = static_cast<int>(std::floor(s_expected)) - frame.context;
  const int k1 = static_cast<int>(std::ceil(s_expected)) + frame.context;
  if (!ReadDifferences(image, frame, t, k0, k1, diff_buffer)) {
    ++counts->masked;
    return std::nullopt;
  }
  const std::vector<double>& diff = *diff_buffer;
  const int peak = FindPeak(diff, k0, s_expected, frame.reach);
  if (peak < 0) {
    ++counts->wrong_polarity;
    return std::nullopt;
  }
  // The contiguous peak: neighbours above a tenth of its height, and at least every difference a
  // sharp step of this slant can touch (its ramp across a scan line is 1 + |slope| px wide), so
  // that small tails are not cut off on one side only.
  const double floor = 0.1 * diff[peak];
  const int last = static_cast<int>(diff.size()) - 1;
  int lo = std::max(0, peak - frame.sharp_half_width),
      hi = std::min(last, peak + frame.sharp_half_width);
  while (lo > 0 && diff[lo - 1] > floor) --lo;
  while (hi < last && diff[hi + 1] > floor) ++hi;
  double step = 0, moment = 0;
  for (int i = lo; i <= hi; ++i) {
    step += diff[i];
    moment += diff[i] * (k0 + i + 0.5);
  }
  if (step < options.min_step) {
    ++counts->weak;
    return std::nullopt;
  }
  if (HasRival(diff, peak, lo, hi, options.max_rival)) {
    ++counts->rival;
    return std::nullopt;
  }
  const double s = moment / step;
  double variance = 0;
  for (int i = lo; i <= hi; ++i) variance += diff[i] * std::pow(k0 + i + 0.5 - s, 2);
  if (std::sqrt(variance / step) > frame.max_spread) {
    ++counts->spread;
    return std::nullopt;
  }
  return Crossing{s, step};
}

// Second pass: steps well under the edge's median are against something else than the wall.
// Rebuilds *points and *offset_sum from the samples kept.
void DropWeakSteps(double min_relative_step, const Eigen::Vector2d& a,
                   const Eigen::Vector2d& bright, EdgeFit* fit,
                   std::vector<Eigen::Vector2d>* points, double* offset_sum) {
  std::vector<double> steps;
  for (const auto& smp : fit->samples) steps.push_back(smp.step);
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  const double keep = min_relative_step * steps[steps.size() / 2];
  std::vector<EdgeSample> kept;
  points->clear();
  *offset_sum = 0;
  for (const auto& smp : fit->samples)
    if (smp.step >= keep) {
      kept.push_back(smp);
      points->push_back(smp.point);
      *offset_sum += (smp.point - a).dot(-bright);
    } else {
      ++fit->counts.weak;
    }
  fit->samples = std::move(kept);
}

// The straightness figure on crossings averaged over smooth_lines consecutive scan lines: the
// largest distance of such an average from the fitted line.
double SmoothedMaxResidual(const std::vector<Eigen::Vector2d>& points,
                           const Eigen::Vector2d& line_point, const Eigen::Vector2d& direction,
                           int t_axis, const EdgeLocatorOptions& options) {
  const Eigen::Vector2d normal(-direction.y(), direction.x());
  const int half = std::max(0, options.smooth_lines / 2);
  const int need = std::max(1, (2 * half + 1 + 1) / 2);
  double worst = 0;
  for (size_t i = 0; i < points.size(); ++i) {
    double sum = 0;
    int n = 0;
    for (size_t j = i >= static_cast<size_t>(half) ? i - half : 0;
         j < points.size() && j <= i + half; ++j)
      if (std::abs(points[j][t_axis] - points[i][t_axis]) <= half * options.scan_step_px + 1e-9) {
        sum += (points[j] - line_point).dot(normal);
        ++n;
      }
    if (n >= need) worst = std::max(worst, std::abs(sum / n));
  }
  return worst;
}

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
  const ScanFrame frame = MakeScanFrame(a, b, length, bright_left, options);
  const int t_axis = frame.t_axis, s_axis = frame.s_axis;
  const Eigen::Vector2d& d = frame.d;

  const int t_lo = static_cast<int>(std::ceil(std::min(a[t_axis], b[t_axis])));
  const int t_hi = static_cast<int>(std::floor(std::max(a[t_axis], b[t_axis])));
  std::vector<double> diff;
  std::vector<Eigen::Vector2d> points;
  double offset_sum = 0;
  for (int t = t_lo; t <= t_hi; t += options.scan_step_px) {
    if (only_lines && !std::binary_search(only_lines->begin(), only_lines->end(), t)) continue;
    const double along = (t - a[t_axis]) / d[t_axis];
    if (along < frame.margin || along > length - frame.margin) continue;
    const double s_expected = a[s_axis] + along * d[s_axis];
    ++fit.counts.lines;
    const auto crossing =
        LocateOnScanLine(image, frame, options, t, s_expected, &diff, &fit.counts);
    if (!crossing) continue;
    Eigen::Vector2d p;
    p[t_axis] = t;
    p[s_axis] = crossing->s;
    points.push_back(p);
    fit.samples.push_back({p, crossing->step, along});
    offset_sum += (p - a).dot(-frame.bright);
  }
  if (!fit.samples.empty() && options.min_relative_step > 0)
    DropWeakSteps(options.min_relative_step, a, frame.bright, &fit, &points, &offset_sum);
  fit.counts.located = static_cast<int>(points.size());
  if (static_cast<int>(points.size()) < std::max(2, options.min_samples)) return fit;
  FitLine(points, &fit.point, &fit.direction, &fit.raw_max_residual_px, &fit.rms_residual_px);
  fit.offset_px = offset_sum / points.size();
  fit.max_residual_px = SmoothedMaxResidual(points, fit.point, fit.direction, t_axis, options);
  fit.ok = true;
  return fit;
}

}  // namespace plumbline
