#include "state_dump.hpp"

#include <nlohmann/json.hpp>

#include "findings_dump.hpp"
#include "flights_dump.hpp"
#include "project_dialogs_dump.hpp"
#include "region_fly_dump.hpp"

namespace plumbline::app {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
json Vec(const Eigen::Vector2d& v) { return {v.x(), v.y()}; }
json Vec(const glm::dvec3& v) { return {v.x, v.y, v.z}; }
json Rect(const ScreenRect& r) { return {r.x, r.y, r.width, r.height}; }

// Column-major, as OpenGL takes it: element (row r, column c) is at [4 c + r].
json Matrix(const glm::dmat4& m) {
  json out = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) out.push_back(m[c][r]);
  return out;
}

json Selection(const AppState& s) {
  if (!s.has_selection) return nullptr;
  const QueryResult& q = s.selection;
  json views = json::array();
  for (const RankedView& v : q.views)
    views.push_back({{"keyframe", v.keyframe},
                     {"keyframe_index", s.KeyframeIndex(v.keyframe)},
                     {"image", v.image},
                     {"score", v.score},
                     {"visible_fraction", v.visible_fraction},
                     {"whole", v.whole},
                     {"pixels_per_metre", v.pixels_per_metre},
                     {"viewing_angle_deg", v.viewing_angle_deg}});
  json face = json::array();
  for (const Eigen::Vector3d& c : q.face.corners) face.push_back(Vec(c));
  return {{"element", q.element},
          {"name", q.element_name},
          {"type", q.element_type},
          {"guid", q.element_guid},
          {"has_hit", q.has_hit},
          {"hit_point", q.has_hit ? Vec(q.hit.point) : json(nullptr)},
          {"snapped_vertex", Vec(q.snapped_vertex)},
          {"source_keyframe", q.source_keyframe},
          {"face_corners", face},
          {"face_centre", Vec(q.face.centre)},
          {"ranked_views", views},
          {"views_exhaustive", q.views_exhaustive}};
}

json Shown(const AppState& s) {
  if (s.shown.index < 0) return nullptr;
  json windows = json::array();
  for (const DetectedWindow& w : s.shown.windows) {
    json corners = json::array();
    for (const Eigen::Vector2d& c : w.corners) corners.push_back(Vec(c));
    windows.push_back({{"corners", corners}, {"width_px", w.width_px}, {"height_px", w.height_px}});
  }
  const SlamMap* map = ShownMap(s);
  const std::int64_t id = map ? map->keyframes[s.shown.index].id : -1;
  return {{"index", s.shown.index},      {"id", id},
          {"image", s.shown.image_path}, {"loaded", s.shown.loaded},
          {"error", s.shown.error},      {"width", s.shown.width},
          {"height", s.shown.height},    {"windows_done", s.shown.windows_done},
          {"windows", windows}};
}

json Measurements(const AppState& s) {
  json out = json::array();
  for (const ProjectMeasurement& m : s.measurements)
    out.push_back({{"id", m.id},
                   {"keyframe", m.keyframe_id},
                   {"from_px", Vec(m.from_px)},
                   {"to_px", Vec(m.to_px)},
                   {"distance_m", m.distance_m},
                   {"sigma_m", m.sigma_m},
                   {"method", m.method},
                   {"element", m.element},
                   {"created", m.created}});
  return out;
}

json Camera(const AppState& s) {
  const ViewCamera& c = s.camera;
  return {{"eye", Vec(c.Eye())},
          {"target", Vec(c.target())},
          {"distance_m", c.distance()},
          {"yaw_rad", c.yaw_rad()},
          {"pitch_rad", c.pitch_rad()},
          {"fov_y_rad", c.fov_y_rad()},
          {"viewport", Rect(s.view3d)},
          {"view_from_cad", Matrix(c.ViewFromCad())},
          {"clip_from_cad", Matrix(c.ClipFromCad(s.view3d))}};
}

// The open project's keyframe check (metric/keyframe_check.hpp): counts by state; null when the
// project has none.
json KeyframeCheckCounts(const AppState& s) {
  if (!s.db || s.db->project().keyframe_checks.empty()) return nullptr;
  json counts = {{"agrees", 0}, {"undecided", 0}, {"excluded", 0}, {"relocalised", 0}};
  for (const KeyframeCheck& c : s.db->project().keyframe_checks)
    counts[c.state] = counts[c.state].get<int>() + 1;
  return counts;
}

// The place mode (wizard_place.hpp): the keyframes its chooser offers, and what the last run
// placed (or why it did not).
json PlaceKeyframes(const WizardState& w) {
  if (!w.session || w.session->kind != WizardKind::kPlace) return nullptr;
  json out = json::array();
  for (const int k : w.session->excluded_keyframes)
    out.push_back({{"index", k},
                   {"id", w.session->map.keyframes[k].id},
                   {"image", w.session->map.keyframes[k].image},
                   {"reason", w.session->placing.keyframe_checks[k].reason}});
  return out;
}

json PlaceResult(const WizardState& w) {
  if (!w.has_result || !w.result || !w.result->is_placement) return nullptr;
  const WizardResult& r = *w.result;
  return {{"success", r.report.success},
          {"message", r.report.message},
          {"keyframes", r.placed_keyframes},
          {"placed", r.report.success ? r.placed_keyframes.size() : 0},
          {"points_moved", r.points_moved},
          {"keyframe_check", r.keyframe_counts}};
}

json Wizard(const AppState& s) {
  const WizardState& w = s.wizard;
  json cad = json::array(), px = json::array();
  for (const Eigen::Vector3d& p : w.cad_points) cad.push_back(Vec(p));
  for (const Eigen::Vector2d& p : w.pixels) px.push_back(Vec(p));
  json j = {{"session", w.session ? json(w.session->source) : json(nullptr)},
            {"kind", w.session ? json(WizardKindName(w.session->kind)) : json(nullptr)},
            {"opening", w.opening},
            {"keyframe_index", w.keyframe_index},
            {"cad_points", cad},
            {"pixels", px},
            {"running", w.running},
            {"saving", w.saving},
            {"out_path", w.out_path},
            {"clicks_path", w.clicks_path},
            {"place_keyframes", PlaceKeyframes(w)},
            {"place_result", PlaceResult(w)},
            {"result", nullptr}};
  if (w.has_result && w.result) {
    const WizardResult& r = *w.result;
    json predicted = json::array(), residuals = json::array();
    for (int i = 0; i < 4; ++i)
      predicted.push_back(Vec(r.predicted_px[i])), residuals.push_back(r.residuals_px[i]);
    const Sim3d& t = r.report.cad_from_map;
    j["result"] = {
        {"success", r.report.success},
        {"message", r.report.message},
        {"method", r.report.method},
        {"cad_from_map",
         {{"scale", t.scale},
          {"rotation_wxyz", {t.rotation.w(), t.rotation.x(), t.rotation.y(), t.rotation.z()}},
          {"translation", Vec(t.translation)}}},
        {"predicted_px", predicted},
        {"residuals_px", residuals},
        {"rms_px", r.rms_px},
        {"edge_polylines", r.edges_px.size()},
        {"planes", r.project.planes.size()},
        {"keyframe_check", r.keyframe_counts}};
  }
  return j;
}

}  // namespace

std::string DumpStateJson(const AppState& s) {
  const FrameStats f = s.frames.Stats();
  const ImageView& iv = s.image_view;
  json j = {
      {"mode", ModeName(s.mode)},
      {"project", s.project_path},
      {"project_open", s.db != nullptr},
      {"keyframe_check", KeyframeCheckCounts(s)},
      {"opening", s.opening},
      {"window", {s.window_width, s.window_height}},
      {"selection", Selection(s)},
      {"shown_keyframe", Shown(s)},
      {"measurements", Measurements(s)},
      {"measurements_unsaved", s.measurements_unsaved},
      {"pending_measurement", s.pending.active ? json{{"keyframe_index", s.pending.keyframe_index},
                                                      {"from_px", Vec(s.pending.from_px)}}
                                               : json(nullptr)},
      {"view_camera", Camera(s)},
      {"wizard", Wizard(s)},
      {"image_view",
       {{"area", Rect(iv.area)},
        {"zoom", iv.zoom},
        {"origin", Vec(iv.origin)},
        {"magnifier", Rect(iv.magnifier)},
        {"magnification", iv.magnification}}},
      {"layers",
       {{"points", s.layers.points},
        {"frustums", s.layers.frustums},
        {"edges", s.layers.edges},
        {"outline", s.layers.outline},
        {"windows", s.layers.windows},
        {"corner_snap", s.layers.corner_snap},
        {"deviation", s.layers.deviation},
        {"states", s.layers.states},
        {"point_budget", s.layers.point_budget},
        {"motion_divisor", s.layers.motion_divisor},
        {"view_moving", s.view_moving},
        {"view_divisor", ViewDivisor(s.view_moving, s.layers)},
        {"frames_reduced", s.frames_reduced},
        {"points_drawn",
         MapPointsDrawn(s.db ? s.db->project().point_in_cad.size() : 0, s.layers.point_budget)}}},
      {"region", RegionJson(s)},
      {"texturing", TexturingJson(s)},
      {"fly", FlyJson(s)},
      {"inspection", InspectionJson(s)},
      {"bcf", BcfJson(s)},
      {"elements", ElementBrowserJson(s)},
      {"flights", FlightsJson(s)},
      {"new_project", NewProjectJson(s)},
      {"browser", BrowserJson(s)},
      {"recent_projects", RecentProjectsJson(s)},
      {"missing_inputs", MissingInputsJson(s)},
      {"errors", s.errors},
      {"status", s.status},
      {"frame_times",
       {{"count", f.count},
        {"mean_ms", f.mean_ms},
        {"median_ms", f.median_ms},
        {"p95_ms", f.p95_ms},
        {"max_ms", f.max_ms}}},
  };
  return j.dump(2);
}

}  // namespace plumbline::app
