// The Controller's BCF read back (issue 14 item 2) and element browser (item 4): File > Open and
// a drop for .bcfzip files and BCF folders, a topic shown on the model (its element selected, the
// view at its camera), the storeys the browser groups by, the browser's search, filter and choice.
#include <algorithm>
#include <cctype>

#include "bcf_view.hpp"
#include "controller.hpp"
#include "glm_eigen.hpp"
#include "plumbline/cad/ifc_text.hpp"

namespace plumbline::app {
namespace {

namespace fs = std::filesystem;

bool IsIfcFile(const std::string& path) {
  std::string ext = fs::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".ifc";
}

// How far ahead of the BCF eye the orbit target goes: the selected element's face centre along
// the view direction, else the model's centre, else a few metres.
double TargetDistance(const CadViewPose& pose, const Eigen::AlignedBox3d& model,
                      const std::optional<Eigen::Vector3d>& element_centre) {
  Eigen::Vector3d at = pose.eye_in_cad + 5 * pose.forward_in_cad;
  if (element_centre) {
    at = *element_centre;
  } else if (!model.isEmpty()) {
    at = model.center();
  }
  return std::max((at - pose.eye_in_cad).dot(pose.forward_in_cad), 0.5);
}

}  // namespace

void Controller::OpenFile(const std::string& path) {
  if (!path.empty() && IsBcfPath(path)) return OpenBcf(path);
  s_.open_path_input = path;
  OpenProject(path);
}

void Controller::OpenBcf(const std::string& path) {
  if (path.empty()) return ReportError("open BCF: no file given");
  s_.bcf.opening = true;
  s_.bcf.opening_path = path;
  s_.status = "reading " + path + " ...";
  bcf_job_.Start("reading " + fs::path(path).filename().string(),
                 [path]() -> Result<BcfArchive> { return ReadBcf(path); });
}

void Controller::PollBcf() {
  std::optional<Result<BcfArchive>> r = bcf_job_.Poll();
  if (!r) return;
  BcfView& b = s_.bcf;
  b.opening = false;
  // A file that does not open, or holds nothing to show: the BCF open before stays.
  if (!r->ok()) return ReportError("BCF: " + r->error().message);
  if (r->value().topics.empty())
    return ReportError("BCF: " + b.opening_path + ": no topics in it (nothing to show)");
  b.archive = std::make_shared<const BcfArchive>(std::move(r->value()));
  b.path = b.opening_path;
  b.chosen = -1;
  b.message.clear();
  b.selected_guid.clear();
  const std::size_t n = b.archive->topics.size();
  s_.status = "opened " + b.path + " (BCF " + BcfVersionName(b.archive->version) +
              "): " + std::to_string(n) + (n == 1 ? " topic" : " topics") + "; choose one";
}

void Controller::CloseBcf() {
  bcf_job_.Cancel();
  s_.bcf = BcfView{};
}

void Controller::ChooseBcfTopic(int index) {
  BcfView& b = s_.bcf;
  if (!b.archive || index < 0 || index >= static_cast<int>(b.archive->topics.size()))
    return ReportError("BCF: there is no topic " + std::to_string(index));
  b.chosen = index;
  b.message.clear();
  b.selected_guid.clear();
  const BcfTopic& topic = b.archive->topics[index];
  const std::string title = "topic \"" + topic.title + "\"";
  if (!s_.db) {
    b.message = "open the project this topic is about to see it on the model";
    s_.status = title + ": " + b.message;
    return;
  }
  const CadModel& cad = s_.db->cad();
  const BcfViewpoint* viewpoint = MainViewpoint(topic);
  std::optional<Eigen::Vector3d> element_centre;
  if (!viewpoint || viewpoint->selection.empty()) {
    b.message = "the topic selects no element";
  } else if (const BcfSelection found = FindBcfSelection(cad, viewpoint->selection);
             !found.element) {
    const std::size_t others = viewpoint->selection.size() - 1;
    b.message = "the model has no element with IfcGuid " + viewpoint->selection.front() +
                (others ? " (nor the other " + std::to_string(others) + ")" : std::string()) +
                ": is it the model this BCF is about?";
  } else if (QueryResult q = QueryElement(*s_.db, found.guid); !q.ok) {
    b.message = q.error;
  } else {
    b.selected_guid = found.guid;
    element_centre = q.face.centre;
    Select(std::move(q));
  }
  if (!viewpoint || !viewpoint->camera) {
    b.message += std::string(b.message.empty() ? "" : "; ") + "its viewpoint has no camera";
  } else {
    const CadViewPose pose = CadViewFromBcf(*viewpoint->camera, IfcFromCad(cad));
    s_.camera.SetPose(Glm(pose.eye_in_cad), Glm(pose.forward_in_cad), pose.fov_y_rad,
                      TargetDistance(pose, cad.Bounds(), element_centre));
  }
  // Select said what it selected; a message says what did not work.
  s_.status = title + (b.message.empty() ? "; " + s_.status : ": " + b.message);
}

void Controller::StartStoreys() {
  ElementBrowser& e = s_.elements;
  RefreshElementGroups();
  const std::string model = s_.db->cad().source;
  if (!IsIfcFile(model)) {
    e.storeys_note = "not an IFC model: one group";
    return;
  }
  e.loading_storeys = true;
  storeys_job_.Start("reading storeys", [model]() -> Result<Storeys> {
    Result<IfcTextFacts> facts = ReadIfcText(model);
    if (!facts.ok()) return facts.error();
    Storeys out;
    out.storeys = StoreysOf(*facts);
    out.note = std::to_string(out.storeys.order.size()) + " storeys (IfcBuildingStorey) in " +
               fs::path(model).filename().string();
    return out;
  });
}

void Controller::PollStoreys() {
  std::optional<Result<Storeys>> r = storeys_job_.Poll();
  if (!r) return;
  ElementBrowser& e = s_.elements;
  e.loading_storeys = false;
  if (!r->ok()) {
    // The browser still lists every element, in one group: a note, not an error.
    e.storeys_note = "no storeys: " + r->error().message;
    return;
  }
  e.storey_by_guid = std::move(r->value().storeys.by_guid);
  e.storey_order = std::move(r->value().storeys.order);
  e.storeys_note = r->value().note;
  RefreshElementGroups();
}

void Controller::RefreshElementGroups() {
  ElementBrowser& e = s_.elements;
  e.groups.clear();
  e.shown = 0;
  if (!s_.db) return;
  const InspectionColouring* colouring = s_.inspect.report ? &s_.inspect.colouring : nullptr;
  e.groups =
      GroupElements(s_.db->cad(), e.storey_by_guid, e.storey_order, colouring, e.filter, e.search);
  for (const ElementGroup& g : e.groups) e.shown += g.elements.size();
}

void Controller::SetElementSearch(std::string text) {
  if (text == s_.elements.search) return;
  s_.elements.search = std::move(text);
  RefreshElementGroups();
}

void Controller::SetElementFilter(ElementFilter filter) {
  if (filter == s_.elements.filter) return;
  s_.elements.filter = filter;
  RefreshElementGroups();
}

void Controller::ChooseElement(int element) {
  if (!s_.db || element < 0 || element >= static_cast<int>(s_.db->cad().elements.size())) return;
  const CadElement& e = s_.db->cad().elements[element];
  QueryResult q = QueryElement(*s_.db, e.name);
  if (!q.ok) return ReportError("element browser: " + q.error);
  Select(std::move(q));
  FocusOnElement(e.name);
}

}  // namespace plumbline::app
