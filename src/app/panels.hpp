// The ImGui panels around the 3D view, one file each (shared/STYLE.md: UI code balloons first).
// Each reads the AppState and calls the Controller; positions come from the Layout every frame.
#pragma once

#include <memory>
#include <vector>

#include "app_state.hpp"
#include "controller.hpp"
#include "gl_texture.hpp"
#include "layout.hpp"

namespace plumbline::app {

// Fixed panels: no moving, resizing, collapsing or saved settings.
int FixedPanelFlags();

// Left: the File menu (New project, Open recent, Save), project (open, save), mode, layers,
// element search, selection, measurement list.
void DrawLeftPanel(AppState& state, Controller& controller, const Layout& layout);
// Right: the shown keyframe with zoom/pan, overlays (outline, measurements, detected windows),
// the magnifier.
void DrawImagePanel(AppState& state, Controller& controller, const Layout& layout,
                    const GlTexture* shown_image);
// Under the 3D view: thumbnails of the ranked views; a click shows that view. After them, with
// several flights, the window's best view in each flight (DrawThenAndNow).
void DrawViewStrip(AppState& state, Controller& controller, const Layout& layout,
                   const std::vector<std::unique_ptr<GlTexture>>& thumbnails,
                   const std::vector<std::unique_ptr<GlTexture>>& flight_thumbnails);
// Bottom: what happened last, what runs in the background, frame time, unsaved changes.
void DrawStatusBar(const AppState& state, const Controller& controller, const Layout& layout);
// Over the 3D view while there are errors the engineer has not dismissed.
void DrawErrorBanner(AppState& state, const Layout& layout);
// The registration wizard (panel_register.cpp): its section of the left panel, and the clicked
// model corners drawn over the 3D view.
void DrawRegistrationSection(AppState& state, Controller& controller);
void DrawWizardModelMarkers(const AppState& state);
// The inspection region and its texturing (panel_region.cpp): the left panel's Region section,
// and the texturing progress and fly-through speed at the start of the status bar.
void DrawRegionSection(AppState& state, Controller& controller);
void DrawRegionStatus(const AppState& state);
// File > New project, the Locate prompt and the folder browser both use (issue 12 item 3;
// panel_new_project.cpp, panel_locate.cpp, panel_browser.cpp). DrawProjectStatus: the Create
// run's stage and done/total at the start of the status bar.
void DrawNewProjectWindow(AppState& state, Controller& controller, const Layout& layout);
void DrawLocatePrompt(AppState& state, Controller& controller, const Layout& layout);
void DrawFileBrowser(AppState& state, Controller& controller, float list_height);
void DrawProjectStatus(const AppState& state);
// Findings (issue 14; panel_inspect.cpp, panel_bcf.cpp, panel_elements.cpp): the left panel's
// Inspection section (Inspect all, the legend, Export BCF and Report), a selected window's
// figures, the deviation legend over the 3D view, the progress in the status bar; the BCF
// section (topics of a file read back) and File > Open...'s window; the element browser.
void DrawInspectSection(AppState& state, Controller& controller);
void DrawSelectedWindowFigures(const AppState& state);
void DrawInspectionLegend(const AppState& state, const Layout& layout);
void DrawInspectStatus(const AppState& state);
void DrawBcfSection(AppState& state, Controller& controller);
void DrawOpenWindow(AppState& state, Controller& controller, const Layout& layout);
void DrawElementBrowser(AppState& state, Controller& controller);
// Flights over time (issue 17 item 5; panel_flights.cpp): the left panel's Flights section (the
// timeline, Window states, the changes at the chosen flight) and "then and now" in the strip,
// thumbnails `thumb_h` high; a click on another flight's thumbnail chooses that flight.
void DrawFlightsSection(AppState& state, Controller& controller);
void DrawThenAndNow(AppState& state, Controller& controller,
                    const std::vector<std::unique_ptr<GlTexture>>& textures, float thumb_h);

}  // namespace plumbline::app
