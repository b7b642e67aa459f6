// Everything the workstation shows and the engineer has done, as plain data in one struct
// (shared/STYLE.md, "The viewer"): panels read it and ask the Controller to change it; GPU
// resources live in the painters (App), background work in the Controller's jobs.
#pragma once

#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "element_browser.hpp"
#include "flights_state.hpp"
#include "fly_camera.hpp"
#include "frame_timer.hpp"
#include "inspection_state.hpp"
#include "plumbline/metric/window_detector.hpp"
#include "plumbline/project/project.hpp"
#include "plumbline/spatial/query.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "project_dialogs_state.hpp"
#include "region_select.hpp"
#include "texturing_state.hpp"
#include "view_camera.hpp"
#include "wizard_state.hpp"

namespace plumbline::app {

// What a click means. kInspect: a click on the model queries it (paper section 5.4), a click on
// the image only pans. kMeasure: clicks on the image place measurement points (section 5.5). The
// registration wizard (issue 6 item 2, section 5.1) adds kRegister here and its own panel; panels
// and the input handlers switch on the mode.
// kRegister: clicks on the model and on the image place the registration wizard's corners.
enum class Mode { kInspect, kMeasure, kRegister };
const char* ModeName(Mode mode);

struct Layers {
  bool points = true;        // project().point_in_cad
  bool frustums = true;      // keyframe cameras
  bool edges = true;         // element edges on the model
  bool outline = true;       // the selected element's outline on the image
  bool windows = false;      // detected windows on the image (metric/window_detector.hpp)
  bool corner_snap = false;  // snap image clicks to a corner (corner_snap_hook.hpp)
  bool deviation = true;     // windows coloured by deviation after Inspect all
  bool states = false;  // windows coloured by their state in the chosen flight (over deviation)
  // Level of detail for the map: at most this many points are drawn, an even subsample (the
  // points are uploaded in a shuffled order and the first ones drawn); 0 draws every point. On
  // llvmpipe the 395k points of the large preset cost most of a frame (docs/scale.md).
  int point_budget = 100000;
  // While the orbit camera moves, the 3D view is drawn at 1/motion_divisor of its resolution and
  // scaled up, with a quarter of the map points; a still view is drawn at full resolution. On
  // llvmpipe the large preset's orbit went from 87.5 to 48.4 ms a frame (median; docs/scale.md).
  // 1: always full resolution (--full-resolution).
  int motion_divisor = 2;
};

// How many of `total` map points are drawn under a point budget (0: no budget).
inline std::size_t MapPointsDrawn(std::size_t total, int budget) {
  return budget > 0 ? std::min(total, static_cast<std::size_t>(budget)) : total;
}

// The divisor of the 3D view's resolution this frame (Layers::motion_divisor while moving).
inline int ViewDivisor(bool view_moving, const Layers& layers) {
  return view_moving ? std::max(1, layers.motion_divisor) : 1;
}

// The keyframe shown in the image panel.
struct ShownKeyframe {
  int index = -1;  // into project().map.keyframes; -1 = none
  std::string image_path;
  bool loading = false;
  bool loaded = false;  // the texture holds this keyframe's image
  std::string error;    // why it could not be shown
  int width = 0, height = 0;
  bool windows_running = false;
  bool windows_done = false;
  std::vector<DetectedWindow> windows;  // distorted pixels
};

// The mapping between the image panel and image pixels, set by the panel each frame.
// screen = origin + (pixel + 0.5) * zoom  (pixel centres at integers, camera.hpp).
struct ImageView {
  float zoom = 0;                   // screen px per image px; 0 = fit next frame
  Eigen::Vector2d centre_px{0, 0};  // image point at the area's centre
  ScreenRect area;                  // where the image is drawn
  Eigen::Vector2d origin{0, 0};     // screen position of the image's top-left edge
  bool hovered = false;
  Eigen::Vector2d hover_px{0, 0};  // image point under the mouse
  // The magnifier shows the last hovered point; it stays put while the mouse moves into it, so
  // that a click inside it lands with magnification-fold precision.
  bool magnifier_valid = false;
  Eigen::Vector2d magnifier_px{0, 0};
  float magnification = 8;
  ScreenRect magnifier;

  Eigen::Vector2d ScreenFromPixel(const Eigen::Vector2d& px) const {
    return origin + (px + Eigen::Vector2d(0.5, 0.5)) * zoom;
  }
  Eigen::Vector2d PixelFromScreen(const Eigen::Vector2d& s) const {
    return (s - origin) / zoom - Eigen::Vector2d(0.5, 0.5);
  }
  // Inside the magnifier: screen -> image pixel, magnified around magnifier_px.
  Eigen::Vector2d PixelFromMagnifier(const Eigen::Vector2d& s) const;
  Eigen::Vector2d MagnifierFromPixel(const Eigen::Vector2d& px) const;
};

// The first click of a measurement, waiting for the second.
struct PendingMeasurement {
  bool active = false;
  int keyframe_index = -1;
  Eigen::Vector2d from_px{0, 0};
};

// A ranked view's thumbnail for the strip.
struct Thumbnail {
  int keyframe_index = -1;
  bool ready = false;
  std::string error;
  int width = 0, height = 0;  // of the thumbnail texture
};

struct AppState {
  Mode mode = Mode::kInspect;
  // The orbit camera moved since the last frame (set by the main loop before drawing), and the
  // frames whose 3D view was drawn at reduced resolution (Layers::motion_divisor).
  bool view_moving = false;
  int frames_reduced = 0;

  // The project: path as given; the database once it is open (immutable, shared with jobs).
  std::string project_path;
  std::shared_ptr<const SpatialDatabase> db;
  int db_generation = 0;  // bumps on every open; painters re-upload when it changes
  bool opening = false;
  std::unordered_map<std::int64_t, int> keyframe_index_by_id;
  int KeyframeIndex(std::int64_t id) const {
    const auto it = keyframe_index_by_id.find(id);
    return it == keyframe_index_by_id.end() ? -1 : it->second;
  }

  // Click-to-query (paper section 5.4).
  bool has_selection = false;
  QueryResult selection;
  std::vector<Thumbnail> thumbnails;  // one per selection.views
  ShownKeyframe shown;

  // Measurements (section 5.5), in the order taken; saved with the project.
  std::vector<ProjectMeasurement> measurements;
  bool measurements_unsaved = false;
  bool saving = false;
  PendingMeasurement pending;

  // The registration wizard (section 5.1): a site being registered, a project made from files,
  // or the open project again.
  WizardState wizard;
  // File > New project, the Locate prompt, the folder browser, the recent projects (issue 12).
  ProjectDialogs dialogs;

  // The inspection region (paper Figure 2a), saved with the project; texturing it; the
  // fly-through of the textured model (issue 7; region_select.hpp, fly_camera.hpp).
  InspectionRegion region;
  Texturing texturing;
  FlyThrough fly;

  // Findings (issue 14): Inspect all and the model coloured by deviation, the exports, a BCF file
  // read back, the element browser (inspection_state.hpp, element_browser.hpp).
  InspectAllState inspect;
  BcfView bcf;
  ElementBrowser elements;

  // Flights over time (issue 17): the timeline, window states, changes, then and now.
  FlightsView flights;

  Layers layers;
  ViewCamera camera;
  ScreenRect view3d;  // this frame's 3D view
  ImageView image_view;

  // Text fields.
  std::string open_path_input;
  std::string search_input;

  // Every error since start, oldest first; the banner shows those after errors_dismissed.
  std::vector<std::string> errors;
  std::size_t errors_dismissed = 0;
  std::string status;  // the last thing that happened, for the status bar

  FrameTimer frames;
  int window_width = 0, window_height = 0;
  bool quit = false;
};

// The map whose keyframes the image panel shows: the open project's, else the wizard's.
inline const SlamMap* ShownMap(const AppState& s) {
  if (s.db) return &s.db->project().map;
  return s.wizard.session ? &s.wizard.session->map : nullptr;
}

}  // namespace plumbline::app
