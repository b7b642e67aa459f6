// How far each window is built in one flight (issue 17): not seen / opening / frame / glazed, from
// that flight's images. The inspection (metric/inspect.hpp) looks for the window's frame in its
// best views with the window detector's ring test: a window seen whole whose frame is found is
// framed, one seen whole without it an opening. A framed window is glazed when what the frame
// holds is smooth — glass shows a dark interior and a blurred sky — and not glazed when it shows
// the storey behind the opening, as textured as the wall around it. The measure: the mean
// gradient magnitude inside the detected frame (shrunk clear of the bars) over that of the wall
// ring around it, in the best view.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "plumbline/metric/inspect.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline {

struct WindowStateOptions {
  // The detected frame is shrunk towards its centre by this fraction of its size for the inside
  // (clear of the bars), and the wall ring lies between these multiples of its size.
  double inside_shrink = 0.25;
  double ring_inner = 1.15, ring_outer = 1.45;
  // Inside over wall texture below this: glass; at or above: an empty frame.
  double glass_texture_ratio = 0.45;
  // A window seen whole without a detected frame: its frame's bars looked for by colour in the
  // band between these multiples of its design outline (the as-built frame lies there), as pixels
  // at least bar_min_level in every channel whose channels spread by at most bar_max_spread of
  // the brightest; this share of the band or more is a frame.
  double bar_band_inner = 0.92, bar_band_outer = 1.2;
  int bar_min_level = 110;
  double bar_max_spread = 0.12;
  double min_bar_share = 0.15;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct WindowState {
  std::string element, guid;
  std::string state;         // "not seen", "opening", "frame" or "glazed"
  double confidence = 0;     // 0..1: how clear the evidence is (see window_state.cpp)
  double texture_ratio = 0;  // inside over wall, when framed
  double bar_share = 0;      // of frame-coloured pixels, when seen whole but no frame detected
  int views_whole = 0;       // views that show it whole
  bool measured = false;     // framed: the inspection's size
  double width_m = 0, height_m = 0;
  std::int64_t keyframe = -1;  // the best photo of it (a keyframe id of the flight)
  std::string image;
};

// The inspection the states need: InspectWindows, and for the windows it finds no frame in but
// sees whole, again with the ring test allowing bright islands in the hole (an empty frame shows
// the storey behind it, and the sky through the far wall's openings, where glass would be dark).
InspectionReport InspectForStates(const SpatialDatabase& db, const InspectOptions& options = {});

// The states of every window the inspection lists, in its order; `inspection` is of `db`. Reads
// the best view's image of each framed window; a window whose image cannot be read keeps state
// "frame" with confidence 0.
std::vector<WindowState> ClassifyWindowStates(const SpatialDatabase& db,
                                              const InspectionReport& inspection,
                                              const WindowStateOptions& options = {});

}  // namespace plumbline
