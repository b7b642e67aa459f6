// The script's keyframe commands (script_commands.hpp): a ranked view's thumbnail, and a click on
// an image pixel as a person makes it, through the magnifier.
#include "script_context.hpp"

namespace plumbline::app {
namespace {

// The second half of click_image, queued by the first; not a command a script can name.
constexpr const char* kClickMagnifier = "(click in the magnifier)";

void RunClickMagnifier(const ScriptCommand& command, ScriptContext& context) {
  const ImageView& view = context.state.image_view;
  const Eigen::Vector2d at = view.MagnifierFromPixel({command.numbers[0], command.numbers[1]});
  if (!view.magnifier_valid ||
      !view.magnifier.Contains(static_cast<float>(at.x()), static_cast<float>(at.y())))
    return context.Fail(command, "the magnifier does not show the pixel");
  ScriptQueue& q = context.queue;
  q.Click(q.At(static_cast<float>(at.x()), static_cast<float>(at.y())), 0);
}

}  // namespace

void RunShowView(const ScriptCommand& command, ScriptContext& context) {
  const std::vector<Thumbnail>& thumbnails = context.state.thumbnails;
  const int i = static_cast<int>(command.numbers[0]);
  if (i < 0 || i >= static_cast<int>(thumbnails.size())) {
    return context.Fail(command,
                        "there are " + std::to_string(thumbnails.size()) + " ranked views");
  }
  context.controller.ShowKeyframe(thumbnails[i].keyframe_index);
}

void RunClickImage(const ScriptCommand& command, ScriptContext& context) {
  // As a person does it: aim in the image (the mouse sits on whole screen pixels, ImGui floors
  // it), then click in the magnifier, where a screen pixel is 1/magnification image pixels.
  const AppState& s = context.state;
  if (!s.shown.loaded) return context.Fail(command, "no image is shown");
  const Eigen::Vector2d at = s.image_view.ScreenFromPixel({command.numbers[0], command.numbers[1]});
  if (!s.image_view.area.Contains(static_cast<float>(at.x()), static_cast<float>(at.y())))
    return context.Fail(command, "the pixel is outside the image panel's view");
  context.queue.frames.push_back(
      context.queue.At(static_cast<float>(at.x()), static_cast<float>(at.y())));
  ScriptCommand then = command;
  then.name = kClickMagnifier;
  context.queue.then.emplace(&RunClickMagnifier, std::move(then));
}

}  // namespace plumbline::app
