#include <algorithm>
#include <cstdio>

#include <imgui.h>

#include "panels.hpp"

namespace plumbline::app {

void DrawViewStrip(AppState& s, Controller& c, const Layout& layout,
                   const std::vector<std::unique_ptr<GlTexture>>& textures,
                   const std::vector<std::unique_ptr<GlTexture>>& flight_textures) {
  ImGui::SetNextWindowPos(ImVec2(layout.strip.x, layout.strip.y));
  ImGui::SetNextWindowSize(ImVec2(layout.strip.width, layout.strip.height));
  ImGui::Begin("Ranked views", nullptr, FixedPanelFlags() | ImGuiWindowFlags_HorizontalScrollbar);
  if (!s.has_selection) {
    ImGui::TextDisabled("The views of the selected element appear here, best first.");
    ImGui::End();
    return;
  }
  if (s.selection.views.empty()) {
    ImGui::TextDisabled("No keyframe shows the whole or part of %s.",
                        s.selection.element_name.c_str());
  }
  const float text_h = ImGui::GetTextLineHeightWithSpacing();
  const float thumb_h = std::max(ImGui::GetContentRegionAvail().y - 2 * text_h - 8, 24.0f);
  // With several flights the window in each comes first ("then and now"), then this flight's.
  DrawThenAndNow(s, c, flight_textures, thumb_h);
  for (std::size_t i = 0; i < s.selection.views.size(); ++i) {
    const RankedView& v = s.selection.views[i];
    const Thumbnail& t = s.thumbnails[i];
    const bool shown = t.keyframe_index == s.shown.index;
    const float aspect =
        t.ready && t.height > 0 ? static_cast<float>(t.width) / t.height : 16.0f / 9.0f;
    const ImVec2 size(thumb_h * aspect, thumb_h);
    if (i > 0 || !s.flights.then_and_now.empty()) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::PushID(static_cast<int>(i));
    bool clicked = false;
    if (t.ready && i < textures.size() && textures[i]) {
      clicked = ImGui::ImageButton(textures[i]->imgui_id(), size, ImVec2(0, 0), ImVec2(1, 1), 2);
      // The view in the image panel gets a frame in the highlight colour.
      if (shown)
        ImGui::GetWindowDrawList()->AddRect(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(),
                                            IM_COL32(255, 128, 0, 255), 0.0f, 0, 3.0f);
    } else {
      clicked = ImGui::Button(t.error.empty() ? "loading" : "no image", size);
      if (!t.error.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", t.error.c_str());
    }
    if (clicked) c.ShowKeyframe(t.keyframe_index);
    ImGui::Text("#%zu kf %lld%s", i + 1, static_cast<long long>(v.keyframe),
                v.whole ? " whole" : "");
    ImGui::Text("%.0f px/m %.0f deg %.0f%%", v.pixels_per_metre, v.viewing_angle_deg,
                100 * v.visible_fraction);
    ImGui::PopID();
    ImGui::EndGroup();
  }
  ImGui::End();
}

}  // namespace plumbline::app
