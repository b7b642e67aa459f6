// plumbline relink: point a project at inputs that moved, after checking they are the same model
// and images (issue 12).
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "json_out.hpp"
#include "plumbline/inputs/project_inputs.hpp"

namespace plumbline::cli {

int RunRelink(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--model", "--images"}, {"--help"}, &args); !e.empty())
    return Fail("relink", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout
        << "usage: plumbline relink PROJECT [--model FILE] [--images DIR]\n"
           "  points PROJECT at a moved model or images folder; the model must have the project's\n"
           "  elements, the images the map's names and sizes. Without options: says what is "
           "missing.\n";
    return args.Has("--help") ? 0 : 1;
  }
  const std::string file = args.positional[0];
  auto project = LoadProject(file);
  if (!project) return Fail("relink", project.error().message);
  RelinkInputs in{args.Get("--model").value_or(""), args.Get("--images").value_or("")};
  if (in.model.empty() && in.images_dir.empty()) {
    std::cout << nlohmann::json{{"project", file}, {"missing", MissingJson(*project, file)}}.dump(2)
              << "\n";
    return 0;
  }
  auto done = RelinkProject(*project, file, in);
  if (!done) return Fail("relink", done.error().message);
  if (auto s = SaveProject(*project, file,
                           {.expected_revision = project->revision, .writer = "plumbline relink"});
      !s)
    return Fail("relink", s.error().message);
  std::cout << nlohmann::json{{"project", file},
                              {"relinked", *done},
                              {"missing", MissingJson(*project, file)}}
                   .dump(2)
            << "\n";
  return 0;
}

}  // namespace plumbline::cli
