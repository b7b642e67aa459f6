#include "script_player.hpp"
#include "glm_eigen.hpp"

#include <GLFW/glfw3.h>
#include <imgui.h>

#include <cmath>

namespace plumbline::app {
namespace {

// The second half of click_image, queued by the first; not a command a script can name.
constexpr const char* kClickMagnifier = "(click in the magnifier)";

int Button(const std::vector<std::string>& args) {
  for (const std::string& a : args) {
    if (a == "right") return 1;
    if (a == "middle") return 2;
  }
  return 0;
}

// "ctrl+s", "escape", "f", ... -> GLFW key code and modifiers; -1 when unknown.
int ParseKey(std::string name, bool* ctrl, bool* shift, bool* alt) {
  for (;;) {
    const auto plus = name.find('+');
    if (plus == std::string::npos || plus + 1 == name.size()) break;
    const std::string mod = name.substr(0, plus);
    if (mod == "ctrl") *ctrl = true;
    else if (mod == "shift") *shift = true;
    else if (mod == "alt") *alt = true;
    else return -1;
    name = name.substr(plus + 1);
  }
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
  if (name.size() == 1 && name[0] >= '0' && name[0] <= '9') return GLFW_KEY_0 + (name[0] - '0');
  if (name == "escape") return GLFW_KEY_ESCAPE;
  if (name == "enter") return GLFW_KEY_ENTER;
  if (name == "delete") return GLFW_KEY_DELETE;
  if (name == "backspace") return GLFW_KEY_BACKSPACE;
  if (name == "tab") return GLFW_KEY_TAB;
  if (name == "space") return GLFW_KEY_SPACE;
  return -1;
}

bool* LayerByName(Layers& layers, const std::string& name) {
  if (name == "points") return &layers.points;
  if (name == "frustums") return &layers.frustums;
  if (name == "edges") return &layers.edges;
  if (name == "outline") return &layers.outline;
  if (name == "windows") return &layers.windows;
  if (name == "snap") return &layers.corner_snap;
  return nullptr;
}

}  // namespace

void ScriptPlayer::Fail(const ScriptCommand& command, const std::string& why, Controller& c) {
  c.ReportError("script line " + std::to_string(command.line) + " (" + command.name + "): " + why);
}

void ScriptPlayer::Click(float x, float y, int button) {
  // Move, press, release: three frames, so that hover, press and release are each seen.
  Frame f = current_;
  f.x = x;
  f.y = y;
  f.wheel = 0;
  f.key = -1;
  frames_.push_back(f);
  f.down[button] = true;
  frames_.push_back(f);
  f.down[button] = false;
  frames_.push_back(f);
}

void ScriptPlayer::Execute(const ScriptCommand& cmd, AppState& s, Controller& c) {
  if (ExecuteRegionFly(cmd, s, c) || ExecuteProject(cmd, s, c) || ExecuteWizard(cmd, s, c)) return;
  const std::vector<double>& n = cmd.numbers;
  const std::string& name = cmd.name;
  if (name == "wait_frames") {
    wait_frames_ = static_cast<int>(n[0]);
  } else if (name == "wait_idle") {
    waiting_idle_ = true;
    idle_frames_ = 0;
    const double seconds = n.empty() ? 300.0 : n[0];
    idle_deadline_ = std::chrono::steady_clock::now() +
                     std::chrono::milliseconds(static_cast<long long>(1000 * seconds));
  } else if (name == "quit") {
    requests_.quit = true;
  } else if (name == "move") {
    Frame f = current_;
    f.x = static_cast<float>(n[0]);
    f.y = static_cast<float>(n[1]);
    frames_.push_back(f);
  } else if (name == "click") {
    Click(static_cast<float>(n[0]), static_cast<float>(n[1]), Button(cmd.args));
  } else if (name == "drag") {
    const int button = Button(cmd.args);
    const int steps = n.size() > 4 ? std::max(1, static_cast<int>(n[4])) : 10;
    Frame f = current_;
    f.x = static_cast<float>(n[0]);
    f.y = static_cast<float>(n[1]);
    frames_.push_back(f);
    f.down[button] = true;
    frames_.push_back(f);
    for (int i = 1; i <= steps; ++i) {
      const double t = static_cast<double>(i) / steps;
      f.x = static_cast<float>(n[0] + t * (n[2] - n[0]));
      f.y = static_cast<float>(n[1] + t * (n[3] - n[1]));
      frames_.push_back(f);
    }
    f.down[button] = false;
    frames_.push_back(f);
  } else if (name == "scroll") {
    Frame f = current_;
    f.wheel = static_cast<float>(n[0]);
    frames_.push_back(f);
  } else if (name == "key") {
    Frame f = current_;
    f.key = ParseKey(cmd.args[0], &f.ctrl, &f.shift, &f.alt);
    if (f.key < 0) return Fail(cmd, "unknown key '" + cmd.args[0] + "'", c);
    frames_.push_back(f);
  } else if (name == "click_model_element") {
    if (!s.db) return Fail(cmd, "no project is open", c);
    const std::optional<std::size_t> e = s.db->cad().FindElement(cmd.args[0]);
    if (!e) return Fail(cmd, "no element '" + cmd.args[0] + "' in the model", c);
    const Eigen::Vector3d centre = OutwardFace(*s.db, static_cast<int>(*e)).centre;
    const std::optional<glm::dvec2> at =
        s.camera.ToScreen(Glm(centre), s.view3d);
    if (!at || !s.view3d.Contains(static_cast<float>(at->x), static_cast<float>(at->y)))
      return Fail(cmd, "the element's face centre is outside the 3D view", c);
    Click(static_cast<float>(at->x), static_cast<float>(at->y), 0);
  } else if (name == "click_image") {
    // As a person does it: aim in the image (the mouse sits on whole screen pixels, ImGui floors
    // it), then click in the magnifier, where a screen pixel is 1/magnification image pixels.
    if (!s.shown.loaded) return Fail(cmd, "no image is shown", c);
    const Eigen::Vector2d at = s.image_view.ScreenFromPixel({n[0], n[1]});
    if (!s.image_view.area.Contains(static_cast<float>(at.x()), static_cast<float>(at.y())))
      return Fail(cmd, "the pixel is outside the image panel's view", c);
    Frame aim = current_;
    aim.x = static_cast<float>(at.x());
    aim.y = static_cast<float>(at.y());
    frames_.push_back(aim);
    ScriptCommand then = cmd;
    then.name = kClickMagnifier;
    commands_.insert(commands_.begin() + static_cast<std::ptrdiff_t>(next_), then);
  } else if (name == kClickMagnifier) {
    const Eigen::Vector2d at = s.image_view.MagnifierFromPixel({n[0], n[1]});
    if (!s.image_view.magnifier_valid ||
        !s.image_view.magnifier.Contains(static_cast<float>(at.x()), static_cast<float>(at.y())))
      return Fail(cmd, "the magnifier does not show the pixel", c);
    Click(static_cast<float>(at.x()), static_cast<float>(at.y()), 0);
  } else if (name == "click_model_point") {
    // A CAD point (e.g. a corner the registration wizard needs), clicked where the view shows it.
    const std::optional<glm::dvec2> at = s.camera.ToScreen(glm::dvec3(n[0], n[1], n[2]), s.view3d);
    if (!at || !s.view3d.Contains(static_cast<float>(at->x), static_cast<float>(at->y)))
      return Fail(cmd, "the point is outside the 3D view", c);
    Click(static_cast<float>(at->x), static_cast<float>(at->y), 0);
  } else if (name == "open_site") {
    s.wizard.site_input = cmd.args[0];
    c.OpenSite(cmd.args[0]);
  } else if (name == "look_at_element") {
    if (!c.FocusOnElement(cmd.args[0])) return Fail(cmd, "no element '" + cmd.args[0] + "'", c);
  } else if (name == "search") {
    s.search_input = cmd.args[0];
    c.QueryByName(cmd.args[0]);
  } else if (name == "open") {
    s.open_path_input = cmd.args[0];
    c.OpenProject(cmd.args[0]);
  } else if (name == "mode") {
    s.mode = cmd.args[0] == "measure" ? Mode::kMeasure : cmd.args[0] == "register" ? Mode::kRegister : Mode::kInspect;
    c.CancelPendingMeasurement();
  } else if (name == "toggle") {
    bool* layer = LayerByName(s.layers, cmd.args[0]);
    if (!layer) return Fail(cmd, "no layer '" + cmd.args[0] + "'", c);
    if (layer == &s.layers.windows) {
      c.SetWindowsOverlay(cmd.args[1] == "on");
    } else {
      *layer = cmd.args[1] == "on";
    }
  } else if (name == "show_view") {
    const int i = static_cast<int>(n[0]);
    if (i < 0 || i >= static_cast<int>(s.thumbnails.size()))
      return Fail(cmd, "there are " + std::to_string(s.thumbnails.size()) + " ranked views", c);
    c.ShowKeyframe(s.thumbnails[i].keyframe_index);
  } else if (name == "screenshot") {
    requests_.screenshots.push_back(cmd.args[0]);
  } else if (name == "dump_state") {
    requests_.dumps.push_back(cmd.args[0]);
  } else if (name == "reset_frame_times") {
    s.frames.Reset();
  }
}

void ScriptPlayer::BeforeNewFrame(AppState& s, Controller& c) {
  ImGuiIO& io = ImGui::GetIO();
  if (held_key_ >= 0) {
    io.KeysDown[held_key_] = false;
    held_key_ = -1;
  }
  for (int key : held_down_) io.KeysDown[key] = false;
  held_down_.clear();
  current_.wheel = 0;
  current_.key = -1;
  current_.ctrl = current_.shift = current_.alt = false;
  current_.held.clear();
  if (frames_.empty()) {
    if (wait_frames_ > 0) {
      --wait_frames_;
    } else if (waiting_idle_) {
      // Idle for a few frames in a row: uploads done and drawn.
      idle_frames_ = c.Idle() ? idle_frames_ + 1 : 0;
      if (idle_frames_ >= 3) waiting_idle_ = false;
      if (waiting_idle_ && std::chrono::steady_clock::now() > idle_deadline_) {
        waiting_idle_ = false;
        c.ReportError("script: wait_idle timed out with work still running");
      }
    } else if (next_ < commands_.size()) {
      Execute(commands_[next_++], s, c);
    }
  }
  if (!frames_.empty()) {
    current_ = frames_.front();
    frames_.pop_front();
  }
  io.MousePos = ImVec2(current_.x, current_.y);
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = current_.down[b];
  io.MouseWheel = current_.wheel;
  io.KeyCtrl = current_.ctrl;
  io.KeyShift = current_.shift;
  io.KeyAlt = current_.alt;
  if (current_.key >= 0) {
    io.KeysDown[current_.key] = true;
    held_key_ = current_.key;
  }
  for (int key : current_.held) {
    io.KeysDown[key] = true;
    held_down_.push_back(key);
  }
}

ScriptPlayer::Requests ScriptPlayer::TakeRequests() { return std::exchange(requests_, Requests{}); }

}  // namespace plumbline::app
