#include <random>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plumbline/eval/paper_experiment.hpp"
#include "plumbline/image/gray_image.hpp"
#include "plumbline/metric/corner_snap.hpp"
#include "plumbline/metric/measure.hpp"
#include "plumbline/metric/paper_measure.hpp"
#include "plumbline/spatial/query.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline {

ExperimentReport RunPaperExperiment(const SpatialDatabase& db,
                                    const std::vector<WindowTruthInput>& windows,
                                    const std::vector<Rigid3d>& truth, const ExperimentOptions& o) {
  ExperimentReport r;
  if (Status s = o.Check(); !s) {
    r.error = s.error().message;
    return r;
  }
  int seen_whole = 0;
  std::string last_failure;
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> noise(0, 1);
  MeasureOptions mo;
  mo.click_sigma_px = o.click_noise_px;
  for (const WindowTruthInput& w : windows) {
    if (r.windows >= o.max_windows) break;
    if (!o.element_prefix.empty() && w.element.rfind(o.element_prefix, 0) != 0) continue;
    const QueryResult q = QueryElement(db, w.element);
    if (!q.ok || q.views.empty() || !q.views[0].whole) continue;  // no view shows it whole
    size_t k = 0;
    while (k < db.project().map.keyframes.size() &&
           db.project().map.keyframes[k].id != q.views[0].keyframe)
      ++k;
    if (k >= truth.size()) continue;
    const Camera& cam = db.CameraOf(k);
    std::array<Eigen::Vector2d, 4> px;
    bool inside = true;
    for (int i = 0; i < 4; ++i) {
      const auto p = cam.Project(truth[k] * w.asbuilt_corners[i]);
      inside = inside && p && cam.IsInside(*p);
      if (p) px[i] = *p + o.click_noise_px * Eigen::Vector2d(noise(rng), noise(rng));
    }
    if (!inside) continue;
    ++seen_whole;
    auto image = LoadGrayImage(db.ImagePath(k));
    if (!image) {
      r.error = image.error().message;
      return r;
    }
    std::array<Eigen::Vector2d, 4> plane_px = px;
    if (o.snap_plane_clicks) {
      const std::vector<DetectedWindow> detected = DetectWindows(*image);
      for (auto& p : plane_px)
        if (const CornerSnap s = SnapCorner(*image, p, {}, &detected); s.ok) p = s.pixel;
    }
    // Top and bottom widths, left and right heights, by both methods on the same clicks.
    const std::array<std::pair<int, int>, 4> edges = {{{0, 1}, {3, 2}, {0, 3}, {1, 2}}};
    std::vector<ExperimentSample> got;
    bool all_ok = true;
    for (int e = 0; e < 4 && all_ok; ++e) {
      const bool width = e < 2;
      const double actual = width ? w.asbuilt_width_m : w.asbuilt_height_m;
      const Measurement plane =
          MeasureOnPlane(db, k, plane_px[edges[e].first], plane_px[edges[e].second], mo);
      const Measurement paper =
          MeasurePaper(db, k, *image, px[edges[e].first], px[edges[e].second], mo);
      all_ok = plane.ok && paper.ok;
      if (!all_ok)
        last_failure = (plane.ok ? "paper method: " + paper.error : "plane method: " + plane.error);
      got.push_back({"plane", w.element, width, plane.distance_m, actual});
      got.push_back({"paper", w.element, width, paper.distance_m, actual});
    }
    if (!all_ok) continue;  // e.g. no window detected in that view: both methods skip it
    r.samples.insert(r.samples.end(), got.begin(), got.end());
    ++r.windows;
  }
  if (r.windows == 0) {
    r.error = seen_whole == 0 ? "no window is seen whole by any keyframe: nothing to measure"
                              : std::to_string(seen_whole) +
                                    " windows are seen whole, but no window could be "
                                    "measured by both methods (last: " +
                                    last_failure + ")";
    return r;
  }
  ComputeExperimentStatistics(r);
  r.ok = true;
  return r;
}

Status WriteFigure6(const ExperimentReport& r, const std::filesystem::path& png) {
  // Measured distance per sample index, one panel per quantity, the actual value as a line.
  const int w = 1000, h = 600, margin = 60;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  double lo = 1e9, hi = -1e9;
  for (const auto& s : r.samples)
    lo = std::min({lo, s.measured_m, s.actual_m}), hi = std::max({hi, s.measured_m, s.actual_m});
  lo -= 0.02, hi += 0.02;
  auto y_of = [&](double v) {
    return static_cast<int>(h - margin - (v - lo) / (hi - lo) * (h - 2 * margin));
  };
  const int n = static_cast<int>(r.samples.size() / 2);
  auto x_of = [&](int i) {
    return margin + static_cast<int>((w - 2 * margin) * (i + 0.5) / std::max(1, n));
  };
  cv::rectangle(img, {margin, margin}, {w - margin, h - margin}, cv::Scalar(0, 0, 0), 1);
  for (double v = std::ceil(lo * 10) / 10; v <= hi; v += 0.1) {
    cv::line(img, {margin - 5, y_of(v)}, {margin, y_of(v)}, cv::Scalar(0, 0, 0));
    cv::putText(img, cv::format("%.1f", v), {5, y_of(v) + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 0, 0));
  }
  int i_plane = 0, i_paper = 0;
  for (const auto& s : r.samples) {
    const bool plane = s.method == "plane";
    const int i = plane ? i_plane++ : i_paper++;
    cv::line(img, {x_of(i) - 6, y_of(s.actual_m)}, {x_of(i) + 6, y_of(s.actual_m)},
             cv::Scalar(0, 0, 0), 1);
    cv::circle(img, {x_of(i), y_of(s.measured_m)}, 3,
               plane ? cv::Scalar(200, 80, 0) : cv::Scalar(0, 0, 220), plane ? cv::FILLED : 1);
  }
  cv::putText(
      img,
      "Figure 6: measured vs actual (m); black = actual, blue = plane method, red = paper method",
      {margin, 30}, cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0));
  cv::putText(img, "measurement (4 per window: top, bottom width; left, right height)",
              {margin, h - 20}, cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0));
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) return Error{png.string() + ": PNG encoding failed"};
  return WriteFileAtomic(png, std::string(bytes.begin(), bytes.end()));
}

}  // namespace plumbline
