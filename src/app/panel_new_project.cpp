// File > New project (issue 12 item 3): the CAD model, the images folder, the map or "build the
// map with COLMAP", where to save; each field with its folder browser; Create (with progress and
// Cancel while it runs); the recent projects. Every button calls the Controller.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>

#include "panels.hpp"

namespace plumbline::app {
namespace {

const ImVec4 kRed(1.0f, 0.45f, 0.45f, 1.0f);
constexpr float kLabelWidth = 90;

// One path field: label, text, and "..." opening its browser at what the field holds.
void PathField(AppState& s, Controller& c, const char* label, const char* hint, std::string* value,
               BrowseField field) {
  ImGui::PushID(label);
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted(label);
  ImGui::SameLine(kLabelWidth);
  ImGui::SetNextItemWidth(-40);
  ImGui::InputTextWithHint("##path", hint, value);
  ImGui::SameLine();
  const FileBrowser& b = s.dialogs.browser;
  const bool browsing = b.open && b.field == field;
  if (ImGui::Button(browsing ? "v" : "...")) {
    if (browsing) {
      c.CloseBrowser();
    } else {
      c.Browse(field, *value);
    }
  }
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Browse");
  ImGui::PopID();
  if (browsing) DrawFileBrowser(s, c, 170);
}

// "COLMAP extract 3/8", or the stage alone when it does not count.
std::string StageText(const NewProjectDialog& n) {
  if (n.total <= 0) return n.stage;
  return n.stage + " " + std::to_string(n.done) + "/" + std::to_string(n.total);
}

void Progress(const NewProjectDialog& n) {
  const std::string overlay = StageText(n);
  // No fraction from a stage that does not count (loading, saving): the bar sweeps.
  const float fraction = n.total > 0 ? static_cast<float>(n.done) / n.total
                                     : static_cast<float>(std::fmod(ImGui::GetTime(), 1.0));
  ImGui::ProgressBar(fraction, ImVec2(-1, 0), overlay.c_str());
}

// The file name first (paths are long), its folder greyed after it; a missing one greyed whole.
void RecentList(AppState& s, Controller& c) {
  const std::vector<RecentProject>& recent = s.dialogs.recent;
  if (recent.empty()) {
    ImGui::TextDisabled("(none yet)");
    return;
  }
  std::optional<std::size_t> open;
  for (std::size_t i = 0; i < recent.size(); ++i) {
    const std::filesystem::path p(recent[i].path);
    const std::string name = p.filename().string();
    ImGui::PushID(static_cast<int>(i));
    if (recent[i].exists) {
      if (ImGui::Selectable(name.c_str(), false, 0, ImVec2(ImGui::CalcTextSize(name.c_str()).x, 0)))
        open = i;
    } else {
      ImGui::TextDisabled("%s (missing)", name.c_str());
    }
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", recent[i].path.c_str());
    ImGui::SameLine();
    ImGui::TextDisabled("%s", p.parent_path().string().c_str());
    ImGui::PopID();
  }
  if (open) c.OpenRecent(*open);
}

}  // namespace

void DrawNewProjectWindow(AppState& s, Controller& c, const Layout& layout) {
  NewProjectDialog& n = s.dialogs.new_project;
  if (!n.open) return;
  const ScreenRect& v = layout.view3d;
  const float width = std::clamp(v.width - 20, 560.0f, 760.0f);
  // Under the error banner's first lines, so that both are seen.
  const float top = v.y + 110;
  ImGui::SetNextWindowPos(ImVec2(std::max(v.x + 0.5f * (v.width - width), 10.0f), top),
                          ImGuiCond_Appearing);
  // A fixed width, the height of what it shows (the browser, an error): long paths wrap or clip.
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0), ImVec2(width, FLT_MAX));
  bool open = true;
  if (!ImGui::Begin("New project", &open,
                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                        ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    if (!open) c.CloseNewProject();
    return;
  }
  NewProjectForm& f = n.form;
  ImGui::TextWrapped(
      "A project from your own files: the CAD model, the photos and their map. "
      "Everything is checked before the project is written; then the registration wizard opens.");
  ImGui::Spacing();
  ImGui::BeginDisabled(n.creating);
  PathField(s, c, "CAD model", "model file: .ifc .glb .gltf .obj .fbx .dae .ply", &f.model,
            BrowseField::kModel);
  PathField(s, c, "Images", "folder of the photos / keyframes", &f.images, BrowseField::kImages);
  ImGui::BeginDisabled(f.use_colmap);
  PathField(s, c, "Map", "COLMAP folder, .msg, .json or plumbline map folder", &f.map,
            BrowseField::kMap);
  ImGui::EndDisabled();
  ImGui::SetCursorPosX(kLabelWidth);
  ImGui::Checkbox("build the map with COLMAP", &f.use_colmap);
  if (f.use_colmap) {
    ImGui::SetCursorPosX(kLabelWidth);
    const std::string folder = f.project.empty()
                                   ? std::string("<project name>.colmap/ beside the project")
                                   : ColmapFolderFor(f.project).string() + "/";
    ImGui::PushStyleColor(ImGuiCol_Text, ImGui::GetStyle().Colors[ImGuiCol_TextDisabled]);
    ImGui::TextWrapped("into %s (reused when its map.json is there)", folder.c_str());
    ImGui::PopStyleColor();
  }
  PathField(s, c, "Save as", "project file, e.g. site.plumbline", &f.project,
            BrowseField::kProject);
  ImGui::EndDisabled();
  ImGui::Spacing();
  if (!n.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, kRed);
    ImGui::TextWrapped("%s", n.error.c_str());
    ImGui::PopStyleColor();
  }
  ImGui::BeginDisabled(n.creating);
  if (ImGui::Button("Create")) c.CreateProject();
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (n.creating) {
    ImGui::BeginDisabled(n.cancelling);
    if (ImGui::Button(n.cancelling ? "Cancelling ..." : "Cancel")) c.CancelCreateProject();
    ImGui::EndDisabled();
    Progress(n);
  } else if (ImGui::Button("Close")) {
    c.CloseNewProject();
  }
  ImGui::Spacing();
  ImGui::Separator();
  ImGui::TextUnformatted("Recent projects");
  RecentList(s, c);
  ImGui::End();
  if (!open) c.CloseNewProject();
}

void DrawProjectStatus(const AppState& s) {
  const NewProjectDialog& n = s.dialogs.new_project;
  if (!n.creating) return;
  const std::string overlay = StageText(n);
  const float fraction = n.total > 0 ? static_cast<float>(n.done) / n.total : 0.0f;
  ImGui::ProgressBar(fraction, ImVec2(200, 0), overlay.c_str());
  ImGui::SameLine();
  ImGui::Text("new project %.1f s", n.seconds);
  ImGui::SameLine();
  ImGui::TextDisabled("|");
  ImGui::SameLine();
}

}  // namespace plumbline::app
