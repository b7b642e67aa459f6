// BCF read back (issue 14 item 2): the BCF section of the left panel (the topics of the open
// .bcfzip or BCF folder, what choosing one did) and the File > Open... window with the folder
// browser (file_browser.hpp, field "open").
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <filesystem>

#include "panels.hpp"

namespace plumbline::app {
namespace {

const ImVec4 kNote(1.0f, 0.85f, 0.45f, 1.0f);

// The browser starts at the open project's folder, else the working folder.
std::string OpenStart(const AppState& s) {
  if (!s.bcf.path.empty()) return std::filesystem::path(s.bcf.path).parent_path().string();
  return s.project_path;
}

void TopicList(const AppState& s, Controller& c) {
  const BcfArchive& a = *s.bcf.archive;
  const float rows = static_cast<float>(std::min<std::size_t>(a.topics.size(), 6));
  ImGui::BeginChild("##topics", ImVec2(0, rows * ImGui::GetTextLineHeightWithSpacing() + 8), true);
  int chosen = -1;
  for (std::size_t i = 0; i < a.topics.size(); ++i) {
    const BcfTopic& t = a.topics[i];
    const std::string label = std::to_string(i) + "  " + t.title + "##" + t.guid;
    if (ImGui::Selectable(label.c_str(), s.bcf.chosen == static_cast<int>(i)))
      chosen = static_cast<int>(i);
    if (ImGui::IsItemHovered() && !t.description.empty())
      ImGui::SetTooltip("%s", t.description.c_str());
  }
  ImGui::EndChild();
  if (chosen >= 0) c.ChooseBcfTopic(chosen);
}

void ChosenTopic(const AppState& s) {
  const BcfView& b = s.bcf;
  if (b.chosen < 0) {
    ImGui::TextDisabled("Choose a topic: its element, camera and photos.");
    return;
  }
  const BcfTopic& t = b.archive->topics[b.chosen];
  ImGui::TextDisabled("%s, %s; %s %s", t.topic_type.c_str(), t.topic_status.c_str(),
                      t.creation_author.c_str(), t.creation_date.c_str());
  if (!b.selected_guid.empty()) ImGui::Text("selected by IfcGuid %s", b.selected_guid.c_str());
  if (!b.message.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kNote);
    ImGui::TextWrapped("%s", b.message.c_str());
    ImGui::PopStyleColor();
  }
}

}  // namespace

void DrawBcfSection(AppState& s, Controller& c) {
  const BcfView& b = s.bcf;
  if (ImGui::Button("Open BCF...")) c.Browse(BrowseField::kOpen, OpenStart(s));
  ImGui::SameLine();
  ImGui::BeginDisabled(!b.archive);
  if (ImGui::Button("Close BCF")) c.CloseBcf();
  ImGui::EndDisabled();
  if (b.opening) ImGui::TextDisabled("reading %s ...", b.opening_path.c_str());
  if (!b.archive) {
    if (!b.opening) ImGui::TextDisabled("A .bcfzip or BCF folder (or drop one on the window).");
    return;
  }
  ImGui::TextWrapped("%s", b.path.c_str());
  ImGui::TextDisabled("BCF %s, %zu topics", BcfVersionName(b.archive->version),
                      b.archive->topics.size());
  TopicList(s, c);
  ChosenTopic(s);
}

void DrawOpenWindow(AppState& s, Controller& c, const Layout& layout) {
  const FileBrowser& b = s.dialogs.browser;
  if (!b.open || b.field != BrowseField::kOpen) return;
  const ScreenRect& v = layout.view3d;
  const float width = std::clamp(v.width - 20, 480.0f, 700.0f);
  ImGui::SetNextWindowPos(ImVec2(std::max(v.x + 0.5f * (v.width - width), 10.0f), v.y + 60),
                          ImGuiCond_Appearing);
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0), ImVec2(width, FLT_MAX));
  bool open = true;
  if (ImGui::Begin("Open", &open,
                   ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                       ImGuiWindowFlags_AlwaysAutoResize))
    DrawFileBrowser(s, c, 280);
  ImGui::End();
  if (!open) c.CloseBrowser();
}

}  // namespace plumbline::app
