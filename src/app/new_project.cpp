#include "new_project.hpp"

#include "plumbline/cad/cad_io.hpp"

namespace plumbline::app {
namespace {

namespace fs = std::filesystem;

bool Exists(const fs::path& p) {
  std::error_code ec;
  return fs::exists(p, ec);
}

const Error kCancelled{"cancelled"};

// Runs COLMAP into `out_dir` unless a finished map is there.
Status MapWithColmap(const NewProjectForm& form, const fs::path& out_dir, ColmapOptions colmap,
                     JobProgress& progress, std::vector<std::string>* notes) {
  if (Exists(out_dir / "map.json")) {
    notes->push_back("reused the COLMAP map in " + out_dir.string() + " (delete it to map again)");
    return Ok{};
  }
  if (Exists(out_dir))
    return Error{out_dir.string() + ": exists but holds no map.json (remove it)"};
  colmap.progress = [&progress](const ColmapProgress& p) {
    progress.Set("COLMAP " + p.stage, p.done, p.total);
  };
  colmap.cancelled = [&progress] { return progress.cancelled(); };
  progress.Set("COLMAP starting", 0, 0);
  const ColmapReport r = RunColmapMapper(form.images, out_dir, colmap);
  if (r.cancelled || progress.cancelled()) return kCancelled;
  if (!r.success) return Error{r.message};
  notes->push_back("COLMAP mapped " +
                   std::to_string(r.images_in_folder - static_cast<int>(r.images_left_out.size())) +
                   " of " + std::to_string(r.images_in_folder) + " images into " +
                   out_dir.string());
  return Ok{};
}

}  // namespace

fs::path ColmapFolderFor(const fs::path& project_file) {
  return project_file.parent_path() / (project_file.stem().string() + ".colmap");
}

Status CheckNewProjectForm(const NewProjectForm& f) {
  if (f.model.empty()) return Error{"give the CAD model file (IFC, glTF, OBJ, ...)"};
  if (f.images.empty()) return Error{"give the folder of the photos or keyframes"};
  if (!f.use_colmap && f.map.empty())
    return Error{
        "give the map (a COLMAP folder, .msg, .json or plumbline map folder), or build it with "
        "COLMAP"};
  if (f.project.empty()) return Error{"give where to save the project (a .plumbline file)"};
  if (Exists(f.project))
    return Error{f.project + ": already exists (choose another name; nothing is overwritten)"};
  return Ok{};
}

Result<CreatedProject> CreateNewProject(const NewProjectForm& form, ColmapOptions colmap,
                                        JobProgress& progress) {
  if (Status s = CheckNewProjectForm(form); !s.ok()) return s.error();
  CreatedProject out;
  fs::path map = form.map;
  if (form.use_colmap) {
    // The model first, as the CLI does: a wrong model should not cost a COLMAP run.
    progress.Set("loading the model", 0, 0);
    if (Result<CadModel> cad = LoadCadModel(form.model); !cad.ok()) return cad.error();
    std::error_code ec;
    if (!fs::is_directory(form.images, ec)) return Error{form.images + ": images folder not found"};
    if (progress.cancelled()) return kCancelled;
    map = ColmapFolderFor(form.project);
    if (Status s = MapWithColmap(form, map, colmap, progress, &out.notes); !s.ok())
      return s.error();
  }
  if (progress.cancelled()) return kCancelled;
  InputCheckOptions check;
  check.progress = [&progress](int done, int total) {
    progress.Set("checking images", done, total);
  };
  progress.Set("checking the inputs", 0, 0);
  Result<NewProjectReport> made =
      MakeNewProject({form.model, form.images, map}, form.project, check);
  if (!made.ok()) return made.error();
  out.notes.insert(out.notes.end(), made->notes.begin(), made->notes.end());
  if (progress.cancelled()) return kCancelled;
  progress.Set("saving", 0, 0);
  if (Status saved = SaveProject(made->project, form.project); !saved.ok()) return saved.error();
  progress.Set("opening", 0, 0);
  Result<ProjectOpening> opening = OpenAnyProjectFile(form.project);
  if (!opening.ok()) return opening.error();
  out.opening = std::move(*opening);
  return out;
}

}  // namespace plumbline::app
