#include "plumbline/synth/map_simulator.hpp"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include <opencv2/imgproc.hpp>

namespace plumbline {

namespace {

// 1. Corners, as a SLAM front end would detect them.
std::vector<cv::Point2f> DetectCorners(const RenderedView& view, int max_corners) {
  cv::Mat bgr(view.height, view.width, CV_8UC3, const_cast<std::uint8_t*>(view.bgr.data()));
  cv::Mat grey;
  cv::cvtColor(bgr, grey, cv::COLOR_BGR2GRAY);
  std::vector<cv::Point2f> corners;
  cv::goodFeaturesToTrack(grey, corners, max_corners, 0.005, 6, cv::noArray(), 3);
  if (!corners.empty())
    cv::cornerSubPix(grey, corners, cv::Size(3, 3), cv::Size(-1, -1),
                     cv::TermCriteria(cv::TermCriteria::EPS | cv::TermCriteria::COUNT, 30, 0.01));
  return corners;
}

struct Detection {
  Eigen::Vector2d pixel;
  RayHit hit;
  double depth;
  bool used = false;
};

// 2. Back-project each with the true depth (the surface the ray through it hits).
std::vector<Detection> BackProjectCorners(const std::vector<cv::Point2f>& corners,
                                          const RayCaster& scene, const Camera& camera,
                                          const Rigid3d& cam_from_cad) {
  std::vector<Detection> detections;
  for (const cv::Point2f& c : corners) {
    const Eigen::Vector2d px(c.x, c.y);
    if (!camera.IsInside(px)) continue;
    const auto hit = CastPixel(scene, camera, cam_from_cad, px);
    if (!hit) continue;  // sky
    detections.push_back({px, *hit, (cam_from_cad * hit->point).z()});
  }
  return detections;
}

struct Candidate {
  double dist;
  int point, detection;
};

// Pairs of an existing point and a detection: the true point must project near the detection and
// be the same surface point the detection's ray hit (which also makes it visible). Sorted by
// distance in pixels, ties by point then detection. `TruePoints` is MapSimulator's private list
// (anything with p_in_cad per entry).
template <class TruePoints>
std::vector<Candidate> AssociationCandidates(const TruePoints& points,
                                             const std::vector<Detection>& detections,
                                             const Camera& camera, const Rigid3d& cam_from_cad,
                                             double association_radius_px) {
  const double cell = std::max(1.0, association_radius_px);
  auto key = [cell](const Eigen::Vector2d& p) {
    return (static_cast<std::int64_t>(std::floor(p.x() / cell)) << 32) ^
           static_cast<std::int64_t>(std::floor(p.y() / cell) + 1e6);
  };
  std::unordered_multimap<std::int64_t, int> grid;
  for (int i = 0; i < static_cast<int>(detections.size()); ++i)
    grid.emplace(key(detections[i].pixel), i);
  std::vector<Candidate> candidates;
  for (int j = 0; j < static_cast<int>(points.size()); ++j) {
    const Eigen::Vector3d p_in_cam = cam_from_cad * points[j].p_in_cad;
    const auto px = camera.Project(p_in_cam);
    if (!px || !camera.IsInside(*px)) continue;
    const double tol_3d = std::max(0.01, 0.002 * p_in_cam.z());
    for (int dx = -1; dx <= 1; ++dx)
      for (int dy = -1; dy <= 1; ++dy) {
        const auto range = grid.equal_range(key(*px + cell * Eigen::Vector2d(dx, dy)));
        for (auto it = range.first; it != range.second; ++it) {
          const Detection& d = detections[it->second];
          const double dist = (d.pixel - *px).norm();
          if (dist > association_radius_px) continue;
          if ((d.hit.point - points[j].p_in_cad).norm() > tol_3d) continue;
          candidates.push_back({dist, j, it->second});
        }
      }
  }
  std::sort(candidates.begin(), candidates.end(), [](const Candidate& a, const Candidate& b) {
    return a.dist < b.dist ||
           (a.dist == b.dist &&
            (a.point < b.point || (a.point == b.point && a.detection < b.detection)));
  });
  return candidates;
}

}  // namespace

MapSimulator::MapSimulator(const SiteConfig& config, const RayCaster& scene, const Camera& camera)
    : config_(config), scene_(scene), camera_(camera) {}

void MapSimulator::AddKeyframe(const std::string& image_name, double timestamp,
                               const Rigid3d& cam_from_cad, const RenderedView& view) {
  const std::int64_t kf_id = static_cast<std::int64_t>(keyframes_.size());
  Keyframe kf;
  kf.id = kf_id;
  kf.image = image_name;
  kf.timestamp = timestamp;
  kf.camera_id = camera_.id;
  keyframes_.push_back(kf);
  cam_from_cad_.push_back(cam_from_cad);

  const std::vector<cv::Point2f> corners = DetectCorners(view, config_.corners_per_keyframe);
  std::vector<Detection> detections = BackProjectCorners(corners, scene_, camera_, cam_from_cad);

  // 3. Associate with existing points, nearest candidates first, each point and detection once.
  const std::vector<Candidate> candidates = AssociationCandidates(
      points_, detections, camera_, cam_from_cad, config_.association_radius_px);
  std::vector<char> point_seen(points_.size(), 0);
  for (const Candidate& c : candidates) {
    if (point_seen[c.point] || detections[c.detection].used) continue;
    point_seen[c.point] = 1;
    detections[c.detection].used = true;
    points_[c.point].observations.push_back({kf_id, detections[c.detection].pixel});
  }

  // 4. The rest start new points, first observed (referenced) by this keyframe.
  for (const Detection& d : detections) {
    if (d.used) continue;
    TruePoint p;
    p.p_in_cad = d.hit.point;
    p.element = d.hit.element;
    p.reference_keyframe = kf_id;
    p.reference_depth = d.depth;
    p.observations.push_back({kf_id, d.pixel});
    const int u = std::clamp(static_cast<int>(std::lround(d.pixel.x())), 0, view.width - 1);
    const int v = std::clamp(static_cast<int>(std::lround(d.pixel.y())), 0, view.height - 1);
    const std::uint8_t* bgr_px = &view.bgr[(static_cast<size_t>(v) * view.width + u) * 3];
    p.color << bgr_px[2], bgr_px[1], bgr_px[0];
    points_.push_back(std::move(p));
  }
}

SimulatedMap MapSimulator::Finish(std::mt19937_64& rng) {
  SimulatedMap out;
  if (keyframes_.empty()) return out;
  std::normal_distribution<double> gauss(0.0, 1.0);
  // Map frame = keyframe 0's camera frame scaled by map_scale: x_map = s * (cam0_from_cad * x).
  const Rigid3d& cam0_from_cad = cam_from_cad_[0];
  const Sim3d map_from_cad(config_.map_scale, cam0_from_cad.rotation,
                           config_.map_scale * cam0_from_cad.translation);
  out.cad_from_map = map_from_cad.inverse();
  out.true_cam_from_cad = cam_from_cad_;
  out.map.cameras.push_back(camera_);
  for (size_t k = 0; k < keyframes_.size(); ++k) {
    Rigid3d noisy = cam_from_cad_[k];
    if (k > 0) {  // keyframe 0 defines the map frame and stays exact
      const Eigen::Vector3d axis(gauss(rng), gauss(rng), gauss(rng));
      const double angle = config_.pose_noise_deg * M_PI / 180 * gauss(rng);
      const Eigen::Quaterniond dq(Eigen::AngleAxisd(angle, axis.normalized()));
      const Eigen::Vector3d centre =
          noisy.Center() +
          config_.pose_noise_m * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
      const Eigen::Quaterniond q = dq * noisy.rotation;
      noisy = Rigid3d(q, -(q * centre));
    }
    Keyframe kf = keyframes_[k];
    kf.cam_from_world = TransformPose(noisy, map_from_cad);
    out.map.keyframes.push_back(kf);
  }
  out.map.points.reserve(points_.size());
  for (size_t i = 0; i < points_.size(); ++i) {
    const TruePoint& t = points_[i];
    const double sigma = config_.map_noise * t.reference_depth;
    const Eigen::Vector3d noisy =
        t.p_in_cad + sigma * Eigen::Vector3d(gauss(rng), gauss(rng), gauss(rng));
    MapPoint p;
    p.id = static_cast<std::int64_t>(i);
    p.position = map_from_cad * noisy;
    p.reference_keyframe = t.reference_keyframe;
    p.observations = t.observations;
    p.color = t.color;
    out.map.points.push_back(std::move(p));
    out.points_in_cad.push_back(t.p_in_cad);
    out.reference_depth_m.push_back(t.reference_depth);
  }
  return out;
}

}  // namespace plumbline
