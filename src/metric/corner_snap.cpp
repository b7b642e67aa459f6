#include "plumbline/metric/corner_snap.hpp"

#include <cmath>
#include <vector>

#include <opencv2/imgproc.hpp>

namespace plumbline {

CornerSnap SnapCorner(const GrayImage& image, const Eigen::Vector2d& click,
                      const CornerSnapOptions& o, const std::vector<DetectedWindow>* windows) {
  CornerSnap s;
  if (Status valid = o.Check(); !valid) {
    s.error = valid.error().message;
    return s;
  }
  const int r = o.half_window_px;
  if (!click.allFinite() || !image.Contains(click.x(), click.y(), r + 2)) {
    s.error =
        "the click is outside the image or within " + std::to_string(r + 2) + " px of its border";
    return s;
  }
  if (windows) {
    double best = o.max_shift_px;
    for (const DetectedWindow& w : *windows)
      for (const Eigen::Vector2d& c : w.corners)
        if ((c - click).norm() <= best) best = (c - click).norm(), s.pixel = c, s.ok = true;
    if (s.ok) {
      s.shift_px = best;
      s.source = "detected window corner";
      return s;
    }
  }
  s.source = "cornerSubPix";
  const cv::Mat gray(image.height, image.width, CV_32F, const_cast<float*>(image.pixels.data()));
  // The structure tensor over the window: a corner has strong gradients in two directions.
  const int x0 = static_cast<int>(std::lround(click.x())),
            y0 = static_cast<int>(std::lround(click.y()));
  double gxx = 0, gxy = 0, gyy = 0;
  for (int y = y0 - r; y <= y0 + r; ++y)
    for (int x = x0 - r; x <= x0 + r; ++x) {
      const double gx = 0.5 * (image.at(x + 1, y) - image.at(x - 1, y));
      const double gy = 0.5 * (image.at(x, y + 1) - image.at(x, y - 1));
      gxx += gx * gx, gxy += gx * gy, gyy += gy * gy;
    }
  const double n = (2 * r + 1) * (2 * r + 1);
  const double mean = 0.5 * (gxx + gyy), diff = 0.5 * (gxx - gyy);
  const double min_eigen = (mean - std::sqrt(diff * diff + gxy * gxy)) / n;
  if (min_eigen < o.min_corner_strength) {
    s.error = "no corner near the click (an edge or a flat area)";
    return s;
  }
  // A light blur first: on a sharp, area-sampled step cornerSubPix is biased by up to ~0.15 px
  // towards the partly covered pixel; smoothing the step makes its gradient symmetric.
  cv::Mat work = gray;
  if (o.blur_sigma_px > 0) {
    const int pad = r + 4 + static_cast<int>(std::ceil(3 * o.blur_sigma_px));
    const cv::Rect roi = cv::Rect(x0 - pad, y0 - pad, 2 * pad + 1, 2 * pad + 1) &
                         cv::Rect(0, 0, gray.cols, gray.rows);
    work = gray.clone();
    cv::GaussianBlur(gray(roi), work(roi), cv::Size(0, 0), o.blur_sigma_px);
  }
  std::vector<cv::Point2f> corner = {
      cv::Point2f(static_cast<float>(click.x()), static_cast<float>(click.y()))};
  cv::cornerSubPix(work, corner, cv::Size(r, r), cv::Size(-1, -1),
                   cv::TermCriteria(cv::TermCriteria::EPS + cv::TermCriteria::COUNT, 40, 0.01));
  s.pixel = {corner[0].x, corner[0].y};
  s.shift_px = (s.pixel - click).norm();
  if (!s.pixel.allFinite() || s.shift_px > o.max_shift_px) {
    s.error = "the nearest corner is " + std::to_string(s.shift_px) +
              " px from the click (more than " + std::to_string(o.max_shift_px) + ")";
    return s;
  }
  s.ok = true;
  return s;
}

}  // namespace plumbline
