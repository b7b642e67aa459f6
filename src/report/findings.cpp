#include "plumbline/report/findings.hpp"

#include <cmath>
#include <cstdio>
#include <ctime>

#include "plumbline/bcf/ifc_guid.hpp"
#include "plumbline/report/snapshot_image.hpp"
#include "plumbline/util/utc_time.hpp"

namespace plumbline {
namespace {

std::string Metres(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", m);
  return buf;
}

std::string Signed(double m) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%+.3f", m);
  return buf;
}

// The keyframe's index in map order (SlamMap::FindKeyframe finds it by id).
std::optional<std::size_t> KeyframeIndex(const SlamMap& map, std::int64_t id) {
  const Keyframe* k = map.FindKeyframe(id);
  if (!k) return std::nullopt;
  return static_cast<std::size_t>(k - map.keyframes.data());
}

std::string Description(const WindowInspection& w, double tolerance_m, const std::string& image) {
  std::string d = "Design " + Metres(w.design_width_m) + " x " + Metres(w.design_height_m) +
                  " m (width x height). Measured " + Metres(w.measured_width_m) + " \u00b1 " +
                  Metres(w.sigma_width_m) + " x " + Metres(w.measured_height_m) + " \u00b1 " +
                  Metres(w.sigma_height_m) + " m. Deviation " + Signed(w.deviation_width_m) +
                  " m in width, " + Signed(w.deviation_height_m) + " m in height (one sigma " +
                  Metres(w.sigma_width_m) + " / " + Metres(w.sigma_height_m) + " m; tolerance " +
                  Metres(tolerance_m) + " m). ";
  d += "Measured by plumbline (window detector on the keyframe photos, corners intersected with "
       "the registered facade plane) in keyframe " +
       std::to_string(w.keyframe) + " (" + image + ")";
  if (w.keyframes.size() > 1)
    d += " and " + std::to_string(w.keyframes.size() - 1) + " more view" +
         (w.keyframes.size() > 2 ? "s" : "") + ", averaged";
  d += ". The snapshot is that photo, undistorted; red: the measured outline.";
  return d;
}

}  // namespace

Status FindingsOptions::Check() const {
  if (author.empty()) return Error{"author must not be empty (BCF needs a CreationAuthor)"};
  return snapshot.Check();
}

std::string UtcNow() { return UtcNowIso8601(); }

std::string DisplayName(const std::string& element_name) {
  std::string type, guid;
  if (!ParseIfcNodeName(element_name, &type, &guid)) return element_name;
  // "<IfcType>_<Name>_<GlobalId>": the name between the type and the GlobalId.
  const std::size_t begin = type.size() + 1, end = element_name.size() - guid.size() - 1;
  if (end <= begin) return type;
  return type + " " + element_name.substr(begin, end - begin);
}

std::string DeviationPhrase(const WindowInspection& w, double tolerance_m) {
  auto part = [](double deviation, const char* more, const char* less) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.1f cm %s", std::abs(deviation) * 100,
                  deviation > 0 ? more : less);
    return std::string(buf);
  };
  std::vector<std::string> parts;
  if (std::abs(w.deviation_width_m) > tolerance_m)
    parts.push_back(part(w.deviation_width_m, "wider", "narrower"));
  if (std::abs(w.deviation_height_m) > tolerance_m)
    parts.push_back(part(w.deviation_height_m, "taller", "shorter"));
  if (parts.empty()) return "built as designed (within " + Metres(tolerance_m) + " m)";
  std::string out = "built " + parts[0];
  if (parts.size() > 1) out += " and " + parts[1];
  return out + " than designed";
}

Result<std::vector<BcfTopic>> MeasurementTopics(const SpatialDatabase& db,
                                                const FindingsOptions& o) {
  if (Status s = o.Check(); !s) return s.error();
  const ProjectData& project = db.project();
  const Eigen::Matrix3d ifc_from_cad = IfcFromCad(db.cad());
  std::vector<BcfTopic> topics;
  for (const ProjectMeasurement& m : project.measurements) {
    const auto k = KeyframeIndex(project.map, m.keyframe_id);
    if (!k)
      return Error{"measurement " + std::to_string(m.id) + ": its keyframe is not in the map"};
    const Camera& camera = db.CameraOf(*k);
    const Result<SnapshotView> view = PlanSnapshot(camera, o.snapshot);
    if (!view) return view.error();
    SnapshotOutline segment;
    segment.points_px = {SnapshotPixelOfPhotoPixel(camera, *view, m.from_px),
                         SnapshotPixelOfPhotoPixel(camera, *view, m.to_px)};
    segment.rgb = {255, 200, 0};
    const Result<SnapshotPngs> pngs = RenderSnapshot(db.ImagePath(*k), camera, *view, {segment});
    if (!pngs) return Error{"measurement " + std::to_string(m.id) + ": " + pngs.error().message};
    const std::string image = std::filesystem::path(project.map.keyframes[*k].image).filename();
    const auto element = m.element.empty() ? std::nullopt : db.cad().FindElement(m.element);
    BcfTopic t;
    t.guid = UuidString(NameUuid("plumbline measurement/" + project.cad_fingerprint + "/" +
                                 std::to_string(m.id) + "/" + m.created));
    t.title = "Measured " + Metres(m.distance_m) + " \u00b1 " + Metres(m.sigma_m) + " m" +
              (m.element.empty() ? "" : " on " + DisplayName(m.element));
    t.description = "Measured by the engineer in keyframe " + std::to_string(m.keyframe_id) + " (" +
                    image + ") from pixel (" + Metres(m.from_px.x()) + ", " +
                    Metres(m.from_px.y()) + ") to (" + Metres(m.to_px.x()) + ", " +
                    Metres(m.to_px.y()) + "), " + m.method + " method, on " + m.created +
                    ". The snapshot is that photo, undistorted; yellow: the measured segment.";
    t.topic_type = "Information";
    t.creation_date = o.creation_date.empty() ? UtcNow() : o.creation_date;
    t.creation_author = o.author;
    t.labels = {"plumbline", "measurement"};
    t.ifc_file = std::filesystem::path(project.cad_model).filename().string();
    BcfViewpoint v;
    v.guid = UuidString(NameUuid(t.guid + "/viewpoint"));
    v.snapshot_file = "snapshot.png";
    v.snapshot_png = pngs->snapshot;
    if (element && IsIfcGlobalId(db.cad().elements[*element].guid))
      v.selection = {db.cad().elements[*element].guid};
    v.camera = BcfCameraOf(project.keyframe_cam_from_cad[*k], ifc_from_cad, *view);
    t.viewpoints = {v};
    topics.push_back(std::move(t));
  }
  return topics;
}

BcfTopic ElementTopic(const CadModel& model, std::size_t element, const std::string& title,
                      const std::string& description, const FindingsOptions& o) {
  const CadElement& e = model.elements.at(element);
  const Eigen::Matrix3d ifc_from_cad = IfcFromCad(model);
  Eigen::AlignedBox3d box;
  for (const Eigen::Vector3d& v : e.vertices) box.extend(ifc_from_cad * v);
  // A rotation keeps a box's centre: the model's centre in the IFC frame, without a vertex scan.
  const Eigen::Vector3d model_centre = ifc_from_cad * model.Bounds().center();
  BcfTopic t;
  const std::string key = e.guid.empty() ? e.name : e.guid;
  t.guid =
      UuidString(NameUuid("plumbline element topic/" + model.source + "/" + key + "/" + title));
  t.title = title.empty() ? DisplayName(e.name) + ": check" : title;
  t.description = description;
  t.creation_date = o.creation_date.empty() ? UtcNow() : o.creation_date;
  t.creation_author = o.author;
  t.labels = {"plumbline"};
  t.ifc_file = std::filesystem::path(model.source).filename().string();
  BcfViewpoint v;
  v.guid = UuidString(NameUuid(t.guid + "/viewpoint"));
  if (IsIfcGlobalId(e.guid)) v.selection = {e.guid};
  if (!box.isEmpty()) v.camera = BcfCameraLookingAt(box, model_centre, 50, 4.0 / 3);
  t.viewpoints = {v};
  return t;
}

FindingsReport MakeFindings(const SpatialDatabase& db, const InspectionReport& inspection,
                            const IfcTextFacts* ifc, const FindingsOptions& o) {
  FindingsReport r;
  if (Status s = o.Check(); !s) return r.error = s.error().message, r;
  const ProjectData& project = db.project();
  const Eigen::Matrix3d ifc_from_cad = IfcFromCad(db.cad());
  const std::string date = o.creation_date.empty() ? UtcNow() : o.creation_date;
  std::vector<const WindowInspection*> chosen;
  for (const WindowInspection& w : inspection.windows)
    if (w.measured && (w.flagged || o.include_within_tolerance)) chosen.push_back(&w);
  for (const WindowInspection* w : chosen) {
    const auto k = KeyframeIndex(project.map, w->keyframe);
    if (!k) return r.error = "window " + w->element + ": its keyframe is not in the map", r;
    const Camera& camera = db.CameraOf(*k);
    const Result<SnapshotView> view = PlanSnapshot(camera, o.snapshot);
    if (!view) return r.error = view.error().message, r;
    SnapshotOutline measured;
    for (const Eigen::Vector2d& c : w->corners_px)
      measured.points_px.push_back(SnapshotPixelOfPhotoPixel(camera, *view, c));
    const Result<SnapshotPngs> pngs = RenderSnapshot(db.ImagePath(*k), camera, *view, {measured});
    if (!pngs) return r.error = "window " + w->element + ": " + pngs.error().message, r;

    Finding f;
    f.window = w;
    f.display_name = DisplayName(w->element);
    f.crop_png = pngs->crop;
    BcfTopic& t = f.topic;
    const std::string key = w->guid.empty() ? w->element : w->guid;
    t.guid = UuidString(NameUuid("plumbline topic/" + project.cad_fingerprint + "/" + key));
    t.title = f.display_name + " " + DeviationPhrase(*w, inspection.tolerance_m);
    t.description =
        Description(*w, inspection.tolerance_m,
                    std::filesystem::path(project.map.keyframes[*k].image).filename().string());
    t.topic_type = w->flagged ? "Issue" : "Information";
    t.creation_date = date;
    t.creation_author = o.author;
    t.labels = {"plumbline", "as-built dimensions"};
    t.ifc_file = std::filesystem::path(project.cad_model).filename().string();
    if (ifc && IsIfcGlobalId(ifc->project_guid)) t.ifc_project = ifc->project_guid;
    BcfViewpoint v;
    v.guid = UuidString(NameUuid(t.guid + "/viewpoint"));
    v.snapshot_file = "snapshot.png";
    v.snapshot_png = pngs->snapshot;
    if (IsIfcGlobalId(w->guid)) v.selection = {w->guid};
    v.camera = BcfCameraOf(project.keyframe_cam_from_cad[*k], ifc_from_cad, *view);
    t.viewpoints = {v};
    r.findings.push_back(std::move(f));
    if (o.progress)
      o.progress(static_cast<int>(r.findings.size()), static_cast<int>(chosen.size()));
  }
  return r;
}

}  // namespace plumbline
