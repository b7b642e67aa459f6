// plumbline new: an unregistered project from the engineer's own files — the CAD model, the
// folder of photos (or a video) and their map, or COLMAP run to make one. Everything is checked
// before the project is written (issue 12).
#include <iostream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "mapping.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/inputs/project_inputs.hpp"

namespace plumbline::cli {

nlohmann::json ColmapReportJson(const ColmapReport& r);  // cmd_map.cpp

namespace {

namespace fs = std::filesystem;

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

}  // namespace

int RunNew(int argc, char** argv) {
  Args args;
  std::vector<std::string> keys = MappingValueKeys();
  keys.insert(keys.end(), {"--model", "--images", "--map", "--mapper"});
  std::vector<std::string> flags = MappingFlagKeys();
  flags.insert(flags.end(), {"--help", "--force"});
  if (auto e = ParseArgs(argc, argv, 2, keys, flags, &args); !e.empty()) return Fail("new", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout
        << "usage: plumbline new PROJECT --model FILE --images DIR (--map PATH | --mapper colmap)\n"
           "                     [--video FILE [--every N] [--max-frames K]] [--force]\n"
           "                     [--matcher sequential|exhaustive] [--camera-model MODEL] "
           "[--threads N]\n"
           "                     [--camera-params P1,P2,... [--fixed-intrinsics]]\n"
           "  writes an unregistered project: the CAD model (IFC, glTF, OBJ, ...), the images and\n"
           "  their map (a COLMAP model folder, a stella_vslam .msg, a plumbline .json or a\n"
           "  plumbline map folder). --mapper colmap builds the map into PROJECT's folder\n"
           "  (<name>.colmap/, reused when there). --video writes its frames to DIR first.\n"
           "  Next: plumbline register PROJECT --clicks FILE.\n";
    return args.Has("--help") ? 0 : 1;
  }
  const fs::path project_file = args.positional[0];
  const auto model = args.Get("--model"), images = args.Get("--images");
  const auto map = args.Get("--map"), mapper = args.Get("--mapper");
  if (!model)
    return Fail("new", "--model FILE is required (the CAD/BIM model: IFC, glTF, OBJ, ...)");
  if (!images)
    return Fail("new", "--images DIR is required (the folder of the photos or keyframes)");
  if (map.has_value() == mapper.has_value())
    return Fail("new",
                "give the map (--map PATH) or a mapper to make one (--mapper colmap), not both");
  if (mapper && *mapper != "colmap") return Fail("new", "--mapper must be colmap");
  if (Exists(project_file) && !args.Has("--force"))
    return Fail("new", project_file.string() + ": already exists (--force replaces it)");
  ColmapOptions colmap;
  VideoFramesOptions video;
  if (auto e = ParseMappingOptions(args, &colmap, &video); !e.empty()) return Fail("new", e);

  // The model first: a wrong model should not cost a COLMAP run.
  if (auto cad = LoadCadModel(*model); !cad) return Fail("new", cad.error().message);
  nlohmann::json out;
  if (auto v = args.Get("--video")) {
    if (auto e = ExtractFramesWithProgress(*v, *images, video); !e.empty()) return Fail("new", e);
    out["video"] = *v;
  }
  std::error_code ec;
  if (!fs::is_directory(*images, ec)) return Fail("new", *images + ": images folder not found");
  fs::path map_path = map.value_or("");
  if (mapper) {
    map_path = project_file.parent_path() / (project_file.stem().string() + ".colmap");
    if (Exists(map_path / "map.json")) {
      out["notes"].push_back("reused the COLMAP map in " + map_path.string() +
                             " (delete it to map again)");
    } else {
      if (Exists(map_path))
        return Fail("new", map_path.string() + ": exists but holds no map.json (remove it)");
      const ColmapReport r = MapWithProgress(*images, map_path, colmap);
      if (!r.success) return Fail("new", r.message);
      out["colmap"] = ColmapReportJson(r);
    }
  }

  InputCheckOptions check;
  check.progress = [](int done, int total) {
    if (done == total || done % 100 == 0)
      std::fprintf(stderr, "plumbline: images checked %d/%d\n", done, total);
  };
  auto made = MakeNewProject({*model, *images, map_path}, project_file, check);
  if (!made) return Fail("new", made.error().message);
  if (auto s = SaveProject(made->project, project_file, {.writer = "plumbline new"}); !s)
    return Fail("new", s.error().message);
  const SlamMap& m = made->project.map;
  out["project"] = project_file.string();
  out["registered"] = false;
  out["model"] = {{"file", *model},
                  {"elements", made->cad_elements},
                  {"triangles", made->cad_triangles},
                  {"fingerprint", made->project.cad_fingerprint}};
  out["map"] = {{"source", made->project.map_source},
                {"keyframes", m.keyframes.size()},
                {"points", m.points.size()},
                {"cameras", m.cameras.size()}};
  out["images"] = {{"folder", *images}, {"checked", made->images_checked}};
  for (const std::string& note : made->notes) out["notes"].push_back(note);
  out["next"] = "plumbline register " + project_file.string() + " --clicks FILE";
  std::cout << out.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
