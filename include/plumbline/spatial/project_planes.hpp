// Plane fitting of a registered project's aligned map (paper section 5.3), kept in the project:
// the planes and each point's plane. One place for the conversion the CLI and tests share.
#pragma once

#include "plumbline/planes/plane_fit.hpp"
#include "plumbline/project/project.hpp"

namespace plumbline {

// Fits planes to project->point_in_cad (leaving out the points that only keyframes the check
// excluded observe: point_plane -1) and replaces project->planes and project->point_plane.
// The project must be registered (a programmer error otherwise).
PlaneFitReport FitProjectPlanes(ProjectData* project, const PlaneFitOptions& options = {});

}  // namespace plumbline
