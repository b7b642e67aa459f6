// Flights over time in the window (issue 17 item 5): the left panel's Flights section — the
// timeline of the project's flights, Window states, the states' legend and the changes at the
// chosen flight — and the selected window in every flight under the ranked views ("then and
// now").
#include <algorithm>
#include <cstdio>
#include <optional>

#include <imgui.h>

#include "flight_view.hpp"
#include "panels.hpp"

namespace plumbline::app {
namespace {

ImVec4 Colour(const Rgb& rgb) { return ImVec4(rgb[0], rgb[1], rgb[2], 1.0f); }

// The flights on a line by date; the chosen one highlighted, an unregistered one disabled.
void Timeline(AppState& s, Controller& c) {
  const FlightsView& f = s.flights;
  const std::vector<float> at = TimelinePositions(f.flights);
  const float button_w = ImGui::CalcTextSize("0000-00-00").x + 2 * ImGui::GetStyle().FramePadding.x;
  const float width = std::max(ImGui::GetContentRegionAvail().x - button_w, 1.0f);
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float line_y = origin.y + ImGui::GetFrameHeight() / 2;
  ImGui::GetWindowDrawList()->AddLine(ImVec2(origin.x, line_y),
                                      ImVec2(origin.x + width + button_w, line_y),
                                      IM_COL32(150, 150, 160, 255), 2.0f);
  const float x0 = ImGui::GetCursorPosX();
  std::optional<std::int64_t> chosen;
  for (std::size_t i = 0; i < f.flights.size(); ++i) {
    const FlightSummary& flight = f.flights[i];
    if (i > 0) ImGui::SameLine();
    ImGui::SetCursorPosX(x0 + at[i] * width);
    ImGui::PushID(static_cast<int>(i));
    const bool is_chosen = flight.flight_id == f.chosen;
    if (is_chosen) ImGui::PushStyleColor(ImGuiCol_Button, ImVec4(0.9f, 0.45f, 0.0f, 1.0f));
    ImGui::BeginDisabled(!flight.registered || f.switching);
    const std::string label =
        flight.date.empty() ? "flight " + std::to_string(flight.flight_id) : flight.date;
    if (ImGui::Button(label.c_str(), ImVec2(button_w, 0))) chosen = flight.flight_id;
    ImGui::EndDisabled();
    if (is_chosen) ImGui::PopStyleColor();
    if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
      ImGui::SetTooltip("flight %lld: %d keyframes%s", static_cast<long long>(flight.flight_id),
                        flight.keyframes, flight.registered ? "" : ", not registered");
    ImGui::PopID();
  }
  if (chosen && *chosen != f.chosen) c.ChooseFlight(std::to_string(*chosen));
}

void StatesLegend() {
  for (const char* state : {"glazed", "frame", "opening", "not seen"}) {
    ImGui::TextColored(Colour(StateColor(state)), "#");
    ImGui::SameLine(0, 4);
    ImGui::TextUnformatted(state);
    if (std::string(state) != "not seen") ImGui::SameLine();
  }
}

void ChangesList(AppState& s, Controller& c) {
  const FlightsView& f = s.flights;
  if (f.changes.empty()) {
    ImGui::TextDisabled("no changes at %s since the flight before", f.chosen_date().c_str());
    return;
  }
  ImGui::Text("%zu changes at %s:", f.changes.size(), f.chosen_date().c_str());
  std::optional<std::size_t> chosen;
  for (std::size_t i = 0; i < f.changes.size(); ++i) {
    const WindowChange& change = f.changes[i];
    const std::string& element = change.element;
    char text[256];
    if (change.sized)
      std::snprintf(text, sizeof(text), "%s %+.0f x %+.0f cm: %s##%zu", change.to.c_str(),
                    100 * change.width_change_m, 100 * change.height_change_m, element.c_str(), i);
    else
      std::snprintf(text, sizeof(text), "%s -> %s: %s##%zu", change.from.c_str(), change.to.c_str(),
                    element.c_str(), i);
    const bool selected = s.has_selection && s.selection.element_name == element;
    if (ImGui::Selectable(text, selected)) chosen = i;
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s\nbest photo: %s", element.c_str(), change.image.c_str());
  }
  if (chosen) c.ChooseChange(*chosen);
}

}  // namespace

void DrawFlightsSection(AppState& s, Controller& c) {
  FlightsView& f = s.flights;
  if (!s.db) {
    ImGui::TextDisabled("(no project)");
    return;
  }
  if (f.flights.size() < 2) {
    ImGui::TextDisabled("one flight%s; plumbline add-flight adds the next",
                        f.flights.empty() || f.flights[0].date.empty()
                            ? ""
                            : (" (" + f.flights[0].date + ")").c_str());
    return;
  }
  Timeline(s, c);
  if (f.switching) ImGui::TextDisabled("opening flight ...");
  if (f.states_running) {
    char text[64];
    std::snprintf(text, sizeof(text), "flight %d/%d", std::min(f.states_done + 1, f.states_total),
                  f.states_total);
    ImGui::ProgressBar(f.states_total ? static_cast<float>(f.states_done) / f.states_total : 0,
                       ImVec2(-1, 0), text);
  } else if (ImGui::Button(f.states.empty() ? "Window states" : "Window states again")) {
    c.ComputeWindowStates();
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("each window's state in every flight, from its images (plumbline history)");
  if (f.states.empty()) return;
  bool states = s.layers.states;
  if (ImGui::Checkbox("colour by state", &states)) c.SetLayer(&Layers::states, states);
  StatesLegend();
  ChangesList(s, c);
}

void DrawThenAndNow(AppState& s, Controller& c,
                    const std::vector<std::unique_ptr<GlTexture>>& textures, float thumb_h) {
  const FlightsView& f = s.flights;
  if (f.then_and_now.empty()) return;
  std::optional<std::int64_t> chosen;
  for (std::size_t i = 0; i < f.then_and_now.size(); ++i) {
    const FlightThumbnail& t = f.then_and_now[i];
    const float aspect =
        t.ready && t.height > 0 ? static_cast<float>(t.width) / t.height : 16.0f / 9.0f;
    const ImVec2 size(thumb_h * aspect, thumb_h);
    if (i > 0) ImGui::SameLine();
    ImGui::BeginGroup();
    ImGui::PushID(1000 + static_cast<int>(i));
    bool clicked = false;
    if (t.ready && i < textures.size() && textures[i]) {
      clicked = ImGui::ImageButton(textures[i]->imgui_id(), size, ImVec2(0, 0), ImVec2(1, 1), 2);
      if (t.flight_id == f.chosen)
        ImGui::GetWindowDrawList()->AddRect(ImGui::GetItemRectMin(), ImGui::GetItemRectMax(),
                                            IM_COL32(255, 128, 0, 255), 0.0f, 0, 3.0f);
    } else {
      clicked = ImGui::Button(t.error.empty() ? "loading" : "no view", size);
      if (!t.error.empty() && ImGui::IsItemHovered()) ImGui::SetTooltip("%s", t.error.c_str());
    }
    if (clicked && t.flight_id != f.chosen) chosen = t.flight_id;
    ImGui::Text(
        "%s", t.date.empty() ? ("flight " + std::to_string(t.flight_id)).c_str() : t.date.c_str());
    if (!t.state.empty())
      ImGui::TextColored(Colour(StateColor(t.state)), "%s", t.state.c_str());
    else
      ImGui::Text("kf %lld%s", static_cast<long long>(t.keyframe), t.whole ? " whole" : "");
    ImGui::PopID();
    ImGui::EndGroup();
  }
  // The chosen flight's ranked views follow, after a divider.
  ImGui::SameLine();
  ImGui::TextDisabled("|");
  ImGui::SameLine();
  if (chosen) c.ChooseFlight(std::to_string(*chosen));
}

}  // namespace plumbline::app
