// Opening a project file in the workstation, whatever state it is in (issue 12): a registered
// project opens for inspection; one made from files and not registered yet opens in the
// registration wizard; one whose model or images folder is not where it says opens neither and
// the window asks where they went (Locate...). No GL here: jobs run these, tests call them.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "model_mesh.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "wizard.hpp"

namespace plumbline::app {

struct OpenedProject {
  std::shared_ptr<const SpatialDatabase> db;
  ModelMesh mesh;
  double seconds = 0;
  std::string path;  // the project file it was read from
};

// Reads a registered project file and builds its model mesh (File > Open, the wizard's Accept).
// `flight`: which of its flights (SelectFlight's selector; "" the latest).
Result<OpenedProject> OpenProjectFile(const std::string& path, const std::string& flight = "");

// An input of a project that is not where the project says.
struct ProjectOpening {
  enum class Kind { kRegistered, kUnregistered, kMissingInputs };
  Kind kind = Kind::kRegistered;
  std::string path;
  OpenedProject opened;                          // kRegistered
  std::shared_ptr<const WizardSession> session;  // kUnregistered
  ModelMesh mesh;                                // kUnregistered: the session's model
  std::vector<MissingInput> missing;             // kMissingInputs (MissingInputs, in its order)
  std::string flight;                            // the flight asked for ("" the latest)
};

// Reads `path` and opens it as what it is (above). Errors: the project's own (missing, not a
// project, ...), a model that does not load, a map that cannot be registered.
Result<ProjectOpening> OpenAnyProjectFile(const std::string& path, const std::string& flight = "");

// Locate...: points the project at a moved input after RelinkProject has checked it is the same
// model (fingerprint) or the same images (names and sizes), saves it, and opens it again. The
// project file is untouched when the check fails. `relinked`: what RelinkProject says it did.
// `flight`: the flight whose images are relinked and which opens ("" the latest).
Result<ProjectOpening> RelinkAndOpen(const std::string& path, const RelinkInputs& inputs,
                                     std::vector<std::string>* relinked,
                                     const std::string& flight = "");

}  // namespace plumbline::app
