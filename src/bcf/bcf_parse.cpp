#include "bcf_parse.hpp"

#include <cstdlib>

#include <pugixml.hpp>

namespace plumbline::bcf_detail {
namespace {

Result<pugi::xml_document*> Parse(const std::string& bytes, const std::string& name,
                                  pugi::xml_document& doc) {
  const pugi::xml_parse_result parsed = doc.load_buffer(bytes.data(), bytes.size());
  if (!parsed)
    return Error{name + " is not well-formed XML: " + parsed.description() + " at byte " +
                 std::to_string(parsed.offset)};
  return &doc;
}

std::string ChildText(pugi::xml_node node, const char* name) {
  return node.child(name).text().as_string();
}

Result<Eigen::Vector3d> ReadXyz(pugi::xml_node node, const std::string& what) {
  Eigen::Vector3d v;
  const char* axes[] = {"X", "Y", "Z"};
  for (int i = 0; i < 3; ++i) {
    const pugi::xml_node c = node.child(axes[i]);
    char* end = nullptr;
    const char* text = c.text().as_string();
    v[i] = std::strtod(text, &end);
    if (!c || end == text || !std::isfinite(v[i])) return Error{what + " has no number " + axes[i]};
  }
  return v;
}

Result<BcfPerspectiveCamera> ReadCamera(pugi::xml_node node, const std::string& where) {
  BcfPerspectiveCamera camera;
  const Result<Eigen::Vector3d> p =
      ReadXyz(node.child("CameraViewPoint"), where + ": CameraViewPoint");
  if (!p) return p.error();
  const Result<Eigen::Vector3d> d =
      ReadXyz(node.child("CameraDirection"), where + ": CameraDirection");
  if (!d) return d.error();
  const Result<Eigen::Vector3d> u =
      ReadXyz(node.child("CameraUpVector"), where + ": CameraUpVector");
  if (!u) return u.error();
  if (d->norm() == 0 || u->norm() == 0) return Error{where + ": a camera direction of length 0"};
  camera.viewpoint = *p;
  camera.direction = d->normalized();
  camera.up = u->normalized();
  camera.field_of_view_deg = node.child("FieldOfView").text().as_double(60);
  camera.aspect_ratio = node.child("AspectRatio").text().as_double(0);
  if (!(camera.field_of_view_deg > 0 && camera.field_of_view_deg < 180))
    return Error{where + ": FieldOfView " + ChildText(node, "FieldOfView") + " is not an angle"};
  return camera;
}

Status ReadViewpointFile(const Files& files, const std::string& path, BcfViewpoint& v) {
  const auto it = files.find(path);
  if (it == files.end()) return Error{"the markup names viewpoint " + path + ", which is missing"};
  pugi::xml_document doc;
  if (auto d = Parse(it->second, path, doc); !d) return d.error();
  const pugi::xml_node info = doc.child("VisualizationInfo");
  if (!info) return Error{path + " has no VisualizationInfo"};
  if (v.guid.empty()) v.guid = info.attribute("Guid").as_string();
  const pugi::xml_node components = info.child("Components");
  for (pugi::xml_node c : components.child("Selection").children("Component"))
    if (const char* g = c.attribute("IfcGuid").as_string(); *g) v.selection.push_back(g);
  v.default_visibility =
      components.child("Visibility").attribute("DefaultVisibility").as_bool(true);
  if (const pugi::xml_node camera = info.child("PerspectiveCamera")) {
    Result<BcfPerspectiveCamera> c = ReadCamera(camera, path);
    if (!c) return c.error();
    v.camera = *c;
  }
  return Ok{};
}

// The markup's viewpoint references: 2.1 Markup/Viewpoints, 3.0 Markup/Topic/Viewpoints/ViewPoint.
std::vector<BcfViewpoint> ViewpointRefs(pugi::xml_node markup, pugi::xml_node topic) {
  std::vector<BcfViewpoint> out;
  auto add = [&out](pugi::xml_node ref) {
    BcfViewpoint v;
    v.guid = ref.attribute("Guid").as_string();
    v.file = ChildText(ref, "Viewpoint");
    v.snapshot_file = ChildText(ref, "Snapshot");
    out.push_back(v);
  };
  for (pugi::xml_node ref : markup.children("Viewpoints")) add(ref);
  for (pugi::xml_node ref : topic.child("Viewpoints").children("ViewPoint")) add(ref);
  return out;
}

Result<BcfTopic> ReadTopic(const Files& files, const std::string& folder) {
  const std::string path = folder + "/markup.bcf";
  pugi::xml_document doc;
  if (auto d = Parse(files.at(path), path, doc); !d) return d.error();
  const pugi::xml_node markup = doc.child("Markup");
  const pugi::xml_node t = markup.child("Topic");
  if (!t) return Error{path + " has no Markup/Topic"};
  BcfTopic topic;
  topic.guid = t.attribute("Guid").as_string(folder.c_str());
  topic.topic_type = t.attribute("TopicType").as_string();
  topic.topic_status = t.attribute("TopicStatus").as_string();
  topic.title = ChildText(t, "Title");
  topic.description = ChildText(t, "Description");
  topic.creation_date = ChildText(t, "CreationDate");
  topic.creation_author = ChildText(t, "CreationAuthor");
  // 2.1: one <Labels> per label; 3.0: <Labels><Label/>...</Labels>.
  for (pugi::xml_node l : t.children("Labels")) {
    if (l.child("Label"))
      for (pugi::xml_node label : l.children("Label"))
        topic.labels.push_back(label.text().as_string());
    else
      topic.labels.push_back(l.text().as_string());
  }
  pugi::xml_node header = markup.child("Header");
  pugi::xml_node file =
      header.child("File") ? header.child("File") : header.child("Files").child("File");
  topic.ifc_file = ChildText(file, "Filename");
  topic.ifc_project = file.attribute("IfcProject").as_string();
  topic.viewpoints = ViewpointRefs(markup, t);
  // BCF 2.0 and some writers list no viewpoint and keep the default one.
  if (topic.viewpoints.empty() && files.count(folder + "/viewpoint.bcfv")) {
    topic.viewpoints.emplace_back();
    if (files.count(folder + "/snapshot.png"))
      topic.viewpoints.back().snapshot_file = "snapshot.png";
  }
  for (BcfViewpoint& v : topic.viewpoints) {
    if (v.file.empty()) continue;
    if (Status s = ReadViewpointFile(files, folder + "/" + v.file, v); !s) return s.error();
    if (v.snapshot_file.empty()) continue;
    const auto png = files.find(folder + "/" + v.snapshot_file);
    if (png != files.end()) v.snapshot_png.assign(png->second.begin(), png->second.end());
  }
  return topic;
}

}  // namespace

Result<BcfArchive> ParseBcfFiles(const Files& files, const std::string& source) {
  BcfArchive archive;
  const auto version = files.find("bcf.version");
  if (version == files.end()) return Error{source + " has no bcf.version: it is not a BCF archive"};
  pugi::xml_document doc;
  if (auto d = Parse(version->second, source + ": bcf.version", doc); !d) return d.error();
  const std::string id = doc.child("Version").attribute("VersionId").as_string();
  Result<BcfVersion> v = ParseBcfVersion(id);
  if (!v) return Error{source + ": " + v.error().message};
  archive.version = *v;
  for (const auto& [name, bytes] : files) {
    const std::size_t slash = name.find('/');
    if (slash == std::string::npos || name.substr(slash) != "/markup.bcf") continue;
    Result<BcfTopic> topic = ReadTopic(files, name.substr(0, slash));
    if (!topic) return Error{source + ": " + topic.error().message};
    archive.topics.push_back(std::move(*topic));
  }
  if (archive.topics.empty()) return Error{source + " holds no topic (no <folder>/markup.bcf)"};
  return archive;
}

}  // namespace plumbline::bcf_detail
