#include "region_select.hpp"
#include "glm_eigen.hpp"

#include <algorithm>

#include "plumbline/spatial/query.hpp"

namespace plumbline::app {

void InspectionRegion::Reset(std::size_t element_count) {
  elements_.clear();
  member_.assign(element_count, 0);
  ++revision_;
}

bool InspectionRegion::Contains(int e) const {
  return e >= 0 && e < static_cast<int>(member_.size()) && member_[e];
}

bool InspectionRegion::Add(int e) {
  if (e < 0 || e >= static_cast<int>(member_.size()) || member_[e]) return false;
  member_[e] = 1;
  elements_.push_back(e);
  ++revision_;
  return true;
}

bool InspectionRegion::Remove(int e) {
  if (!Contains(e)) return false;
  member_[e] = 0;
  elements_.erase(std::find(elements_.begin(), elements_.end(), e));
  ++revision_;
  return true;
}

bool InspectionRegion::Toggle(int e) { return Contains(e) ? Remove(e) : Add(e); }

bool InspectionRegion::Clear() {
  if (elements_.empty()) return false;
  for (int e : elements_) member_[e] = 0;
  elements_.clear();
  ++revision_;
  return true;
}

ScreenRect RectFromCorners(float x0, float y0, float x1, float y1) {
  return {std::min(x0, x1), std::min(y0, y1), std::abs(x1 - x0), std::abs(y1 - y0)};
}

std::vector<int> ElementsInScreenBox(const SpatialDatabase& db, const ViewCamera& camera,
                                     const ScreenRect& viewport, const ScreenRect& box) {
  std::vector<int> out;
  const CadModel& cad = db.cad();
  for (int e = 0; e < static_cast<int>(cad.elements.size()); ++e) {
    if (cad.elements[e].triangles.empty()) continue;
    const glm::dvec3 centre_in_cad = Glm(OutwardFace(db, e).centre);
    // Behind the eye, ToScreen gives nothing; past the near plane it could mirror, so check depth.
    const glm::dvec4 in_view = camera.ViewFromCad() * glm::dvec4(centre_in_cad, 1.0);
    if (-in_view.z < camera.near_m()) continue;
    const std::optional<glm::dvec2> at = camera.ToScreen(centre_in_cad, viewport);
    if (!at) continue;
    const float x = static_cast<float>(at->x), y = static_cast<float>(at->y);
    // Closed box: a one-pixel box around a projected centre still takes it.
    if (x >= box.x && y >= box.y && x <= box.x + box.width && y <= box.y + box.height &&
        viewport.Contains(x, y))
      out.push_back(e);
  }
  return out;
}

int ElementAtScreen(const SpatialDatabase& db, const ViewCamera& camera, const ScreenRect& viewport,
                    double screen_x, double screen_y) {
  const PickRay ray = camera.RayThrough(screen_x, screen_y, viewport);
  const std::optional<RayHit> hit =
      db.scene().FirstHit(Eig(ray.origin_in_cad), Eig(ray.direction_in_cad));
  return hit ? hit->element : -1;
}

std::vector<std::string> RegionNames(const CadModel& cad, const InspectionRegion& region) {
  std::vector<std::string> names;
  names.reserve(region.size());
  for (int e : region.elements()) names.push_back(cad.elements[e].name);
  return names;
}

InspectionRegion RegionFromNames(const CadModel& cad, const std::vector<std::string>& names,
                                 std::vector<std::string>* missing) {
  InspectionRegion region;
  region.Reset(cad.elements.size());
  for (const std::string& name : names) {
    const std::optional<std::size_t> e = cad.FindElement(name);
    if (e) {
      region.Add(static_cast<int>(*e));
    } else if (missing) {
      missing->push_back(name);
    }
  }
  return region;
}

}  // namespace plumbline::app
