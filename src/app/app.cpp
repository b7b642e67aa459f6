#include "app.hpp"

// libepoxy first: it must see every GL declaration before GLFW and ImGui's backend do.
#include <epoxy/gl.h>

#include <GLFW/glfw3.h>
#include <imgui.h>
#include <imgui_impl_glfw.h>
#include <imgui_impl_opengl3.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <optional>
#include <utility>

#include "controller.hpp"
#include "gl_readback.hpp"
#include "gl_texture.hpp"
#include "layout.hpp"
#include "model_painter.hpp"
#include "panels.hpp"
#include "script_player.hpp"
#include "shader_dir.hpp"
#include "state_dump.hpp"
#include "textured_painter.hpp"
#include "view_input.hpp"

namespace plumbline::app {
namespace {

void GlfwError(int code, const char* what) {
  std::fprintf(stderr, "plumbline-app: GLFW error %d: %s\n", code, what);
}

// GPU resources that follow the state: the model when a project opens, the shown image and the
// thumbnails when their loads finish.
struct Gpu {
  ModelPainter model;
  bool model_ok = false;
  TexturedPainter textured;  // the fly-through's textured model
  bool textured_ok = false;
  std::unique_ptr<GlTexture> shown;
  std::vector<std::unique_ptr<GlTexture>> thumbnails;
  std::vector<std::unique_ptr<GlTexture>> flight_thumbnails;  // then and now

  void Sync(AppState& s, Controller& c) {
    if (std::optional<ModelMesh> mesh = c.TakeModelMesh();
        mesh && model_ok && (s.db || s.wizard.session))
      model.Upload(*mesh, s.db.get());
    if (std::shared_ptr<const TexturedModel> m = c.TakeTexturedModel(); m && textured_ok) {
      if (const std::string note = textured.Upload(*m); !note.empty()) c.SetStatus(note);
    }
    if (!s.texturing.has_model) textured.Drop();  // another project opened
    if (std::optional<RgbaImage> image = c.TakeShownImage()) {
      if (!shown) shown = std::make_unique<GlTexture>();
      shown->Upload(image->width, image->height, image->pixels);
    }
    if (thumbnails.size() != s.thumbnails.size()) thumbnails.resize(s.thumbnails.size());
    for (auto& [slot, image] : c.TakeThumbnails()) {
      if (slot >= static_cast<int>(thumbnails.size())) continue;
      if (!thumbnails[slot]) thumbnails[slot] = std::make_unique<GlTexture>();
      thumbnails[slot]->Upload(image.width, image.height, image.pixels);
    }
    if (flight_thumbnails.size() != s.flights.then_and_now.size())
      flight_thumbnails.resize(s.flights.then_and_now.size());
    for (auto& [slot, image] : c.TakeFlightThumbnails()) {
      if (slot >= static_cast<int>(flight_thumbnails.size())) continue;
      if (!flight_thumbnails[slot]) flight_thumbnails[slot] = std::make_unique<GlTexture>();
      flight_thumbnails[slot]->Upload(image.width, image.height, image.pixels);
    }
  }
};

// Files dropped on the window since the last frame (GLFW calls back from glfwPollEvents, on the
// UI thread); each is opened as File > Open... would (a BCF, or a project).
std::vector<std::string>& DroppedPaths() {
  static std::vector<std::string> paths;
  return paths;
}

void OnDrop(GLFWwindow*, int count, const char** paths) {
  for (int i = 0; i < count; ++i) DroppedPaths().emplace_back(paths[i]);
}

void OpenDropped(Controller& c) {
  for (const std::string& path : std::exchange(DroppedPaths(), {})) c.OpenFile(path);
}

// The ImGui panels and windows of one frame, back to front.
void DrawPanels(AppState& state, Controller& controller, const Layout& layout, const Gpu& gpu) {
  DrawLeftPanel(state, controller, layout);
  DrawImagePanel(state, controller, layout, gpu.shown.get());
  DrawViewStrip(state, controller, layout, gpu.thumbnails, gpu.flight_thumbnails);
  DrawStatusBar(state, controller, layout);
  DrawWizardModelMarkers(state);
  DrawInspectionLegend(state, layout);
  DrawNewProjectWindow(state, controller, layout);
  DrawLocatePrompt(state, controller, layout);
  DrawOpenWindow(state, controller, layout);
  DrawErrorBanner(state, layout);
}

void WriteText(const std::string& path, const std::string& text, Controller& c) {
  std::ofstream out(path, std::ios::trunc);
  out << text << "\n";
  if (!out) c.ReportError(path + ": cannot write the state dump");
}

}  // namespace

int RunApp(const AppOptions& options) {
  std::optional<ScriptPlayer> player;
  if (!options.script.empty()) {
    Result<std::vector<ScriptCommand>> script = LoadScript(options.script);
    if (!script.ok()) {
      std::fprintf(stderr, "plumbline-app: %s\n", script.error().message.c_str());
      return 2;
    }
    player.emplace(std::move(*script));
  }

  glfwSetErrorCallback(GlfwError);
  if (!glfwInit()) {
    std::fprintf(stderr, "plumbline-app: cannot start GLFW (no display? try xvfb-run -a)\n");
    return 1;
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 3);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 3);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  GLFWwindow* window =
      glfwCreateWindow(options.width, options.height, "plumbline", nullptr, nullptr);
  if (!window) {
    std::fprintf(stderr, "plumbline-app: cannot open an OpenGL 3.3 core window\n");
    glfwTerminate();
    return 1;
  }
  glfwMakeContextCurrent(window);
  glfwSwapInterval(options.vsync ? 1 : 0);
  glfwSetDropCallback(window, OnDrop);

  IMGUI_CHECKVERSION();
  ImGui::CreateContext();
  ImGuiIO& io = ImGui::GetIO();
  io.IniFilename = nullptr;  // the layout is computed, nothing to remember
  ImGui::StyleColorsDark();
  ImGui::GetStyle().WindowRounding = 0;
  ImGui_ImplGlfw_InitForOpenGL(window, true);
  ImGui_ImplOpenGL3_Init("#version 330 core");

  int exit_code = 0;
  {
    AppState state;
    state.layers.point_budget = options.point_budget;
    if (options.full_resolution) state.layers.motion_divisor = 1;
    Controller controller(state);
    auto gpu = std::make_unique<Gpu>();
    std::string tried;
    const std::filesystem::path shader_dir = FindShaderDir(&tried);
    if (shader_dir.empty()) {
      controller.ReportError("no shaders found (looked in " + tried +
                             "); set PLUMBLINE_SHADER_DIR to plumbline's shaders/ folder");
    } else if (Status ok = gpu->model.Setup(shader_dir); !ok.ok()) {
      controller.ReportError(ok.error().message);
    } else {
      gpu->model_ok = true;
    }
    if (!shader_dir.empty()) {
      if (Status ok = gpu->textured.Setup(shader_dir); !ok.ok()) {
        controller.ReportError(ok.error().message);
      } else {
        gpu->textured_ok = true;
      }
    }
    controller.LoadRecentProjects();
    if (!options.project.empty()) {
      state.open_path_input = options.project;
      controller.OpenProject(options.project);
    }
    if (!options.register_site.empty()) {
      state.wizard.site_input = options.register_site;
      controller.OpenSite(options.register_site);
    }
    ViewInput view_input;
    // Without a script, --screenshot/--dump-state mean "when everything is shown, save and exit".
    const bool save_when_idle =
        !player && (!options.screenshot.empty() || !options.dump_state.empty());
    int idle_frames = 0;
    const auto started = std::chrono::steady_clock::now();
    std::optional<glm::dmat4> last_clip_from_cad;  // the orbit view's, last frame

    while (!glfwWindowShouldClose(window) && !state.quit) {
      state.frames.Tick();
      const bool busy = !controller.Idle() || (player && !player->finished()) || state.fly.moving;
      if (busy || save_when_idle) {
        glfwPollEvents();
      } else {
        glfwWaitEventsTimeout(0.1);  // nothing to animate: sleep until input
      }
      OpenDropped(controller);
      controller.PollJobs();
      gpu->Sync(state, controller);

      ImGui_ImplOpenGL3_NewFrame();
      ImGui_ImplGlfw_NewFrame();
      if (player && !player->finished()) player->BeforeNewFrame(state, controller);
      ImGui::NewFrame();

      int fb_w = 0, fb_h = 0, win_w = 0, win_h = 0;
      glfwGetFramebufferSize(window, &fb_w, &fb_h);
      glfwGetWindowSize(window, &win_w, &win_h);
      state.window_width = win_w;
      state.window_height = win_h;
      const Layout layout = ComputeLayout(static_cast<float>(win_w), static_cast<float>(win_h));
      state.view3d = layout.view3d;

      view_input.Handle(state, controller);
      DrawPanels(state, controller, layout, *gpu);
      ImGui::Render();

      glViewport(0, 0, fb_w, fb_h);
      glClearColor(0.1f, 0.1f, 0.11f, 1.0f);
      glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
      const float scale = win_w > 0 ? static_cast<float>(fb_w) / win_w : 1.0f;
      const glm::dmat4 clip_from_cad = state.camera.ClipFromCad(state.view3d);
      state.view_moving = last_clip_from_cad && *last_clip_from_cad != clip_from_cad;
      last_clip_from_cad = clip_from_cad;
      if (state.fly.active && gpu->textured_ok) {
        gpu->textured.Render(state, fb_h, scale);
      } else if (gpu->model_ok) {
        if (gpu->model.Render(state, fb_h, scale) > 1) ++state.frames_reduced;
      }
      glViewport(0, 0, fb_w, fb_h);
      ImGui_ImplOpenGL3_RenderDrawData(ImGui::GetDrawData());

      std::vector<std::string> screenshots, dumps;
      if (player) {
        ScriptPlayer::Requests r = player->TakeRequests();
        screenshots = std::move(r.screenshots);
        dumps = std::move(r.dumps);
        if (r.quit) state.quit = true;
      }
      if (save_when_idle) {
        idle_frames = controller.Idle() && !state.opening ? idle_frames + 1 : 0;
        const bool timed_out = std::chrono::steady_clock::now() - started > std::chrono::minutes(5);
        if (idle_frames >= 5 || timed_out) state.quit = true;
      }
      // --screenshot / --dump-state: the last frame, whatever ended the run.
      if (state.quit || glfwWindowShouldClose(window)) {
        if (!options.screenshot.empty()) screenshots.push_back(options.screenshot);
        if (!options.dump_state.empty()) dumps.push_back(options.dump_state);
      }
      for (const std::string& path : screenshots)
        if (Status ok = SaveFramebufferPng(fb_w, fb_h, path); !ok.ok())
          controller.ReportError(ok.error().message);
      for (const std::string& path : dumps) WriteText(path, DumpStateJson(state), controller);
      glfwSwapBuffers(window);
    }
    controller.CancelTexturing();  // quitting need not wait for a texturing run to finish
    gpu.reset();                   // GL objects go before the context
  }

  ImGui_ImplOpenGL3_Shutdown();
  ImGui_ImplGlfw_Shutdown();
  ImGui::DestroyContext();
  glfwDestroyWindow(window);
  glfwTerminate();
  return exit_code;
}

}  // namespace plumbline::app
