#include "findings_dump.hpp"

#include "bcf_view.hpp"

namespace plumbline::app {
namespace {

using nlohmann::json;

json Vec(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

json Legend(const AppState& s) {
  const InspectionColouring& k = s.inspect.colouring;
  return {{"within", k.within},
          {"over", k.over},
          {"not_measured", k.not_measured},
          {"tolerance_m", k.tolerance_m},
          {"max_deviation_m", k.max_deviation_m},
          {"shown", s.layers.deviation && !s.fly.active}};
}

json Colours(const AppState& s) {
  json out = json::array();
  for (const WindowColour& c : s.inspect.colouring.windows) {
    const WindowInspection& w = s.inspect.report->windows[c.window];
    out.push_back({{"element", c.element},
                   {"name", w.element},
                   {"guid", w.guid},
                   {"class", DeviationClassName(c.cls)},
                   {"deviation_m", c.deviation_m},
                   {"rgb", {c.rgb[0], c.rgb[1], c.rgb[2]}}});
  }
  return out;
}

// The figures the panel shows for the selected window.
json Selected(const AppState& s) {
  if (!s.has_selection || !s.inspect.report) return nullptr;
  const WindowColour* c = FindWindowColour(s.inspect.colouring, s.selection.element);
  if (!c) return nullptr;
  const WindowInspection& w = s.inspect.report->windows[c->window];
  return {{"name", w.element},
          {"class", DeviationClassName(c->cls)},
          {"measured", w.measured},
          {"design_m", {w.design_width_m, w.design_height_m}},
          {"measured_m", {w.measured_width_m, w.measured_height_m}},
          {"deviation_m", {w.deviation_width_m, w.deviation_height_m}},
          {"sigma_m", {w.sigma_width_m, w.sigma_height_m}},
          {"reason", w.reason},
          {"lines", WindowFigures(w)}};
}

json Camera(const BcfViewpoint* v) {
  if (!v || !v->camera) return nullptr;
  const BcfPerspectiveCamera& c = *v->camera;
  return {{"viewpoint", Vec(c.viewpoint)},
          {"direction", Vec(c.direction)},
          {"up", Vec(c.up)},
          {"field_of_view_deg", c.field_of_view_deg}};
}

}  // namespace

json InspectionJson(const AppState& s) {
  const InspectAllState& in = s.inspect;
  json j = {{"running", in.running},
            {"done", in.done},
            {"total", in.total},
            {"seconds", in.seconds},
            {"tolerance_m", in.tolerance_m},
            {"bcf_every_measured", in.bcf_every_measured},
            {"has_report", in.report != nullptr},
            {"exporting", in.exporting},
            {"export_folder", in.export_folder},
            {"export_message", in.export_message},
            {"bcf_written", in.bcf_written}};
  if (!in.report) return j;
  j["windows"] = in.report->windows.size();
  j["measured"] = in.report->measured;
  j["flagged"] = in.report->flagged;
  j["legend"] = Legend(s);
  j["colours"] = Colours(s);
  j["selected"] = Selected(s);
  return j;
}

json BcfJson(const AppState& s) {
  const BcfView& b = s.bcf;
  json topics = json::array();
  if (b.archive)
    for (const BcfTopic& t : b.archive->topics) {
      const BcfViewpoint* v = MainViewpoint(t);
      topics.push_back({{"guid", t.guid},
                        {"title", t.title},
                        {"selection", v ? json(v->selection) : json::array()},
                        {"camera", Camera(v)}});
    }
  return {{"path", b.path},
          {"opening", b.opening},
          {"version", b.archive ? json(BcfVersionName(b.archive->version)) : json(nullptr)},
          {"topics", topics},
          {"chosen", b.chosen},
          {"message", b.message},
          {"selected_guid", b.selected_guid}};
}

json ElementBrowserJson(const AppState& s) {
  const ElementBrowser& e = s.elements;
  json groups = json::array();
  for (const ElementGroup& g : e.groups) {
    json names = json::array();
    for (int element : g.elements) names.push_back(s.db->cad().elements[element].name);
    groups.push_back({{"storey", g.storey}, {"type", g.type}, {"elements", names}});
  }
  return {{"search", e.search},
          {"filter", ElementFilterName(e.filter)},
          {"shown", e.shown},
          {"storeys_note", e.storeys_note},
          {"groups", groups}};
}

}  // namespace plumbline::app
