// plumbline query: click-to-query on a registered project — which images show this element?
// Output is JSON on stdout; errors are {"error": "..."} on stdout and exit 2.
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline::cli {
namespace {

using nlohmann::json;

int JsonFail(const std::string& message) {
  // Replace invalid UTF-8 (a garbled element name) rather than throw while reporting the error.
  std::cout << json{{"error", message}}.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
  std::cerr << "plumbline query: error: " << message << "\n";
  return 2;
}

json V(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

int RunQuery(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--ray", "--point", "--element", "--top", "--flight"},
                         {"--help"}, &args);
      !e.empty())
    return JsonFail(e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout << "usage: plumbline query PROJECT (--ray ox,oy,oz,dx,dy,dz | --point X,Y,Z | "
                 "--element NAME)"
                 " [--top K] [--flight DATE|N]\n  CAD frame, metres. Prints the hit, the element, "
                 "the snapped "
                 "vertex, the nearest\n"
                 "  map point, the paper's source keyframe and the ranked views.\n";
    return args.Has("--help") ? 0 : 1;
  }
  const int modes = !!args.Get("--ray") + !!args.Get("--point") + !!args.Get("--element");
  if (modes != 1) return JsonFail("give exactly one of --ray, --point, --element");
  QueryOptions options;
  if (auto k = args.Get("--top")) {
    long top = 0;
    if (!ParseInt(*k, &top) || top < 0 || top > 100000)
      return JsonFail("--top needs a number >= 0");
    options.top_k = static_cast<int>(top);
  }
  auto db = SpatialDatabase::Open(args.positional[0], args.Get("--flight").value_or(""));
  if (!db) return JsonFail(db.error().message);

  QueryResult r;
  std::vector<double> v;
  if (auto ray = args.Get("--ray")) {
    if (!ParseNumberList(*ray, 6, &v)) return JsonFail("--ray expects ox,oy,oz,dx,dy,dz");
    r = QueryRay(**db, {v[0], v[1], v[2]}, {v[3], v[4], v[5]}, options);
  } else if (auto point = args.Get("--point")) {
    if (!ParseNumberList(*point, 3, &v)) return JsonFail("--point expects X,Y,Z");
    r = QueryPoint(**db, {v[0], v[1], v[2]}, options);
  } else {
    r = QueryElement(**db, *args.Get("--element"), options);
  }
  if (!r.ok) return JsonFail(r.error);

  json views = json::array();
  for (const RankedView& view : r.views)
    views.push_back({{"keyframe", view.keyframe},
                     {"image", view.image},
                     {"score", view.score},
                     {"visible_fraction", view.visible_fraction},
                     {"whole", view.whole},
                     {"pixels_per_metre", view.pixels_per_metre},
                     {"viewing_angle_deg", view.viewing_angle_deg}});
  json out = {
      {"element", {{"name", r.element_name}, {"type", r.element_type}, {"guid", r.element_guid}}},
      {"snapped_vertex", V(r.snapped_vertex)},
      {"nearest_map_point",
       {{"id", r.nearest_point_id}, {"distance_m", r.nearest_point_distance_m}}},
      {"source_keyframe", r.source_keyframe},
      {"views", views},
      {"views_exhaustive", r.views_exhaustive},
      {"face",
       {{"corners",
         {V(r.face.corners[0]), V(r.face.corners[1]), V(r.face.corners[2]), V(r.face.corners[3])}},
        {"normal", V(r.face.normal)}}}};
  out["hit"] = r.has_hit ? json{{"point", V(r.hit.point)},
                                {"normal", V(r.hit.normal)},
                                {"distance_m", r.hit.distance}}
                         : json(nullptr);
  std::cout << out.dump(2, ' ', false, json::error_handler_t::replace) << "\n";
  return 0;
}

}  // namespace plumbline::cli
