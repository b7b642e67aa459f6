// Click-to-query (paper section 5.4) and, beyond the paper, ranked views of the clicked element.
//
// The paper: a pick ray -> first hit on the CAD model -> snap to the nearest vertex of the hit
// element -> the nearest aligned map point -> its source keyframe. That keyframe may show the
// element obliquely, cut off, or hidden behind a column; so every keyframe is also scored: the
// element's outline corners must project inside the image and not be occluded by the CAD model
// (Embree occlusion rays), and among those views the score is pixels per metre on the element
// times the cosine of the viewing angle, weighted by the visible fraction of the element.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct QueryOptions {
  int top_k = 5;
  int samples_per_side = 5;  // the element's face is sampled on an n x n grid for visibility
  double image_margin_px = 2;
  // Occlusion-tested candidates per query, best upper bound first. Windows settle within a few;
  // a slab or a 300 m wall is partly in hundreds of views, and past this many the ranking of its
  // partial views stops (QueryResult::views_exhaustive = false).
  int max_evaluations = 64;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct RankedView {
  std::int64_t keyframe = 0;
  std::string image;
  double score = 0;
  double visible_fraction = 0;  // of the face samples: inside the image and unoccluded
  bool whole = false;           // all four corners and every sample visible
  double pixels_per_metre = 0;
  double viewing_angle_deg = 0;  // between the view ray and the face normal
};

// The element's outward face as a rectangle: corners TL, TR, BR, BL seen from outside, normal.
struct ElementFace {
  std::array<Eigen::Vector3d, 4> corners;
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
};

struct QueryResult {
  bool ok = false;
  std::string error;
  bool has_hit = false;
  RayHit hit;
  int element = -1;
  std::string element_name, element_type, element_guid;
  Eigen::Vector3d snapped_vertex = Eigen::Vector3d::Zero();
  std::int64_t nearest_point_id = -1;
  double nearest_point_distance_m = 0;
  std::int64_t source_keyframe = -1;  // the paper's answer
  std::vector<RankedView> views;      // best first, at most top_k
  bool views_exhaustive = true;       // false when max_evaluations cut the ranking short
  ElementFace face;
};

QueryResult QueryRay(const SpatialDatabase& db, const Eigen::Vector3d& origin,
                     const Eigen::Vector3d& direction, const QueryOptions& options = {});
// A point on (or near) the model: the closest surface within 0.5 m decides the element.
QueryResult QueryPoint(const SpatialDatabase& db, const Eigen::Vector3d& point,
                       const QueryOptions& options = {});
// By element name or IFC GlobalId; the snapped vertex is the face centre's nearest vertex.
QueryResult QueryElement(const SpatialDatabase& db, const std::string& name_or_guid,
                         const QueryOptions& options = {});

// Helpers, exposed for tests and the app.
// "Outward" points away from model_centre (the model's bounding-box centre).
ElementFace OutwardFace(const CadModel& cad, int element, const Eigen::Vector3d& model_centre);
ElementFace OutwardFace(const CadModel& cad, int element);
// The same, with the database's cached model centre (no pass over the whole model).
ElementFace OutwardFace(const SpatialDatabase& db, int element);
std::vector<RankedView> RankViews(const SpatialDatabase& db, int element,
                                  const QueryOptions& options, bool* exhaustive = nullptr);
std::vector<RankedView> RankViews(const SpatialDatabase& db, const ElementFace& face,
                                  const QueryOptions& options, bool* exhaustive = nullptr);

}  // namespace plumbline
