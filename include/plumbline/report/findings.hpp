// Findings out of plumbline (issue 14): each flagged window of an inspection becomes a BCF topic
// whose snapshot is the photo that measured it and whose camera reproduces that photo over the
// model, in the IFC file's own coordinates.
#pragma once

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "plumbline/bcf/bcf.hpp"
#include "plumbline/cad/ifc_text.hpp"
#include "plumbline/metric/inspect.hpp"
#include "plumbline/report/snapshot_camera.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline {

struct FindingsOptions {
  std::string author = "plumbline";
  // xs:dateTime of the topics; empty: now, UTC.
  std::string creation_date;
  SnapshotOptions snapshot;  // its version is the BCF version written
  // Also a topic for every measured window within tolerance (TopicType "Information").
  bool include_within_tolerance = false;
  std::function<void(int done, int total)> progress;
  Status Check() const;
};

// One window's finding: its topic and the pictures the HTML report shows.
struct Finding {
  const WindowInspection* window = nullptr;
  BcfTopic topic;
  std::vector<std::uint8_t> crop_png;  // the best view around the window, outline drawn
  std::string display_name;            // "IfcWindow N1-01"
};

struct FindingsReport {
  std::vector<Finding> findings;  // in the inspection's window order
  std::string error;              // empty on success
};

// "IfcWindow N1-01" from "IfcWindow_N1-01_<GlobalId>"; the name itself when it is not IFC-style.
std::string DisplayName(const std::string& element_name);
// "built 18.2 cm wider than designed" from a window's deviations and the tolerance.
std::string DeviationPhrase(const WindowInspection& w, double tolerance_m);

// Builds the topics. `ifc` (may be null: a model that is not IFC) names the IFC project in each
// topic's header. Fails when a measured window's keyframe image cannot be read.
FindingsReport MakeFindings(const SpatialDatabase& db, const InspectionReport& inspection,
                            const IfcTextFacts* ifc, const FindingsOptions& options);

// One topic per measurement the engineer kept in the project (`ProjectData::measurements`): its
// keyframe's photo as snapshot with the measured segment drawn, that keyframe's camera, the
// measured element selected. Fails when a keyframe image cannot be read.
Result<std::vector<BcfTopic>> MeasurementTopics(const SpatialDatabase& db,
                                                const FindingsOptions& options);

// A topic about one element without a photo (an element the engineer marks in the model, a
// window no keyframe shows): the element selected by its GlobalId, a camera in front of it
// (BcfCameraLookingAt, 50 degrees, 4:3), no snapshot. `title` empty: "<display name>: check".
BcfTopic ElementTopic(const CadModel& model, std::size_t element, const std::string& title,
                      const std::string& description, const FindingsOptions& options);

// The current time as xs:dateTime in UTC, "2026-12-22T10:00:00Z".
std::string UtcNow();

}  // namespace plumbline
