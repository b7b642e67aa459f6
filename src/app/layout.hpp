// Where the panels go, recomputed from the window size every frame (Debian's ImGui 1.86 has no
// docking): project/layers/search/measurements on the left, the image panel on the right, the
// ranked-view strip under the 3D view, the status bar along the bottom; the 3D view gets the rest.
#pragma once

#include "view_camera.hpp"

namespace plumbline::app {

struct Layout {
  ScreenRect left, right, strip, status, view3d;
};

Layout ComputeLayout(float window_width, float window_height);

}  // namespace plumbline::app
