#include "plumbline/slam/slam_map.hpp"

#include <algorithm>
#include <cmath>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "io_common.hpp"

namespace plumbline {

// Linear scans: maps hold thousands of keyframes at most, and the vectors are not required to be
// sorted by id, so an index would have to be rebuilt whenever a caller edits the map.
const Camera* SlamMap::FindCamera(int id) const {
  for (const Camera& c : cameras)
    if (c.id == id) return &c;
  return nullptr;
}

const Keyframe* SlamMap::FindKeyframe(std::int64_t id) const {
  for (const Keyframe& k : keyframes)
    if (k.id == id) return &k;
  return nullptr;
}

double SlamMap::MeanTrackLength() const {
  if (points.empty()) return 0.0;
  return static_cast<double>(ObservationCount()) / static_cast<double>(points.size());
}

std::size_t SlamMap::ObservationCount() const {
  std::size_t n = 0;
  for (const MapPoint& p : points) n += p.observations.size();
  return n;
}

namespace slam_io {
namespace {

bool Finite(const Eigen::Vector3d& v) { return v.allFinite(); }

}  // namespace

std::string ValidateMap(const SlamMap& map) {
  std::unordered_set<int> camera_ids;
  for (const Camera& c : map.cameras) {
    if (!camera_ids.insert(c.id).second)
      return "camera id " + std::to_string(c.id) + " is used twice";
    const std::string why = c.Validate();
    if (!why.empty()) return "camera " + std::to_string(c.id) + ": " + why;
  }
  std::unordered_set<std::int64_t> keyframe_ids;
  for (const Keyframe& k : map.keyframes) {
    const std::string name = "keyframe " + std::to_string(k.id);
    if (!keyframe_ids.insert(k.id).second) return name + ": id is used twice";
    if (!camera_ids.count(k.camera_id))
      return name + ": refers to camera " + std::to_string(k.camera_id) +
             ", which is not in the map";
    if (!k.cam_from_world.rotation.coeffs().allFinite() || !Finite(k.cam_from_world.translation))
      return name + ": pose is not finite";
    if (!std::isfinite(k.timestamp)) return name + ": timestamp is not finite";
  }
  std::unordered_set<std::int64_t> point_ids;
  for (const MapPoint& p : map.points) {
    const std::string name = "point " + std::to_string(p.id);
    if (!point_ids.insert(p.id).second) return name + ": id is used twice";
    if (!Finite(p.position)) return name + ": position is not finite";
    if (p.reference_keyframe != -1 && !keyframe_ids.count(p.reference_keyframe))
      return name + ": reference keyframe " + std::to_string(p.reference_keyframe) +
             " is not in the map";
    for (std::size_t i = 0; i < p.observations.size(); ++i) {
      const Observation& o = p.observations[i];
      if (!keyframe_ids.count(o.keyframe_id))
        return name + ": observation " + std::to_string(i) + " refers to keyframe " +
               std::to_string(o.keyframe_id) + ", which is not in the map";
      if (!o.pixel.allFinite())
        return name + ": observation " + std::to_string(i) + " has a non-finite pixel";
    }
  }
  return {};
}

std::optional<Eigen::Quaterniond> QuaternionFromFile(double w, double x, double y, double z) {
  Eigen::Quaterniond q(w, x, y, z);
  const double norm = q.norm();
  if (!std::isfinite(norm) || norm < 1e-12) return std::nullopt;
  if (std::abs(norm - 1.0) > 1e-6) q.normalize();
  return q;
}

}  // namespace slam_io
namespace {

// File names compared with their digit runs as numbers, so that frame_9 comes before frame_10.
bool NaturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    const bool da = a[i] >= '0' && a[i] <= '9', db = b[j] >= '0' && b[j] <= '9';
    if (da && db) {
      std::size_t ei = i, ej = j;
      while (ei < a.size() && a[ei] >= '0' && a[ei] <= '9') ++ei;
      while (ej < b.size() && b[ej] >= '0' && b[ej] <= '9') ++ej;
      // Compare the runs as numbers without overflow: strip leading zeros, then length, then
      // digits.
      std::size_t si = i, sj = j;
      while (si + 1 < ei && a[si] == '0') ++si;
      while (sj + 1 < ej && b[sj] == '0') ++sj;
      if (ei - si != ej - sj) return ei - si < ej - sj;
      const int c = a.compare(si, ei - si, b, sj, ej - sj);
      if (c != 0) return c < 0;
      i = ei, j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i, ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

}  // namespace

bool NaturalNameLess(const std::string& a, const std::string& b) { return NaturalLess(a, b); }

bool SortKeyframesByCaptureOrder(SlamMap& map) {
  if (std::any_of(map.keyframes.begin(), map.keyframes.end(),
                  [](const Keyframe& k) { return k.image.empty(); }))
    return false;
  std::stable_sort(
      map.keyframes.begin(), map.keyframes.end(),
      [](const Keyframe& a, const Keyframe& b) { return NaturalLess(a.image, b.image); });
  std::unordered_map<std::int64_t, std::size_t> rank;
  for (std::size_t k = 0; k < map.keyframes.size(); ++k) rank[map.keyframes[k].id] = k;
  for (MapPoint& p : map.points) {
    std::int64_t first = -1;
    for (const Observation& o : p.observations) {
      const auto it = rank.find(o.keyframe_id);
      if (it != rank.end() && (first == -1 || it->second < rank.at(first))) first = o.keyframe_id;
    }
    if (first != -1) p.reference_keyframe = first;
  }
  return true;
}

}  // namespace plumbline
