// plumbline eval clicks: the clicks an engineer would make in one keyframe of a synthetic site,
// from its ground truth (eval/site_truth.hpp, ClicksFromTruth), in the clicks-file format. For
// measuring `place` and registration from any keyframe, not only the one the site's clicks use.
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/eval/site_truth.hpp"
#include "plumbline/registration/register.hpp"

namespace plumbline::cli {

int RunEvalClicks(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--image", "--out", "--seed"}, {"--help"}, &args);
      !e.empty())
    return Fail("eval clicks", e);
  if (args.Has("--help") || args.positional.size() != 2 || !args.Get("--image") ||
      !args.Get("--out")) {
    std::cout << "usage: plumbline eval clicks SITE_DIR --image NAME --out FILE [--seed S]\n"
                 "  writes the clicks of the window the keyframe's true pose shows whole nearest "
                 "its centre:\n"
                 "  design corners on the model, as-built corners in the image with the site's "
                 "click noise.\n";
    return args.Has("--help") ? 0 : 1;
  }
  long seed = 1;
  if (auto s = args.Get("--seed"); s && (!ParseInt(*s, &seed) || seed < 0))
    return Fail("eval clicks", "--seed needs a number >= 0");
  auto site = LoadSite(args.positional[1]);
  if (!site) return Fail("eval clicks", site.error().message);
  if (!site->has_ground_truth)
    return Fail("eval clicks", site->dir.string() + ": the site has no ground_truth.json");
  auto truth = ClicksFromTruth(*site, *args.Get("--image"), static_cast<std::uint64_t>(seed));
  if (!truth) return Fail("eval clicks", truth.error().message);
  RegistrationClicks clicks;
  clicks.keyframe = truth->keyframe;
  clicks.image = std::filesystem::path(*args.Get("--image")).filename().string();
  clicks.cad_points = truth->cad_points;
  clicks.pixels = truth->pixels;
  if (auto s = WriteClicksJson(clicks, *args.Get("--out")); !s)
    return Fail("eval clicks", s.error().message);
  std::cout << nlohmann::json{{"clicks", *args.Get("--out")},
                              {"image", clicks.image},
                              {"element", truth->element}}
                   .dump(2)
            << "\n";
  return 0;
}

}  // namespace plumbline::cli
