// The inspection region (paper Figure 2a): the CAD elements the engineer marks on the model, which
// texturing then covers (texture/texture_region.hpp). Plain data and pure functions, so that
// tests/app checks them without a window.
//
// Marking: Shift+click toggles the element under the cursor; Shift+drag draws a box and adds every
// element whose outward face centre (spatial/query.hpp OutwardFace) projects inside it, in front of
// the camera; Ctrl+Shift+drag removes them (region_input.hpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "plumbline/spatial/spatial_database.hpp"
#include "view_camera.hpp"

namespace plumbline::app {

class InspectionRegion {
 public:
  // A new project: an empty region over `element_count` CAD elements.
  void Reset(std::size_t element_count);
  bool Contains(int element) const;
  // Each returns whether the region changed; indices outside the model are ignored.
  bool Add(int element);
  bool Remove(int element);
  bool Toggle(int element);
  bool Clear();

  // In the order they were added (the project keeps this order).
  const std::vector<int>& elements() const { return elements_; }
  std::size_t size() const { return elements_.size(); }
  bool empty() const { return elements_.empty(); }
  // Bumps on every change: the model painter re-uploads the tint, a save remembers what it wrote.
  std::uint64_t revision() const { return revision_; }
  // What the project file holds: the revision last loaded or saved.
  void MarkSaved(std::uint64_t revision) { saved_revision_ = revision; }
  bool unsaved() const { return revision_ != saved_revision_; }

 private:
  std::vector<int> elements_;
  std::vector<char> member_;  // per CAD element
  std::uint64_t revision_ = 0, saved_revision_ = 0;
};

// A rectangle from two screen corners in any order.
ScreenRect RectFromCorners(float x0, float y0, float x1, float y1);

// The elements whose outward face centre projects inside `box` (screen pixels) through `camera`
// over `viewport`, in front of the eye and inside the view; ascending indices.
std::vector<int> ElementsInScreenBox(const SpatialDatabase& db, const ViewCamera& camera,
                                     const ScreenRect& viewport, const ScreenRect& box);

// The element the pick ray through a screen point hits first; -1 for none (sky, ground).
int ElementAtScreen(const SpatialDatabase& db, const ViewCamera& camera, const ScreenRect& viewport,
                    double screen_x, double screen_y);

// CadElement::name of each region element, in region order: what ProjectData::region holds.
std::vector<std::string> RegionNames(const CadModel& cad, const InspectionRegion& region);

// The region a project saved: its names resolved against the model (CadModel::FindElement). Names
// the model lacks go to *missing (in project order) and are not in the region.
InspectionRegion RegionFromNames(const CadModel& cad, const std::vector<std::string>& names,
                                 std::vector<std::string>* missing);

}  // namespace plumbline::app
