# The inspection workstation window (issue 6): GLFW + OpenGL 3.3 core + Dear ImGui panels around the
# CAD model view. GL, GLFW, ImGui and glm stay in this folder; OpenCV only in image_loader.cpp and
# gl_readback.cpp.
#
# plumbline_app_core: the parts that need no GL context (script parsing, the view camera, the
# layout, the model mesh, the state dump), so that tests/app can check them on the CPU.
add_library(plumbline_app_core STATIC
  app_options.cpp script.cpp view_camera.cpp layout.cpp model_mesh.cpp state_dump.cpp
  frame_timer.cpp image_view.cpp outline.cpp wizard.cpp region_select.cpp fly_camera.cpp
  region_fly_dump.cpp script_region_fly.cpp recent_projects.cpp file_browser.cpp project_opening.cpp
  new_project.cpp project_dialogs_dump.cpp script_project.cpp wizard_place.cpp script_session.cpp
  script_input.cpp script_view.cpp script_wizard.cpp inspection_view.cpp bcf_view.cpp
  element_browser.cpp findings_dump.cpp script_inspect.cpp flight_view.cpp flights_dump.cpp)
target_include_directories(plumbline_app_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(plumbline_app_core PUBLIC plumbline_spatial plumbline_metric plumbline_registration
  plumbline_planes plumbline_inputs plumbline_report glm::glm Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json)

# Debian ships the ImGui backends as sources only (shared/BUILD-NOTES.md). The OpenGL backend
# uses libepoxy instead of its bundled loader: IMGUI_IMPL_OPENGL_LOADER_CUSTOM plus a forced
# <epoxy/gl.h>, which must come before any other GL header.
set(IMGUI_BACKENDS_DIR /usr/share/doc/libimgui-dev/examples/backends)
add_library(plumbline_imgui_backends STATIC
  ${IMGUI_BACKENDS_DIR}/imgui_impl_glfw.cpp ${IMGUI_BACKENDS_DIR}/imgui_impl_opengl3.cpp)
target_include_directories(plumbline_imgui_backends PUBLIC /usr/include/imgui/backends)
target_compile_definitions(plumbline_imgui_backends PUBLIC IMGUI_IMPL_OPENGL_LOADER_CUSTOM)
target_compile_options(plumbline_imgui_backends PRIVATE -include epoxy/gl.h -w)
target_link_libraries(plumbline_imgui_backends PUBLIC PkgConfig::IMGUI PkgConfig::EPOXY glfw)

add_executable(plumbline-app
  main.cpp app.cpp controller.cpp controller_jobs.cpp image_loader.cpp corner_snap_hook.cpp
  shader_dir.cpp gl_program.cpp gl_mesh.cpp gl_texture.cpp gl_readback.cpp model_painter.cpp offscreen_target.cpp
  view_input.cpp script_player.cpp panel_left.cpp panel_image.cpp panel_views.cpp
  panel_status.cpp image_overlays.cpp controller_register.cpp panel_register.cpp
  controller_region.cpp controller_fly.cpp texture_job.cpp textured_painter.cpp region_mask.cpp
  region_input.cpp fly_input.cpp panel_region.cpp script_player_region_fly.cpp
  controller_project.cpp panel_new_project.cpp panel_locate.cpp panel_browser.cpp
  script_player_project.cpp controller_place.cpp script_context.cpp script_player_session.cpp
  script_player_input.cpp script_player_view.cpp script_player_query.cpp
  script_player_keyframes.cpp script_player_wizard.cpp controller_inspect.cpp controller_bcf.cpp
  element_colors.cpp panel_inspect.cpp panel_bcf.cpp panel_elements.cpp script_player_inspect.cpp
  controller_flights.cpp panel_flights.cpp script_player_flights.cpp)
target_link_libraries(plumbline-app PRIVATE plumbline_app_core plumbline_imgui_backends plumbline_texture
  opencv_core opencv_imgproc opencv_imgcodecs nlohmann_json::nlohmann_json Threads::Threads)
# Shaders are read at run time: $PLUMBLINE_SHADER_DIR, then shaders/ next to the executable, then
# the source tree's shaders/ (compiled in).
target_compile_definitions(plumbline-app PRIVATE
  PLUMBLINE_SOURCE_SHADER_DIR="${CMAKE_SOURCE_DIR}/shaders")
