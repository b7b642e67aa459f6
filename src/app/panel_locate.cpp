// The Locate prompt (issue 12 item 3): a project whose model or images folder is not where it
// says does not open; this window says which input and where it was looked for, and offers
// Locate... (the folder browser) for each. The chosen input is checked by the Controller's Relink.
#include <imgui.h>

#include <algorithm>
#include <cfloat>
#include <filesystem>

#include "panels.hpp"

namespace plumbline::app {
namespace {

const ImVec4 kRed(1.0f, 0.45f, 0.45f, 1.0f);

}  // namespace

void DrawLocatePrompt(AppState& s, Controller& c, const Layout& layout) {
  LocatePrompt& l = s.dialogs.locate;
  if (!l.open) return;
  const ScreenRect& v = layout.view3d;
  const float width = std::clamp(v.width - 20, 560.0f, 760.0f);
  ImGui::SetNextWindowPos(ImVec2(std::max(v.x + 0.5f * (v.width - width), 10.0f), v.y + 110),
                          ImGuiCond_Appearing);
  // A fixed width, the height of what it shows: long paths wrap.
  ImGui::SetNextWindowSizeConstraints(ImVec2(width, 0), ImVec2(width, FLT_MAX));
  bool open = true;
  if (!ImGui::Begin("Project inputs not found", &open,
                    ImGuiWindowFlags_NoCollapse | ImGuiWindowFlags_NoSavedSettings |
                        ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::End();
    if (!open) c.CloseLocate();
    return;
  }
  ImGui::PushTextWrapPos(width - 20);
  ImGui::TextUnformatted(l.project.c_str());
  ImGui::TextUnformatted(
      "did not open: what it needs is not where it says (moved, renamed, or another disk). "
      "Locate each one; it is checked to be the same model / the same images, then the "
      "project is saved with the new place and opened.");
  ImGui::PopTextWrapPos();
  ImGui::Spacing();
  const FileBrowser& b = s.dialogs.browser;
  for (const MissingInput& m : l.missing) {
    const bool model = m.input == "model";
    const BrowseField field = model ? BrowseField::kLocateModel : BrowseField::kLocateImages;
    ImGui::PushID(m.input.c_str());
    ImGui::AlignTextToFramePadding();
    ImGui::TextColored(kRed, "%s not found", model ? "The CAD model" : "The images folder");
    ImGui::SameLine();
    ImGui::BeginDisabled(l.relinking);
    // The browser starts where the input was; OpenBrowser walks up to a folder that exists.
    if (ImGui::Button("Locate...")) c.Browse(field, m.path);
    ImGui::EndDisabled();
    ImGui::TextDisabled("looked for");
    ImGui::SameLine();
    ImGui::PushTextWrapPos(width - 20);
    ImGui::TextUnformatted(m.path.c_str());
    ImGui::PopTextWrapPos();
    ImGui::PopID();
    if (b.open && b.field == field) DrawFileBrowser(s, c, 200);
  }
  if (l.relinking) ImGui::TextDisabled("checking ...");
  if (!l.error.empty()) {
    ImGui::PushTextWrapPos(width - 20);
    ImGui::TextColored(kRed, "%s", l.error.c_str());
    ImGui::PopTextWrapPos();
  }
  if (ImGui::Button("Not now")) c.CloseLocate();
  ImGui::End();
  if (!open) c.CloseLocate();
}

}  // namespace plumbline::app
