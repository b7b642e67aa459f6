// The three BCF-XML files, element by element in the order the buildingSMART schemas require
// (../shared/data/bcf/2.1 and 3.0); tests validate the output against them with xmllint.
#include <cmath>
#include <cstdio>
#include <sstream>

#include <pugixml.hpp>

#include "plumbline/bcf/bcf.hpp"

namespace plumbline {
namespace {

std::string Save(const pugi::xml_document& doc) {
  std::ostringstream out;
  doc.save(out, "  ", pugi::format_default, pugi::encoding_utf8);
  return out.str();
}

pugi::xml_node Root(pugi::xml_document& doc, const char* name) {
  pugi::xml_node decl = doc.prepend_child(pugi::node_declaration);
  decl.append_attribute("version") = "1.0";
  decl.append_attribute("encoding") = "UTF-8";
  pugi::xml_node root = doc.append_child(name);
  root.append_attribute("xmlns:xsi") = "http://www.w3.org/2001/XMLSchema-instance";
  root.append_attribute("xmlns:xsd") = "http://www.w3.org/2001/XMLSchema";
  return root;
}

void Text(pugi::xml_node parent, const char* name, const std::string& text) {
  parent.append_child(name).text().set(text.c_str());
}

// Shortest text that reads back as the same double (xs:double).
std::string Number(double value) {
  char buf[32];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, value);
    if (std::strtod(buf, nullptr) == value) break;
  }
  return buf;
}

void Xyz(pugi::xml_node parent, const char* name, const Eigen::Vector3d& v) {
  pugi::xml_node node = parent.append_child(name);
  Text(node, "X", Number(v.x()));
  Text(node, "Y", Number(v.y()));
  Text(node, "Z", Number(v.z()));
}

void Header(pugi::xml_node markup, const BcfTopic& topic, BcfVersion version) {
  if (topic.ifc_file.empty()) return;
  pugi::xml_node header = markup.append_child("Header");
  pugi::xml_node files = version == BcfVersion::k2_1 ? header : header.append_child("Files");
  pugi::xml_node file = files.append_child("File");
  if (!topic.ifc_project.empty()) file.append_attribute("IfcProject") = topic.ifc_project.c_str();
  file.append_attribute(version == BcfVersion::k2_1 ? "isExternal" : "IsExternal") = true;
  Text(file, "Filename", topic.ifc_file);
}

void ViewpointRefs(pugi::xml_node parent, const BcfTopic& topic, BcfVersion version) {
  for (const BcfViewpoint& v : topic.viewpoints) {
    pugi::xml_node ref =
        parent.append_child(version == BcfVersion::k2_1 ? "Viewpoints" : "ViewPoint");
    ref.append_attribute("Guid") = v.guid.c_str();
    Text(ref, "Viewpoint", v.file);
    if (!v.snapshot_file.empty()) Text(ref, "Snapshot", v.snapshot_file);
  }
}

// Selection and Visibility read alike in 2.1 and 3.0.
void Components(pugi::xml_node info, const BcfViewpoint& v) {
  pugi::xml_node components = info.append_child("Components");
  if (!v.selection.empty()) {
    pugi::xml_node selection = components.append_child("Selection");
    for (const std::string& guid : v.selection)
      selection.append_child("Component").append_attribute("IfcGuid") = guid.c_str();
  }
  components.append_child("Visibility").append_attribute("DefaultVisibility") =
      v.default_visibility;
}

}  // namespace

const char* BcfVersionName(BcfVersion version) {
  return version == BcfVersion::k2_1 ? "2.1" : "3.0";
}

Result<BcfVersion> ParseBcfVersion(const std::string& text) {
  if (text == "2.1") return BcfVersion::k2_1;
  if (text == "3.0" || text == "3") return BcfVersion::k3_0;
  return Error{"BCF version '" + text + "' is not supported (2.1 or 3.0)"};
}

std::string VersionXml(BcfVersion version) {
  pugi::xml_document doc;
  pugi::xml_node root = Root(doc, "Version");
  root.append_attribute("VersionId") = BcfVersionName(version);
  if (version == BcfVersion::k2_1) Text(root, "DetailedVersion", "2.1");
  return Save(doc);
}

std::string MarkupXml(const BcfTopic& topic, BcfVersion version) {
  pugi::xml_document doc;
  pugi::xml_node markup = Root(doc, "Markup");
  Header(markup, topic, version);
  pugi::xml_node t = markup.append_child("Topic");
  t.append_attribute("Guid") = topic.guid.c_str();
  t.append_attribute("TopicType") = topic.topic_type.c_str();
  t.append_attribute("TopicStatus") = topic.topic_status.c_str();
  Text(t, "Title", topic.title);
  if (version == BcfVersion::k2_1) {
    for (const std::string& label : topic.labels) Text(t, "Labels", label);
  } else if (!topic.labels.empty()) {
    pugi::xml_node labels = t.append_child("Labels");
    for (const std::string& label : topic.labels) Text(labels, "Label", label);
  }
  Text(t, "CreationDate", topic.creation_date);
  Text(t, "CreationAuthor", topic.creation_author);
  if (!topic.description.empty()) Text(t, "Description", topic.description);
  // 2.1 lists the viewpoints after the topic, 3.0 inside it.
  if (version == BcfVersion::k2_1)
    ViewpointRefs(markup, topic, version);
  else if (!topic.viewpoints.empty())
    ViewpointRefs(t.append_child("Viewpoints"), topic, version);
  return Save(doc);
}

std::string ViewpointXml(const BcfViewpoint& v, BcfVersion version) {
  pugi::xml_document doc;
  pugi::xml_node info = Root(doc, "VisualizationInfo");
  info.append_attribute("Guid") = v.guid.c_str();
  Components(info, v);
  if (v.camera) {
    pugi::xml_node camera = info.append_child("PerspectiveCamera");
    Xyz(camera, "CameraViewPoint", v.camera->viewpoint);
    Xyz(camera, "CameraDirection", v.camera->direction);
    Xyz(camera, "CameraUpVector", v.camera->up);
    Text(camera, "FieldOfView", Number(v.camera->field_of_view_deg));
    if (version == BcfVersion::k3_0) Text(camera, "AspectRatio", Number(v.camera->aspect_ratio));
  }
  return Save(doc);
}

}  // namespace plumbline
