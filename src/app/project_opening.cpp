#include "project_opening.hpp"

#include <chrono>

namespace plumbline::app {

Result<OpenedProject> OpenProjectFile(const std::string& path, const std::string& flight) {
  const auto start = std::chrono::steady_clock::now();
  Result<std::unique_ptr<SpatialDatabase>> db = SpatialDatabase::Open(path, flight);
  if (!db.ok()) return Error{db.error().message};
  OpenedProject opened;
  opened.mesh = BuildModelMesh((*db)->cad());
  if (opened.mesh.triangle_count() == 0)
    return Error{path + ": the CAD model " + (*db)->cad().source + " has no triangles to show"};
  opened.db = std::shared_ptr<const SpatialDatabase>(std::move(*db));
  opened.path = path;
  opened.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return opened;
}

Result<ProjectOpening> OpenAnyProjectFile(const std::string& path, const std::string& flight) {
  Result<ProjectData> project = LoadProject(path);
  if (!project.ok()) return project.error();
  if (Status chosen = SelectFlight(*project, flight); !chosen)
    return Error{path + ": " + chosen.error().message};
  ProjectOpening out;
  out.path = path;
  out.flight = flight;
  out.missing = MissingInputs(*project, path);
  if (!out.missing.empty()) {
    out.kind = ProjectOpening::Kind::kMissingInputs;
    return out;
  }
  if (project->registered) {
    Result<OpenedProject> opened = OpenProjectFile(path, flight);
    if (!opened.ok()) return opened.error();
    out.opened = std::move(*opened);
    return out;
  }
  Result<std::shared_ptr<const WizardSession>> session =
      SessionFromUnregisteredProject(*project, path);
  if (!session.ok()) return Error{path + ": " + session.error().message};
  out.kind = ProjectOpening::Kind::kUnregistered;
  out.session = std::move(*session);
  out.mesh = BuildModelMesh(out.session->cad);
  if (out.mesh.triangle_count() == 0)
    return Error{path + ": the CAD model " + out.session->cad_model + " has no triangles to show"};
  return out;
}

Result<ProjectOpening> RelinkAndOpen(const std::string& path, const RelinkInputs& inputs,
                                     std::vector<std::string>* relinked,
                                     const std::string& flight) {
  Result<ProjectData> project = LoadProject(path);
  if (!project.ok()) return project.error();
  if (Status chosen = SelectFlight(*project, flight); !chosen)
    return Error{path + ": " + chosen.error().message};
  Result<std::vector<std::string>> done = RelinkProject(*project, path, inputs);
  if (!done.ok()) return done.error();
  if (Status saved = SaveProject(
          *project, path, {.expected_revision = project->revision, .writer = "plumbline window"});
      !saved.ok())
    return saved.error();
  if (relinked) *relinked = std::move(*done);
  return OpenAnyProjectFile(path, flight);
}

}  // namespace plumbline::app
