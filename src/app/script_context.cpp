#include "script_context.hpp"

#include "glm_eigen.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline::app {

ScriptFrame ScriptQueue::At(float x, float y) const {
  ScriptFrame f = current;
  f.x = x;
  f.y = y;
  return f;
}

void ScriptQueue::Click(ScriptFrame at, int button) {
  frames.push_back(at);
  at.down[button] = true;
  frames.push_back(at);
  at.down[button] = false;
  frames.push_back(at);
}

void ScriptQueue::Drag(ScriptFrame f, double x1, double y1, double x2, double y2, int button,
                       int steps) {
  f.x = static_cast<float>(x1);
  f.y = static_cast<float>(y1);
  frames.push_back(f);
  f.down[button] = true;
  frames.push_back(f);
  for (int i = 1; i <= steps; ++i) {
    const double t = static_cast<double>(i) / steps;
    f.x = static_cast<float>(x1 + t * (x2 - x1));
    f.y = static_cast<float>(y1 + t * (y2 - y1));
    frames.push_back(f);
  }
  f.down[button] = false;
  frames.push_back(f);
}

void ScriptContext::Fail(const ScriptCommand& command, const std::string& why) const {
  controller.ReportError("script line " + std::to_string(command.line) + " (" + command.name +
                         "): " + why);
}

std::optional<glm::dvec2> OnView3d(const AppState& s, const glm::dvec3& p_in_cad) {
  const std::optional<glm::dvec2> at = s.camera.ToScreen(p_in_cad, s.view3d);
  if (!at || !s.view3d.Contains(static_cast<float>(at->x), static_cast<float>(at->y)))
    return std::nullopt;
  return at;
}

Result<glm::dvec2> ElementOnView3d(const AppState& s, const std::string& name) {
  if (!s.db) return Error{"no project is open"};
  const std::optional<std::size_t> e = s.db->cad().FindElement(name);
  if (!e) return Error{"no element '" + name + "' in the model"};
  const Eigen::Vector3d centre = OutwardFace(*s.db, static_cast<int>(*e)).centre;
  const std::optional<glm::dvec2> at = OnView3d(s, Glm(centre));
  if (!at) return Error{"the element's face centre is outside the 3D view"};
  return *at;
}

}  // namespace plumbline::app
