// Window detection (paper section 5.5). The paper binarises the keyframe, finds Suzuki contours
// and keeps the Douglas-Peucker quadrilaterals that are large enough. A single global threshold is
// fragile on brick: the light mortar joints touch the frame and merge with it, and the best level
// changes with lighting. So the image is binarised at a ladder of levels (a cheap MSER), and at
// each level the outer contour of every bright component is a candidate. A window frame is a bright
// ring: its outer contour is a convex, near-rectangular quadrilateral with one large hole (the dark
// recessed glass) that holds nothing bright. Candidates found at several levels are merged, the
// corners refined by fitting lines to the contour near each corner, and nested quads dropped in
// favour of the outer one (the frame's outer corners are what we want).
#include "plumbline/metric/window_detector.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>
#include <optional>

#include "plumbline/util/result.hpp"

namespace plumbline {
namespace {

using Quad = std::array<cv::Point2d, 4>;

struct Candidate {
  Quad corners;  // TL, TR, BR, BL
  double area = 0;
  double size = 0;  // sqrt(area)
};

cv::Mat ToMat8(const GrayImage& image) {
  cv::Mat m(image.height, image.width, CV_8UC1);
  for (int y = 0; y < image.height; ++y) {
    auto* row = m.ptr<unsigned char>(y);
    for (int x = 0; x < image.width; ++x) {
      row[x] = cv::saturate_cast<unsigned char>(image.at(x, y));
    }
  }
  return m;
}

double Cross(const cv::Point2d& a, const cv::Point2d& b) { return a.x * b.y - a.y * b.x; }

double QuadArea(const Quad& q) {
  double a = 0;
  for (int i = 0; i < 4; ++i) a += Cross(q[i], q[(i + 1) % 4]);
  return std::abs(a) / 2;
}

// Orders four corners clockwise on screen (y down), starting with the one nearest the top-left.
Quad OrderCorners(Quad q) {
  cv::Point2d c(0, 0);
  for (const auto& p : q) c += p * 0.25;
  std::sort(q.begin(), q.end(), [&](const cv::Point2d& a, const cv::Point2d& b) {
    return std::atan2(a.y - c.y, a.x - c.x) < std::atan2(b.y - c.y, b.x - c.x);
  });
  int first = 0;
  for (int i = 1; i < 4; ++i) {
    if (q[i].x + q[i].y < q[first].x + q[first].y) first = i;
  }
  std::rotate(q.begin(), q.begin() + first, q.end());
  return q;
}

// Largest deviation from 90 degrees of the quad's interior angles, degrees.
double MaxAngleDeviationDeg(const Quad& q) {
  double worst = 0;
  for (int i = 0; i < 4; ++i) {
    const cv::Point2d a = q[(i + 3) % 4] - q[i], b = q[(i + 1) % 4] - q[i];
    const double cosang = a.dot(b) / (std::hypot(a.x, a.y) * std::hypot(b.x, b.y) + 1e-12);
    worst = std::max(worst, std::abs(std::acos(std::clamp(cosang, -1.0, 1.0)) * 180 / CV_PI - 90));
  }
  return worst;
}

// Least-squares line (point, unit direction) through contour points.
std::optional<std::pair<cv::Point2d, cv::Point2d>> FitLine(const std::vector<cv::Point2f>& pts) {
  if (pts.size() < 2) return std::nullopt;
  cv::Vec4f l;
  cv::fitLine(pts, l, cv::DIST_HUBER, 0, 0.01, 0.01);
  return std::make_pair(cv::Point2d(l[2], l[3]), cv::Point2d(l[0], l[1]));
}

std::optional<cv::Point2d> Intersect(const std::pair<cv::Point2d, cv::Point2d>& l1,
                                     const std::pair<cv::Point2d, cv::Point2d>& l2) {
  const double den = Cross(l1.second, l2.second);
  if (std::abs(den) < 1e-6) return std::nullopt;
  const double t = Cross(l2.first - l1.first, l2.second) / den;
  return l1.first + l1.second * t;
}

// Refines the Douglas-Peucker vertices: each corner becomes the intersection of two lines fitted to
// the contour points of its two sides near it (the near-corner part keeps the lens's barrel bend
// out of the fit). The contour runs through the centres of the outermost bright pixels; the edge
// lies half a pixel further out, so each line is moved out by that much.
Quad RefineCorners(const std::vector<cv::Point>& contour, const std::array<int, 4>& idx,
                   const Quad& rough, double near_fraction) {
  const int n = static_cast<int>(contour.size());
  cv::Point2d centre(0, 0);
  for (const auto& p : rough) centre += p * 0.25;
  // Side s runs from vertex idx[s] to idx[s+1] along the contour.
  std::array<std::pair<cv::Point2d, cv::Point2d>, 4> near_start, near_end;
  for (int s = 0; s < 4; ++s) {
    const int a = idx[s], b = idx[(s + 1) % 4];
    const int len = ((b - a) % n + n) % n;
    if (len < 8) return rough;
    const int skip = std::max(1, static_cast<int>(0.04 * len));
    const int take = std::max(4, static_cast<int>(near_fraction * len));
    auto collect = [&](int from, int to) {
      std::vector<cv::Point2f> pts;
      for (int k = from; k < to; ++k) {
        const cv::Point& p = contour[(a + k) % n];
        pts.emplace_back(static_cast<float>(p.x), static_cast<float>(p.y));
      }
      return pts;
    };
    auto l0 = FitLine(collect(skip, std::min(len - skip, skip + take)));
    auto l1 = FitLine(collect(std::max(skip, len - skip - take), len - skip));
    if (!l0 || !l1) return rough;
    for (auto* l : {&*l0, &*l1}) {
      cv::Point2d normal(-l->second.y, l->second.x);
      if (normal.dot(l->first - centre) < 0) normal = -normal;
      l->first += normal * 0.5;
    }
    near_start[s] = *l0;
    near_end[s] = *l1;
  }
  Quad out = rough;
  for (int v = 0; v < 4; ++v) {
    // Vertex idx[v] is the end of side v-1 and the start of side v.
    const auto p = Intersect(near_end[(v + 3) % 4], near_start[v]);
    if (!p) return rough;
    const cv::Point2d d = *p - rough[v];
    if (std::hypot(d.x, d.y) > 4.0 + 0.02 * std::sqrt(QuadArea(rough))) return rough;
    out[v] = *p;
  }
  return out;
}

// A frame is a ring: the largest hole of contour i must cover most of it (`area`), be about convex
// and hold nothing bright and large.
bool IsFrameRing(const std::vector<std::vector<cv::Point>>& contours,
                 const std::vector<cv::Vec4i>& hierarchy, int i, double area,
                 const WindowDetectorOptions& options) {
  int best_hole = -1;
  double hole_area = 0;
  for (int h = hierarchy[i][2]; h >= 0; h = hierarchy[h][0]) {
    const double a = std::abs(cv::contourArea(contours[h]));
    if (a > hole_area) hole_area = a, best_hole = h;
  }
  if (best_hole < 0) return false;
  const double hole_fraction = hole_area / area;
  if (hole_fraction < options.min_hole_fraction || hole_fraction > options.max_hole_fraction) {
    return false;
  }
  bool hole_has_island = false;
  for (int k = hierarchy[best_hole][2]; k >= 0; k = hierarchy[k][0]) {
    if (std::abs(cv::contourArea(contours[k])) > options.max_island_fraction * hole_area) {
      hole_has_island = true;
    }
  }
  if (hole_has_island) return false;
  std::vector<cv::Point> hole_hull;
  cv::convexHull(contours[best_hole], hole_hull);
  return !(hole_area / std::max(1.0, cv::contourArea(hole_hull)) < options.min_convexity);
}

// The frame of an outline: its four corners (Douglas-Peucker, then refined on the sides when
// asked), ordered; nullopt unless it is a convex quadrilateral with about right angles and an
// aspect a frame can have.
std::optional<Candidate> FrameCandidate(const std::vector<cv::Point>& c,
                                        const WindowDetectorOptions& options) {
  std::vector<cv::Point> approx;
  cv::approxPolyDP(c, approx, options.approx_epsilon_fraction * cv::arcLength(c, true), true);
  if (approx.size() != 4 || !cv::isContourConvex(approx)) return std::nullopt;
  Quad rough;
  for (int k = 0; k < 4; ++k) rough[k] = cv::Point2d(approx[k].x, approx[k].y);
  if (MaxAngleDeviationDeg(rough) > options.max_corner_angle_deviation_deg) return std::nullopt;

  // Vertex indices into the contour (approxPolyDP returns contour points in contour order).
  std::array<int, 4> idx{};
  for (int k = 0; k < 4; ++k) {
    idx[k] = static_cast<int>(std::find(c.begin(), c.end(), approx[k]) - c.begin());
  }
  Quad corners =
      options.refine_corners ? RefineCorners(c, idx, rough, options.refine_side_fraction) : rough;
  corners = OrderCorners(corners);
  const double qa = QuadArea(corners);
  if (qa <= 0) return std::nullopt;
  // Frames are about square; long thin quads are slab edges or column faces.
  const double w = std::hypot(corners[1].x - corners[0].x, corners[1].y - corners[0].y) +
                   std::hypot(corners[2].x - corners[3].x, corners[2].y - corners[3].y);
  const double hgt = std::hypot(corners[3].x - corners[0].x, corners[3].y - corners[0].y) +
                     std::hypot(corners[2].x - corners[1].x, corners[2].y - corners[1].y);
  if (std::max(w, hgt) > options.max_aspect_ratio * std::min(w, hgt)) return std::nullopt;
  return Candidate{corners, qa, std::sqrt(qa)};
}

// The frame candidates among the bright components of one binarisation.
void CandidatesAtLevel(const cv::Mat& gray, int level, const WindowDetectorOptions& options,
                       std::vector<Candidate>& out) {
  cv::Mat binary;
  cv::threshold(gray, binary, level, 255, cv::THRESH_BINARY);
  std::vector<std::vector<cv::Point>> contours;
  std::vector<cv::Vec4i> hierarchy;  // next, previous, first child, parent
  cv::findContours(binary, contours, hierarchy, cv::RETR_TREE, cv::CHAIN_APPROX_NONE);
  const double image_area = static_cast<double>(gray.cols) * gray.rows;
  const double min_area = options.min_area_fraction * image_area;
  const double max_area = options.max_area_fraction * image_area;
  const int border = options.border_margin_px;

  auto depth = [&](int i) {
    int d = 0;
    for (int p = hierarchy[i][3]; p >= 0; p = hierarchy[p][3]) ++d;
    return d;
  };

  for (int i = 0; i < static_cast<int>(contours.size()); ++i) {
    if (depth(i) % 2 != 0) continue;  // a hole, not the outline of a bright component
    const auto& c = contours[i];
    if (c.size() < 16) continue;
    const double area = std::abs(cv::contourArea(c));
    if (area < min_area || area > max_area) continue;
    const cv::Rect box = cv::boundingRect(c);
    if (box.x <= border || box.y <= border || box.x + box.width >= gray.cols - border ||
        box.y + box.height >= gray.rows - border) {
      continue;  // cut by the image border: its corners are not the window's
    }
    std::vector<cv::Point> hull;
    cv::convexHull(c, hull);
    const double hull_area = cv::contourArea(hull);
    if (hull_area <= 0 || area / hull_area < options.min_convexity) continue;

    if (!IsFrameRing(contours, hierarchy, i, area, options)) continue;
    if (const std::optional<Candidate> frame = FrameCandidate(c, options)) out.push_back(*frame);
  }
}

bool SameQuad(const Candidate& a, const Candidate& b, double tol_fraction) {
  const double tol = std::max(2.0, tol_fraction * std::min(a.size, b.size));
  for (int k = 0; k < 4; ++k) {
    const cv::Point2d d = a.corners[k] - b.corners[k];
    if (std::hypot(d.x, d.y) > tol) return false;
  }
  return true;
}

bool Inside(const Quad& q, const cv::Point2d& p) {
  // q is clockwise on screen (y down): p is inside when it is right of every edge.
  for (int k = 0; k < 4; ++k) {
    if (Cross(q[(k + 1) % 4] - q[k], p - q[k]) < 0) return false;
  }
  return true;
}

}  // namespace

std::vector<DetectedWindow> DetectWindows(const GrayImage& image,
                                          const WindowDetectorOptions& options) {
  const Status valid = options.Check();  // no message channel: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  PLUMBLINE_CHECK(image.width > 0 && image.height > 0 &&
                      image.pixels.size() == static_cast<size_t>(image.width) * image.height,
                  "DetectWindows: image is empty or its pixel count does not match its size");
  PLUMBLINE_CHECK(options.threshold_step > 0 && options.threshold_min <= options.threshold_max,
                  "DetectWindows: bad threshold ladder");
  cv::Mat gray = ToMat8(image);
  if (options.blur_sigma_px > 0) {
    cv::GaussianBlur(gray, gray, cv::Size(0, 0), options.blur_sigma_px);
  }

  std::vector<Candidate> all;
  for (int level = options.threshold_min; level <= options.threshold_max;
       level += options.threshold_step) {
    CandidatesAtLevel(gray, level, options, all);
  }

  // Merge the same quad found at several levels: corner-wise median of the cluster.
  std::vector<Candidate> merged;
  std::vector<bool> used(all.size(), false);
  for (size_t i = 0; i < all.size(); ++i) {
    if (used[i]) continue;
    std::vector<size_t> members{i};
    used[i] = true;
    for (size_t j = i + 1; j < all.size(); ++j) {
      if (!used[j] && SameQuad(all[i], all[j], options.merge_tolerance_fraction)) {
        members.push_back(j);
        used[j] = true;
      }
    }
    if (static_cast<int>(members.size()) < options.min_levels) continue;
    Candidate m = all[i];
    for (int k = 0; k < 4; ++k) {
      std::vector<double> xs, ys;
      for (size_t j : members) xs.push_back(all[j].corners[k].x), ys.push_back(all[j].corners[k].y);
      std::nth_element(xs.begin(), xs.begin() + xs.size() / 2, xs.end());
      std::nth_element(ys.begin(), ys.begin() + ys.size() / 2, ys.end());
      m.corners[k] = cv::Point2d(xs[xs.size() / 2], ys[ys.size() / 2]);
    }
    m.area = QuadArea(m.corners);
    m.size = std::sqrt(m.area);
    merged.push_back(m);
  }

  // Nested quads: keep the outer one (a frame's outline, not something inside the glass).
  std::sort(merged.begin(), merged.end(),
            [](const Candidate& a, const Candidate& b) { return a.area > b.area; });
  std::vector<DetectedWindow> out;
  std::vector<Quad> kept;
  for (const auto& m : merged) {
    cv::Point2d centre(0, 0);
    for (const auto& p : m.corners) centre += p * 0.25;
    bool nested = false;
    for (const auto& k : kept) nested = nested || Inside(k, centre);
    if (nested) continue;
    kept.push_back(m.corners);
    DetectedWindow w;
    for (int k = 0; k < 4; ++k) w.corners[k] = Eigen::Vector2d(m.corners[k].x, m.corners[k].y);
    w.area_px = m.area;
    w.width_px = ((w.corners[1] - w.corners[0]).norm() + (w.corners[2] - w.corners[3]).norm()) / 2;
    w.height_px = ((w.corners[3] - w.corners[0]).norm() + (w.corners[2] - w.corners[1]).norm()) / 2;
    out.push_back(w);
  }
  return out;
}

}  // namespace plumbline
