#include "plumbline/metric/window_state.hpp"

#include <algorithm>
#include <cmath>
#include <map>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "plumbline/spatial/query.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

Status WindowStateOptions::Check() const {
  namespace rule = option_rules;
  return rule::FirstError({
      rule::InOpenRange("inside_shrink", inside_shrink, 0, 0.9),
      rule::InOpenRange("ring_inner", ring_inner, 1, 3),
      rule::InOpenRange("ring_outer", ring_outer, ring_inner, 4),
      rule::Positive("glass_texture_ratio", glass_texture_ratio),
      rule::InOpenRange("bar_band_inner", bar_band_inner, 0, bar_band_outer),
      rule::InOpenRange("bar_band_outer", bar_band_outer, bar_band_inner, 3),
      rule::InRange("bar_min_level", bar_min_level, 0, 255),
      rule::Fraction("bar_max_spread", bar_max_spread),
      rule::Fraction("min_bar_share", min_bar_share),
  });
}

namespace {

// The quad scaled about its centre.
std::vector<cv::Point> Scaled(const std::array<Eigen::Vector2d, 4>& quad, double factor) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& p : quad) centre += p / 4;
  std::vector<cv::Point> out;
  for (const auto& p : quad) {
    const Eigen::Vector2d q = centre + factor * (p - centre);
    out.emplace_back(static_cast<int>(std::lround(q.x())), static_cast<int>(std::lround(q.y())));
  }
  return out;
}

// Mean gradient magnitude of `magnitude` where `mask` is set; -1 when the mask is empty.
double MeanWhere(const cv::Mat& magnitude, const cv::Mat& mask) {
  if (cv::countNonZero(mask) == 0) return -1;
  return cv::mean(magnitude, mask)[0];
}

// Inside over wall texture of the framed window in `image_path`; -1 when unreadable or cut off.
double TextureRatio(const std::string& image_path, const std::array<Eigen::Vector2d, 4>& corners,
                    const WindowStateOptions& o) {
  const cv::Mat grey = cv::imread(image_path, cv::IMREAD_GRAYSCALE);
  if (grey.empty()) return -1;
  cv::Mat gx, gy, magnitude;
  cv::Sobel(grey, gx, CV_32F, 1, 0);
  cv::Sobel(grey, gy, CV_32F, 0, 1);
  cv::magnitude(gx, gy, magnitude);
  cv::Mat inside(grey.size(), CV_8U, cv::Scalar(0)), ring(grey.size(), CV_8U, cv::Scalar(0));
  cv::fillConvexPoly(inside, Scaled(corners, 1 - o.inside_shrink), cv::Scalar(255));
  cv::fillConvexPoly(ring, Scaled(corners, o.ring_outer), cv::Scalar(255));
  cv::fillConvexPoly(ring, Scaled(corners, o.ring_inner), cv::Scalar(0));
  const double in = MeanWhere(magnitude, inside), wall = MeanWhere(magnitude, ring);
  if (in < 0 || wall <= 0) return -1;
  return in / wall;
}

// Frame bars where no frame was detected: in the best view that shows the window whole, the band
// about its design outline where the as-built frame lies (0.92-1.2 times the outline about its
// centre) is searched for the frame's colour — light and neutral, where brick is red, the sky
// blue and the storey behind an empty opening in shadow. The share of such pixels in the band.
double FrameBarShare(const SpatialDatabase& db, const std::string& element,
                     const WindowStateOptions& o, std::int64_t* keyframe, std::string* image) {
  const auto e = db.cad().FindElement(element);
  if (!e) return -1;
  const ElementFace face = OutwardFace(db, static_cast<int>(*e));
  QueryOptions qo;
  qo.top_k = 8;
  for (const RankedView& view : RankViews(db, face, qo)) {
    if (!view.whole) continue;
    std::size_t k = 0;
    while (k < db.project().map.keyframes.size() &&
           db.project().map.keyframes[k].id != view.keyframe)
      ++k;
    if (k == db.project().map.keyframes.size()) continue;
    const auto& g = db.Geometry(k);
    const Camera& camera = db.CameraOf(k);
    std::array<Eigen::Vector2d, 4> outline;
    bool inside = true;
    for (int i = 0; i < 4; ++i) {
      const auto px = camera.Project(g.R * face.corners[i] + g.t);
      if (!px)
        inside = false;
      else
        outline[i] = *px;
    }
    if (!inside) continue;
    const cv::Mat bgr = cv::imread(db.ImagePath(k).string(), cv::IMREAD_COLOR);
    if (bgr.empty()) return -1;
    cv::Mat band(bgr.size(), CV_8U, cv::Scalar(0));
    cv::fillConvexPoly(band, Scaled(outline, o.bar_band_outer), cv::Scalar(255));
    cv::fillConvexPoly(band, Scaled(outline, o.bar_band_inner), cv::Scalar(0));
    int in_band = 0, bars = 0;
    for (int y = 0; y < bgr.rows; ++y)
      for (int x = 0; x < bgr.cols; ++x) {
        if (!band.at<std::uint8_t>(y, x)) continue;
        ++in_band;
        const cv::Vec3b c = bgr.at<cv::Vec3b>(y, x);
        const int lo = std::min({c[0], c[1], c[2]}), hi = std::max({c[0], c[1], c[2]});
        bars += lo >= o.bar_min_level && hi - lo <= o.bar_max_spread * hi;
      }
    *keyframe = view.keyframe;
    *image = db.ImagePath(k).string();
    return in_band ? static_cast<double>(bars) / in_band : -1;
  }
  return -1;
}

}  // namespace

InspectionReport InspectForStates(const SpatialDatabase& db, const InspectOptions& options) {
  InspectionReport strict = InspectWindows(db, options);
  if (!strict.ok) return strict;
  InspectOptions relaxed = options;
  relaxed.detector.max_island_fraction = 0.9;
  const InspectionReport empty_frames = InspectWindows(db, relaxed);
  for (std::size_t i = 0; empty_frames.ok && i < strict.windows.size(); ++i)
    if (!strict.windows[i].measured && empty_frames.windows[i].measured)
      strict.windows[i] = empty_frames.windows[i];
  return strict;
}

std::vector<WindowState> ClassifyWindowStates(const SpatialDatabase& db,
                                              const InspectionReport& inspection,
                                              const WindowStateOptions& o) {
  const Status valid = o.Check();
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  std::map<std::int64_t, std::size_t> index_of;
  const auto& keyframes = db.project().map.keyframes;
  for (std::size_t i = 0; i < keyframes.size(); ++i) index_of[keyframes[i].id] = i;
  std::vector<WindowState> out;
  for (const WindowInspection& w : inspection.windows) {
    WindowState s;
    s.element = w.element;
    s.guid = w.guid;
    s.views_whole = w.views_whole;
    s.keyframe = w.keyframe;
    s.image = w.image;
    if (!w.measured) {
      // Seen whole in this many views and no frame detected in any: an opening, unless the frame's
      // bars are there in colour (the detector's ring is broken where an empty frame shows the
      // sky through the far wall's openings).
      s.state = w.views_whole == 0 ? "not seen" : "opening";
      s.confidence = w.views_whole == 0 ? 1.0 : 1.0 - std::pow(0.5, w.views_whole);
      if (w.views_whole > 0) {
        s.bar_share = FrameBarShare(db, w.element, o, &s.keyframe, &s.image);
        if (s.bar_share >= o.min_bar_share) {
          s.state = "frame";
          s.confidence = std::min(1.0, s.bar_share / o.min_bar_share - 1);
        }
      }
      out.push_back(std::move(s));
      continue;
    }
    s.measured = true;
    s.width_m = w.measured_width_m;
    s.height_m = w.measured_height_m;
    const auto k = index_of.find(w.keyframe);
    const double ratio =
        k == index_of.end() ? -1 : TextureRatio(db.ImagePath(k->second).string(), w.corners_px, o);
    s.texture_ratio = ratio;
    if (ratio < 0) {
      s.state = "frame";
      s.confidence = 0;
    } else {
      s.state = ratio < o.glass_texture_ratio ? "glazed" : "frame";
      // A factor of 2 from the threshold either way is full confidence.
      s.confidence =
          std::min(1.0, std::abs(std::log(ratio / o.glass_texture_ratio)) / std::log(2.0));
    }
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace plumbline
