#include "script_session.hpp"

namespace plumbline::app {

std::string CheckWaitFrames(const ScriptCommand& c) {
  if (c.numbers[0] < 0) return "wait_frames needs a count >= 0";
  return {};
}

}  // namespace plumbline::app
