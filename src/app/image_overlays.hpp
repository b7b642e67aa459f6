// What is drawn over a keyframe image, in the image panel and in its magnifier alike: the
// selected element's outline, detected windows, the measurements taken on this keyframe and the
// pending first point.
#pragma once

#include <functional>

#include <imgui.h>

#include "app_state.hpp"

namespace plumbline::app {

// image pixel (distorted) -> screen point.
using ScreenFromPixelFn = std::function<ImVec2(const Eigen::Vector2d&)>;

void DrawImageOverlays(ImDrawList* draw, const AppState& state, const ScreenFromPixelFn& to_screen,
                       bool with_labels);
// The registration wizard's (panel_register.cpp): the clicked corners, numbered, and after a run
// the model's edges and each corner's reprojection through the new pose.
void DrawWizardImageOverlay(ImDrawList* draw, const AppState& state,
                            const ScreenFromPixelFn& to_screen, bool with_labels);

}  // namespace plumbline::app
