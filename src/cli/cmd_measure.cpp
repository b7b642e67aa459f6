// plumbline measure: the real distance between two clicks on a registered keyframe.
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/metric/corner_snap.hpp"
#include "plumbline/metric/measure.hpp"
#include "plumbline/metric/paper_measure.hpp"

namespace plumbline::cli {
namespace {

bool ParsePixel(const std::string& text, Eigen::Vector2d* out) {
  std::vector<double> v;
  if (!ParseNumberList(text, 2, &v)) return false;
  *out = {v[0], v[1]};
  return true;
}

}  // namespace

int RunMeasure(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2,
                         {"--keyframe", "--from", "--to", "--method", "--click-sigma", "--flight"},
                         {"--help", "--snap"}, &args);
      !e.empty())
    return Fail("measure", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout
        << "usage: plumbline measure PROJECT --keyframe K --from u,v --to u,v [--method "
           "plane|paper] [--click-sigma PX] [--snap] [--flight DATE|N]\n"
           "  the distance (m) between two clicked pixels of keyframe K: on the element's plane\n"
           "  (plane, default) or by the scale of the nearest detected window (paper);\n"
           "  --snap moves each click to the sub-pixel corner near it (cv::cornerSubPix)\n";
    return args.Has("--help") ? 0 : 1;
  }
  const std::string method = args.Get("--method").value_or("plane");
  if (method != "plane" && method != "paper")
    return Fail("measure", "--method must be plane or paper");
  Eigen::Vector2d from, to;
  if (!args.Get("--from") || !ParsePixel(*args.Get("--from"), &from))
    return Fail("measure", "--from u,v is required");
  if (!args.Get("--to") || !ParsePixel(*args.Get("--to"), &to))
    return Fail("measure", "--to u,v is required");
  long keyframe_id = -1;
  if (!ParseInt(args.Get("--keyframe").value_or(""), &keyframe_id))
    return Fail("measure", "--keyframe K (a keyframe id) is required");
  MeasureOptions options;
  if (auto s = args.Get("--click-sigma")) {
    if (!ParseDouble(*s, &options.click_sigma_px))
      return Fail("measure", "--click-sigma needs a number >= 0");
  }
  if (auto s = options.Check(); !s) return Fail("measure", s.error().message);
  auto db = SpatialDatabase::Open(args.positional[0], args.Get("--flight").value_or(""));
  if (!db) return Fail("measure", db.error().message);
  const auto& kfs = (*db)->project().map.keyframes;
  size_t index = kfs.size();
  for (size_t i = 0; i < kfs.size(); ++i)
    if (kfs[i].id == keyframe_id) index = i;
  if (index == kfs.size())
    return Fail("measure", "the project has no keyframe " + std::to_string(keyframe_id));
  std::optional<GrayImage> image;
  if (method == "paper" || args.Has("--snap")) {
    auto loaded = LoadGrayImage((*db)->ImagePath(index));
    if (!loaded) return Fail("measure", loaded.error().message);
    image = std::move(*loaded);
  }
  if (args.Has("--snap")) {
    const std::vector<DetectedWindow> windows = DetectWindows(*image);
    for (auto& [name, px] : {std::pair{"--from", &from}, std::pair{"--to", &to}}) {
      const CornerSnap s = SnapCorner(*image, *px, {}, &windows);
      if (!s.ok) return Fail("measure", std::string(name) + " cannot snap: " + s.error);
      *px = s.pixel;
    }
  }
  const Measurement m = method == "plane" ? MeasureOnPlane(**db, index, from, to, options)
                                          : MeasurePaper(**db, index, *image, from, to, options);
  if (!m.ok) return Fail("measure", m.error);
  std::cout << nlohmann::json{{"distance_m", m.distance_m},
                              {"sigma_m", m.sigma_m},
                              {"method", m.method},
                              {"element", m.element},
                              {"plane", m.plane_source},
                              {"from_px", {from.x(), from.y()}},
                              {"to_px", {to.x(), to.y()}},
                              {"from_in_cad",
                               {m.from_in_cad.x(), m.from_in_cad.y(), m.from_in_cad.z()}},
                              {"to_in_cad", {m.to_in_cad.x(), m.to_in_cad.y(), m.to_in_cad.z()}}}
                   .dump(2)
            << "\n";
  return 0;
}

}  // namespace plumbline::cli
