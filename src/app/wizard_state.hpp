// The registration wizard's part of the AppState (issue 6 item 2, paper section 5.1): what has been
// clicked, and the last run's result, as plain data. The steps: four corners of an entity clicked
// on the model (snapped to its vertices), the same corners clicked in the keyframe (with the
// magnifier), Run, then the residuals and the model's edges over the keyframe; Accept saves the
// registered project and opens it.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wizard.hpp"

namespace plumbline::app {

struct WizardState {
  std::shared_ptr<const WizardSession> session;  // what is being registered; null = nothing
  bool opening = false;                          // a site is loading
  std::string site_input;                        // the site folder text field
  std::string out_path;                          // where Accept saves the project
  std::string clicks_path;  // where Save clicks writes them (default: beside out_path)
  int keyframe_index = 0;   // into session->map.keyframes: the keyframe the corners are clicked in

  std::vector<Eigen::Vector3d> cad_points;  // clicked on the model, snapped, CAD frame (<= 4)
  std::vector<int> cad_elements;
  std::vector<Eigen::Vector2d> pixels;  // clicked in the keyframe, distorted pixels (<= 4)

  bool running = false, saving = false;
  bool has_result = false;
  std::shared_ptr<const WizardResult> result;  // the last run (success or not)

  bool ready() const { return session && cad_points.size() == 4 && pixels.size() == 4 && !running; }
};

}  // namespace plumbline::app
