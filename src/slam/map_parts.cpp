#include "plumbline/slam/map_parts.hpp"

#include <algorithm>
#include <numeric>
#include <set>
#include <unordered_map>

namespace plumbline {
namespace {

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

bool SameIntrinsics(const Camera& a, const Camera& b) {
  return a.width == b.width && a.height == b.height && a.fx == b.fx && a.fy == b.fy &&
         a.cx == b.cx && a.cy == b.cy && a.k1 == b.k1 && a.k2 == b.k2 && a.p1 == b.p1 &&
         a.p2 == b.p2 && a.k3 == b.k3;
}

}  // namespace

std::vector<int> KeyframeParts(const SlamMap& map) {
  const int n = static_cast<int>(map.keyframes.size());
  std::unordered_map<std::int64_t, int> index_of;
  for (int k = 0; k < n; ++k) index_of[map.keyframes[k].id] = k;
  std::vector<int> parent(n);
  std::iota(parent.begin(), parent.end(), 0);
  for (const MapPoint& p : map.points) {
    int first = -1;
    for (const Observation& ob : p.observations) {
      const auto it = index_of.find(ob.keyframe_id);
      if (it == index_of.end()) continue;
      if (first < 0) {
        first = it->second;
        continue;
      }
      const int a = Find(parent, first), b = Find(parent, it->second);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  }
  std::vector<int> part(n, -1);
  std::unordered_map<int, int> number;
  for (int k = 0; k < n; ++k) {
    const int root = Find(parent, k);
    const auto [it, added] = number.emplace(root, static_cast<int>(number.size()));
    part[k] = it->second;
  }
  return part;
}

int PartCount(const std::vector<int>& parts) {
  return parts.empty() ? 0 : *std::max_element(parts.begin(), parts.end()) + 1;
}

SlamMap SubMap(const SlamMap& map, const std::vector<bool>& keep) {
  SlamMap out;
  out.cameras = map.cameras;
  std::set<std::int64_t> kept;
  for (std::size_t k = 0; k < map.keyframes.size(); ++k)
    if (k < keep.size() && keep[k]) {
      out.keyframes.push_back(map.keyframes[k]);
      kept.insert(map.keyframes[k].id);
    }
  for (const MapPoint& p : map.points) {
    const bool own =
        !p.observations.empty() &&
        std::all_of(p.observations.begin(), p.observations.end(),
                    [&](const Observation& ob) { return kept.count(ob.keyframe_id) > 0; });
    if (own) out.points.push_back(p);
  }
  return out;
}

Result<SlamMap> MergeMaps(const std::vector<SlamMap>& maps) {
  SlamMap out;
  std::set<std::int64_t> ids;
  std::set<std::string> images;
  std::int64_t next_point = 1;
  int next_camera = 1;
  for (const SlamMap& map : maps)
    for (const Camera& c : map.cameras) next_camera = std::max(next_camera, c.id + 1);
  for (std::size_t m = 0; m < maps.size(); ++m) {
    // COLMAP refines intrinsics per model: one camera of the database calibrated differently in two
    // models is two cameras here, the later one renumbered.
    std::unordered_map<int, int> camera_id;
    for (const Camera& c : maps[m].cameras) {
      const auto it = std::find_if(out.cameras.begin(), out.cameras.end(),
                                   [&](const Camera& o) { return o.id == c.id; });
      Camera added = c;
      if (it != out.cameras.end()) {
        if (SameIntrinsics(*it, c)) continue;
        added.id = next_camera++;
        camera_id[c.id] = added.id;
      }
      out.cameras.push_back(added);
    }
    for (const Keyframe& k : maps[m].keyframes) {
      if (!ids.insert(k.id).second)
        return Error{"map " + std::to_string(m + 1) + ": keyframe " + std::to_string(k.id) +
                     " is in an earlier map too"};
      if (!k.image.empty() && !images.insert(k.image).second)
        return Error{"map " + std::to_string(m + 1) + ": image " + k.image +
                     " is in an earlier map too"};
      out.keyframes.push_back(k);
      if (const auto it = camera_id.find(k.camera_id); it != camera_id.end())
        out.keyframes.back().camera_id = it->second;
    }
    for (MapPoint p : maps[m].points) {
      p.id = next_point++;
      out.points.push_back(std::move(p));
    }
  }
  std::sort(out.cameras.begin(), out.cameras.end(),
            [](const Camera& a, const Camera& b) { return a.id < b.id; });
  return out;
}

}  // namespace plumbline
