// The folder browser drawn inside the New project window or the Locate prompt (file_browser.hpp):
// the folder shown, what it is, the entries (folders first, then the files the field takes),
// Choose and Close. Every click goes to the Controller.
#include <imgui.h>

#include <optional>
#include <string>

#include "panels.hpp"

namespace plumbline::app {
namespace {

const ImVec4 kFolder(0.55f, 0.78f, 1.0f, 1.0f);
const ImVec4 kRed(1.0f, 0.45f, 0.45f, 1.0f);

const char* WhatItChooses(BrowseField f) {
  switch (f) {
    case BrowseField::kModel:
    case BrowseField::kLocateModel:
      return "the CAD model (.ifc .glb .gltf .obj .fbx .dae .ply)";
    case BrowseField::kImages:
    case BrowseField::kLocateImages:
      return "the images folder";
    case BrowseField::kMap:
      return "the map (a COLMAP or plumbline map folder, .msg, .json)";
    case BrowseField::kProject:
      return "where to save the project (.plumbline)";
    case BrowseField::kOpen:
      return "a project (.plumbline) or BCF (.bcfzip, or a folder holding bcf.version)";
  }
  return "";
}

const char* ChooseLabel(const FileBrowser& b) {
  if (!b.selected.empty()) return "Choose";
  if (FieldTakesFolder(b.field)) return "Choose this folder";
  if (b.field == BrowseField::kProject) return "Save in this folder";
  if (b.field == BrowseField::kOpen) return "Open this BCF folder";
  return "Choose";
}

}  // namespace

void DrawFileBrowser(AppState& s, Controller& c, float list_height) {
  FileBrowser& b = s.dialogs.browser;
  ImGui::PushID("browser");
  ImGui::Separator();
  ImGui::Text("Choose %s", WhatItChooses(b.field));
  ImGui::TextDisabled("in");
  ImGui::SameLine();
  ImGui::TextWrapped("%s", b.folder.c_str());
  if (!b.error.empty()) {
    ImGui::TextColored(kRed, "%s", b.error.c_str());
  } else if (!b.note.empty()) {
    ImGui::TextDisabled("%s", b.note.c_str());
  }
  std::optional<std::string> click, double_click;
  ImGui::BeginChild("##entries", ImVec2(0, list_height), true);
  ImGuiListClipper clipper;
  clipper.Begin(static_cast<int>(b.entries.size()));
  while (clipper.Step()) {
    for (int i = clipper.DisplayStart; i < clipper.DisplayEnd; ++i) {
      const BrowserEntry& e = b.entries[i];
      if (!e.folder && !e.pickable) {  // listed to show what the folder holds
        ImGui::TextDisabled("   %s", e.name.c_str());
        continue;
      }
      const std::string label =
          (e.folder ? (e.name == ".." ? std::string("..  (up)") : e.name + "/") : e.name) + "##" +
          std::to_string(i);
      if (e.folder) ImGui::PushStyleColor(ImGuiCol_Text, kFolder);
      if (ImGui::Selectable(label.c_str(), !e.folder && b.selected == e.name,
                            ImGuiSelectableFlags_AllowDoubleClick)) {
        if (ImGui::IsMouseDoubleClicked(0)) {
          if (e.name == b.last_clicked) double_click = e.name;
        } else {
          click = e.name;
        }
      }
      if (e.folder) ImGui::PopStyleColor();
    }
  }
  ImGui::EndChild();
  // After the list is drawn: a click may list another folder.
  if (double_click) {
    c.BrowserDoubleClick(*double_click);
  } else if (click) {
    b.last_clicked = *click;
    c.BrowserClick(*click);
  }
  const bool can_choose = BrowserChoose(b).has_value();
  ImGui::BeginDisabled(!can_choose);
  if (ImGui::Button(ChooseLabel(b))) c.BrowserChoose();
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Close browser")) c.CloseBrowser();
  if (!b.selected.empty()) {
    ImGui::SameLine();
    ImGui::TextDisabled("%s", b.selected.c_str());
  }
  ImGui::Separator();
  ImGui::PopID();
}

}  // namespace plumbline::app
