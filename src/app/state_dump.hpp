// plumbline-app --dump-state / the dump_state script command: the app state as JSON, for tests
// and bug reports (docs/workstation.md lists the fields).
#pragma once

#include <string>

#include "app_state.hpp"

namespace plumbline::app {

std::string DumpStateJson(const AppState& state);

}  // namespace plumbline::app
