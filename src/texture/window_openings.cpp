#include "window_openings.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include <opencv2/imgproc.hpp>

#include "cad_face_charts.hpp"

namespace plumbline::texture_detail {
namespace {

// The CAD window's section in the host plane frame: its frame outline (its outermost vertices)
// and its glass (the largest outward-facing face group behind them).
struct WindowSection {
  Eigen::AlignedBox2d outline, glass;
  double depth_m = 0;  // the glass behind the host plane
};

constexpr double kFlushM = 0.05;        // the window's outer face within this of the wall plane
constexpr double kOutlineBandM = 0.02;  // vertices this close to the outer face make the outline
constexpr double kGlassMinM = 0.02, kGlassMaxM = 0.6;  // glass this far behind the outer face
constexpr double kMinFrameM = 0.01;  // a "glass" face reaching the outline is a sash, not glass

std::optional<WindowSection> SectionOf(const CadElement& e, const TexturePlane& host,
                                       std::string* why) {
  const Rigid3d plane_from_cad = host.cad_from_plane.inverse();
  std::vector<Eigen::Vector3d> v_in_plane;
  double front_z = 1e300;
  for (const auto& v : e.vertices) {
    v_in_plane.push_back(plane_from_cad * v);
    front_z = std::min(front_z, v_in_plane.back().z());
  }
  if (v_in_plane.empty() || std::abs(front_z) > kFlushM) {
    *why = "no frame face flush with the wall";
    return std::nullopt;
  }
  WindowSection s;
  for (const auto& q : v_in_plane)
    if (q.z() < front_z + kOutlineBandM) s.outline.extend(q.head<2>());
  if (s.outline.isEmpty() || s.outline.volume() < 0.05) {
    *why = "no frame face flush with the wall";
    return std::nullopt;
  }
  // Outward-facing triangles behind the front (plane z points into the wall; the frame bars' backs
  // at the glass's depth face in), by depth in 1 cm bins.
  struct Face {
    std::array<Eigen::Vector3d, 3> p;
    double area, z;
  };
  std::vector<Face> faces;
  std::map<long, double> area_at_depth;
  for (const Eigen::Vector3i& t : e.triangles) {
    const Face f{{v_in_plane[t[0]], v_in_plane[t[1]], v_in_plane[t[2]]}, 0, 0};
    const Eigen::Vector3d cross = (f.p[1] - f.p[0]).cross(f.p[2] - f.p[0]);
    const double area = 0.5 * cross.norm();
    if (!(area > 1e-6) || cross.normalized().z() > -0.99) continue;
    const double z = (f.p[0].z() + f.p[1].z() + f.p[2].z()) / 3;
    if (z - front_z < kGlassMinM || z - front_z > kGlassMaxM) continue;
    faces.push_back({f.p, area, z});
    area_at_depth[std::lround(z * 100)] += area;
  }
  if (faces.empty()) {
    *why = "the CAD has no glass face behind the frame";
    return std::nullopt;
  }
  const long bin =
      std::max_element(area_at_depth.begin(), area_at_depth.end(),
                       [](const auto& x, const auto& y) { return x.second < y.second; })
          ->first;
  double depth_sum = 0, weight = 0;
  for (const Face& f : faces) {
    if (std::abs(f.z * 100 - bin) > 1.0) continue;
    for (const auto& q : f.p) s.glass.extend(q.head<2>());
    depth_sum += f.z * f.area;
    weight += f.area;
  }
  s.depth_m = depth_sum / weight;
  const Eigen::Vector2d lo = s.glass.min() - s.outline.min(), hi = s.outline.max() - s.glass.max();
  if (std::min(lo.minCoeff(), hi.minCoeff()) < kMinFrameM) {
    // duplex.ifc as assimp reads it: each sash is a solid over the glass, as large as the frame.
    *why = "its glass face covers the whole frame (a sash solid over the glass?)";
    return std::nullopt;
  }
  if ((lo + hi).x() > 0.8 * s.outline.sizes().x() || (lo + hi).y() > 0.8 * s.outline.sizes().y()) {
    *why = "its glass is not inside its frame";
    return std::nullopt;
  }
  return s;
}

// Grey-level profile of the texture across one edge of the window: along `axis` (0: x, 1: y),
// texels [k0, k1), each the mean over the band [b0, b1) of texels on the other axis (textured ones
// only); NaN where fewer than half the band is textured.
std::vector<double> Profile(const cv::Mat& grey, const cv::Mat& mask, int axis, int k0, int k1,
                            int b0, int b1) {
  std::vector<double> p;
  for (int k = k0; k < k1; ++k) {
    double sum = 0;
    int n = 0, all = 0;
    for (int b = b0; b < b1; ++b) {
      const int x = axis == 0 ? k : b, y = axis == 0 ? b : k;
      if (x < 0 || y < 0 || x >= grey.cols || y >= grey.rows) continue;
      ++all;
      if (!mask.at<std::uint8_t>(y, x)) continue;
      sum += grey.at<std::uint8_t>(y, x);
      ++n;
    }
    p.push_back(all > 0 && 2 * n >= all ? sum / n : std::nan(""));
  }
  return p;
}

// The frame's outer edge near `design_m` (plane coordinate along `axis`): the texel boundary where
// a frame-wide band inside (towards +axis when inside_sign > 0) is brighter than a band outside by
// the most (the frame, 0.86 albedo on the synthetic sites, against brick or concrete), refined to
// the centroid of the profile's step there. nullopt when the best step is under min_step.
std::optional<double> FindFrameEdge(const cv::Mat& grey, const cv::Mat& mask, int axis,
                                    double design_m, int inside_sign, double band_lo_m,
                                    double band_hi_m, double frame_m, const TextureOptions& options,
                                    double* step) {
  const double t = options.texel_size_m;
  const int w = std::max(1, static_cast<int>(std::lround(frame_m / t)));
  const int search = std::max(2, static_cast<int>(std::ceil(options.window_search_m / t)));
  const int centre = static_cast<int>(std::lround(design_m / t));
  const int k0 = centre - search - w - 2, k1 = centre + search + w + 2;
  const int b0 = static_cast<int>(std::floor(band_lo_m / t)),
            b1 = static_cast<int>(std::ceil(band_hi_m / t));
  const std::vector<double> p = Profile(grey, mask, axis, k0, k1, b0, b1);
  auto at = [&](int k) { return p[k - k0]; };
  auto band_mean = [&](int from, int to) {  // [from, to)
    double s = 0;
    for (int k = from; k < to; ++k) s += at(k);
    return s / (to - from);
  };
  double best = -1e300;
  int best_b = 0;
  for (int b = centre - search; b <= centre + search; ++b) {
    const double inside = inside_sign > 0 ? band_mean(b, b + w) : band_mean(b - w, b);
    const double outside = inside_sign > 0 ? band_mean(b - w, b) : band_mean(b, b + w);
    const double score = inside - outside;
    if (std::isfinite(score) && score > best) best = score, best_b = b;
  }
  *step = best;
  if (!(best >= options.window_min_step)) return std::nullopt;
  // Centroid of the step: differences across texel boundaries k (between texels k - 1 and k).
  double sum = 0, weight = 0;
  for (int k = std::max(best_b - 2, k0 + 1); k <= std::min(best_b + 2, k1 - 1); ++k) {
    const double g = inside_sign * (at(k) - at(k - 1));
    if (std::isfinite(g) && g > 0) sum += k * g, weight += g;
  }
  return (weight > 0 ? sum / weight : best_b) * t;
}

std::string Describe(const CadElement& e) {
  return e.name.empty() ? std::string("(unnamed window)") : e.name;
}

// A chart of the rectangle spanned from `top_left` by width_m along `right` and height_m along
// `down`, facing `outward` (right = outward x down keeps the frame right-handed, as the planes').
TexturePlane Chart(const Eigen::Vector3d& top_left, const Eigen::Vector3d& outward,
                   const Eigen::Vector3d& down, double width_m, double height_m) {
  TexturePlane tp;
  tp.outward_normal = outward;
  tp.cad_from_plane = CadFromPlane(outward.cross(down), down, outward, top_left);
  tp.width_m = width_m;
  tp.height_m = height_m;
  tp.face_area_m2 = width_m * height_m;
  return tp;
}

}  // namespace

std::optional<Eigen::Vector2d> EntryThroughOpening(const TexturePlane::SeenThrough& through,
                                                   const Rigid3d& host_from_cad,
                                                   const Eigen::Vector3d& centre_in_cad,
                                                   const Eigen::Vector3d& p_in_cad,
                                                   double slack_m) {
  const Eigen::Vector3d centre_in_host = host_from_cad * centre_in_cad,
                        p_in_host = host_from_cad * p_in_cad;
  if (centre_in_host.z() >= 0 || p_in_host.z() < -1e-9) return std::nullopt;
  const double s = -centre_in_host.z() / (p_in_host.z() - centre_in_host.z());
  const Eigen::Vector2d entry = (centre_in_host + s * (p_in_host - centre_in_host)).head<2>();
  const Eigen::AlignedBox2d& rect = through.rect;
  if (entry.x() < rect.min().x() - slack_m || entry.x() > rect.max().x() + slack_m ||
      entry.y() < rect.min().y() - slack_m || entry.y() > rect.max().y() + slack_m)
    return std::nullopt;
  return entry;
}

std::vector<WindowOpening> FindWindowOpenings(const CadModel& cad, const TexturePlane& host,
                                              const cv::Mat& bgr, const cv::Mat& mask,
                                              const TextureOptions& options, int* considered,
                                              std::vector<std::string>* messages) {
  std::vector<WindowOpening> out;
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  for (int e : host.elements) {
    const CadElement& element = cad.elements[e];
    if (element.type != "IfcWindow") continue;
    ++*considered;
    std::string why;
    const auto section = SectionOf(element, host, &why);
    if (!section) {
      messages->push_back(Describe(element) + ": " + why);
      continue;
    }
    const Eigen::AlignedBox2d& d = section->outline;
    const Eigen::Vector2d frame_lo = section->glass.min() - d.min(),
                          frame_hi = d.max() - section->glass.max();
    // The middle half of each side: clear of the corners, where the other bars cross.
    const Eigen::Vector2d q = 0.25 * d.sizes();
    double steps[4];
    const auto left = FindFrameEdge(grey, mask, 0, d.min().x(), +1, d.min().y() + q.y(),
                                    d.max().y() - q.y(), frame_lo.x(), options, &steps[0]);
    const auto right = FindFrameEdge(grey, mask, 0, d.max().x(), -1, d.min().y() + q.y(),
                                     d.max().y() - q.y(), frame_hi.x(), options, &steps[1]);
    const auto top = FindFrameEdge(grey, mask, 1, d.min().y(), +1, d.min().x() + q.x(),
                                   d.max().x() - q.x(), frame_lo.y(), options, &steps[2]);
    const auto bottom = FindFrameEdge(grey, mask, 1, d.max().y(), -1, d.min().x() + q.x(),
                                      d.max().x() - q.x(), frame_hi.y(), options, &steps[3]);
    if (!left || !right || !top || !bottom) {
      std::string text =
          Describe(element) +
          ": frame not found in the wall's texture (grey step left, right, top, bottom:";
      for (double step : steps) {
        char value[32];
        std::snprintf(value, sizeof value, " %.0f", step);
        text += std::isfinite(step) && step > -1e6 ? value : " none (untextured)";
      }
      char need[48];
      std::snprintf(need, sizeof need, "; need %.0f)", options.window_min_step);
      messages->push_back(text + need);
      continue;
    }
    WindowOpening o;
    o.element = e;
    o.outline = Eigen::AlignedBox2d(Eigen::Vector2d(*left, *top), Eigen::Vector2d(*right, *bottom));
    o.hole = Eigen::AlignedBox2d(o.outline.min() + frame_lo, o.outline.max() - frame_hi);
    o.depth_m = section->depth_m;
    if (o.hole.isEmpty() || o.hole.sizes().minCoeff() < 0.5 * section->glass.sizes().minCoeff() ||
        o.hole.min().minCoeff() < 0 || o.hole.max().x() > host.width_m ||
        o.hole.max().y() > host.height_m) {
      messages->push_back(Describe(element) +
                          ": the frame found in the texture leaves no plausible opening");
      continue;
    }
    out.push_back(o);
  }
  return out;
}

std::vector<TexturePlane> OpeningCharts(const SpatialDatabase& db, const TexturePlane& host,
                                        const WindowOpening& o, int n,
                                        int frustum_samples_per_side) {
  const Eigen::Matrix3d R = host.cad_from_plane.R();
  const Eigen::Vector3d hr = R.col(0), hd = R.col(1), hz = R.col(2), out = host.outward_normal;
  auto at = [&](double x, double y, double z) {
    return host.cad_from_plane * Eigen::Vector3d(x, y, z);
  };
  const double x0 = o.hole.min().x(), x1 = o.hole.max().x(), y0 = o.hole.min().y(),
               y1 = o.hole.max().y();
  const double w = x1 - x0, h = y1 - y0, g = o.depth_m;
  struct Part {
    const char* name;
    TexturePlane chart;
  };
  // Each reveal faces into the opening; the horizontal ones have their rows going into the wall.
  const Part parts[] = {
      {"glass", Chart(at(x0, y0, g), out, hd, w, h)},  {"left", Chart(at(x0, y0, 0), hr, hd, g, h)},
      {"right", Chart(at(x1, y0, g), -hr, hd, g, h)},  {"top", Chart(at(x0, y0, 0), hd, hz, w, g)},
      {"bottom", Chart(at(x1, y1, 0), -hd, hz, w, g)},
  };
  std::vector<TexturePlane> charts;
  for (const Part& part : parts) {
    TexturePlane tp = part.chart;
    tp.elements = {o.element};
    tp.through = TexturePlane::SeenThrough{host.cad_from_plane, o.hole};
    tp.name = "window_" + std::to_string(n) + "_" + part.name;
    tp.keyframes = FrustumKeyframes(db, tp, frustum_samples_per_side);
    // Only views on the wall's outer side look into the opening.
    std::erase_if(tp.keyframes, [&](int k) {
      return out.dot(db.Geometry(k).centre - host.cad_from_plane.translation) <= 0;
    });
    // Kept without keyframes too (untextured): a missing reveal would leave the box open.
    charts.push_back(std::move(tp));
  }
  return charts;
}

}  // namespace plumbline::texture_detail
