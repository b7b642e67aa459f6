#include "wizard.hpp"

#include <cmath>
#include <limits>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/measure.hpp"
#include "plumbline/metric/register_project.hpp"
#include "plumbline/project/project_paths.hpp"
#include "plumbline/slam/map_io.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline::app {

const char* WizardKindName(WizardKind kind) {
  switch (kind) {
    case WizardKind::kSite:
      return "site";
    case WizardKind::kProject:
      return "project";
    case WizardKind::kAgain:
      return "again";
    case WizardKind::kPlace:
      return "place";
  }
  return "?";
}

Result<std::shared_ptr<const WizardSession>> OpenSiteSession(
    const std::filesystem::path& site_dir) {
  Result<Site> site = LoadSite(site_dir);
  if (!site.ok()) return site.error();
  Result<SlamMap> map = ReadSlamMap(site->map_colmap);
  if (!map.ok()) return map.error();
  if (map->keyframes.size() < 2)
    return Error{site->map_colmap.string() + ": the map has " +
                 std::to_string(map->keyframes.size()) + " keyframes; registration needs two"};
  Result<CadModel> cad = LoadCadModel(site->cad_model);
  if (!cad.ok()) return cad.error();
  auto session = std::make_shared<WizardSession>();
  session->source = site->dir.string();
  // Absolute, as `plumbline register` keeps them: the project may be saved anywhere.
  session->site_dir = std::filesystem::absolute(site->dir).lexically_normal().string();
  session->cad_model = std::filesystem::absolute(site->cad_model).lexically_normal().string();
  session->images_dir = std::filesystem::absolute(site->images_dir).lexically_normal().string();
  session->map_source = std::filesystem::absolute(site->map_colmap).lexically_normal().string();
  session->cad_fingerprint = CadFingerprint(*cad);
  session->map = std::move(*map);
  session->cad = std::move(*cad);
  session->scene = std::make_unique<RayCaster>(session->cad);
  return std::shared_ptr<const WizardSession>(std::move(session));
}

std::shared_ptr<WizardSession> SessionFromProject(const ProjectData& project, const CadModel& cad,
                                                  const std::string& source, WizardKind kind) {
  auto session = std::make_shared<WizardSession>();
  session->kind = kind;
  session->source = source;
  // Relative inputs are relative to the project file's folder (project.hpp); the new project is
  // saved where the engineer says, so they are made absolute here.
  const std::filesystem::path base = std::filesystem::absolute(source).parent_path();
  auto resolve = [&base](const std::string& p) {
    return p.empty() || std::filesystem::path(p).is_absolute()
               ? p
               : (base / p).lexically_normal().string();
  };
  session->site_dir = resolve(project.site_dir);
  session->cad_model = resolve(project.cad_model);
  session->images_dir = resolve(project.images_dir);
  session->map_source = resolve(project.map_source);
  session->cad_fingerprint =
      project.cad_fingerprint.empty() ? CadFingerprint(cad) : project.cad_fingerprint;
  session->map = project.map;
  session->cad = cad;
  session->scene = std::make_unique<RayCaster>(session->cad);
  return session;
}

Result<std::shared_ptr<const WizardSession>> SessionFromUnregisteredProject(
    const ProjectData& project, const std::filesystem::path& file) {
  auto absolute = [&file](const std::string& stored) {
    const std::filesystem::path p = ResolveInputPath(stored, file);
    return p.empty() ? std::string() : std::filesystem::absolute(p).lexically_normal().string();
  };
  const std::string map_source = absolute(project.map_source);
  if (Status usable = CheckMapUsable(project.map,
                                     map_source.empty() ? file : std::filesystem::path(map_source));
      !usable.ok())
    return usable.error();
  auto session = std::make_shared<WizardSession>();
  session->kind = WizardKind::kProject;
  session->source = file.string();
  session->site_dir = absolute(project.site_dir);
  session->cad_model = absolute(project.cad_model);
  session->images_dir = absolute(project.images_dir);
  session->map_source = map_source;
  Result<CadModel> cad = LoadCadModel(session->cad_model);
  if (!cad.ok()) return cad.error();
  session->cad_fingerprint =
      project.cad_fingerprint.empty() ? CadFingerprint(*cad) : project.cad_fingerprint;
  session->kept_measurements = project.measurements;
  session->kept_region = project.region;
  session->map = project.map;
  session->cad = std::move(*cad);
  session->scene = std::make_unique<RayCaster>(session->cad);
  return std::shared_ptr<const WizardSession>(std::move(session));
}

std::string DefaultClicksPath(const std::string& out_path) {
  if (out_path.empty()) return "clicks.json";
  const std::filesystem::path p(out_path);
  return (p.parent_path() / (p.stem().string() + ".clicks.json")).string();
}

std::optional<SnappedVertex> SnapToVertex(const WizardSession& session,
                                          const Eigen::Vector3d& origin,
                                          const Eigen::Vector3d& direction) {
  const std::optional<RayHit> hit = session.scene->FirstHit(origin, direction);
  if (!hit || hit->element < 0) return std::nullopt;
  const CadElement& e = session.cad.elements[hit->element];
  SnappedVertex s;
  s.element = hit->element;
  s.snap_distance_m = std::numeric_limits<double>::infinity();
  for (const Eigen::Vector3d& v : e.vertices) {
    const double d = (v - hit->point).norm();
    if (d < s.snap_distance_m) s.snap_distance_m = d, s.vertex_in_cad = v;
  }
  if (!std::isfinite(s.snap_distance_m)) return std::nullopt;
  return s;
}

std::vector<std::vector<Eigen::Vector2d>> ReprojectEdges(const Camera& camera,
                                                         const Rigid3d& cam_from_cad,
                                                         const RayCaster& scene,
                                                         const std::vector<float>& edges,
                                                         int samples) {
  std::vector<std::vector<Eigen::Vector2d>> out;
  const Eigen::Vector3d centre = cam_from_cad.Center();
  const double margin = 0.05 * std::max(camera.width, camera.height);
  for (std::size_t i = 0; i + 5 < edges.size(); i += 6) {
    const Eigen::Vector3d a(edges[i], edges[i + 1], edges[i + 2]),
        b(edges[i + 3], edges[i + 4], edges[i + 5]);
    std::vector<Eigen::Vector2d> run;
    for (int j = 0; j <= samples; ++j) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(j) / samples);
      const Eigen::Vector3d p_in_cam = cam_from_cad * p;
      std::optional<Eigen::Vector2d> px;
      // The distortion polynomial folds back far outside the field of view: only points in front
      // and within a generous cone are projected.
      if (p_in_cam.z() > 0.05 && std::abs(p_in_cam.x() / p_in_cam.z()) < 2 &&
          std::abs(p_in_cam.y() / p_in_cam.z()) < 2)
        px = camera.Project(p_in_cam);
      bool visible = px && px->x() > -margin && px->y() > -margin &&
                     px->x() < camera.width + margin && px->y() < camera.height + margin;
      if (visible) {
        // Hidden when the model is hit before the point; 2 cm of slack for the edge's own faces.
        const Eigen::Vector3d d = p - centre;
        visible = !scene.Occluded(centre, d.normalized(), 0, d.norm() - 0.02);
      }
      if (visible) {
        run.push_back(*px);
      } else {
        if (run.size() >= 2) out.push_back(std::move(run));
        run.clear();
      }
    }
    if (run.size() >= 2) out.push_back(std::move(run));
  }
  return out;
}

Result<WizardResult> RunWizardRegistration(const WizardSession& session,
                                           const RegistrationClicks& clicks,
                                           const std::vector<float>& edge_positions) {
  WizardResult w;
  const Keyframe* keyframe = session.map.FindKeyframe(clicks.keyframe);
  if (!keyframe) return Error{"the map has no keyframe " + std::to_string(clicks.keyframe)};
  w.keyframe_index = static_cast<int>(keyframe - session.map.keyframes.data());
  // The project the engineer will accept: as `plumbline register` then `plumbline planes` make it
  // (every keyframe checked against the model before the planes: a relocalised run moves its
  // points). The session's images_dir is absolute.
  ProjectData project;
  project.site_dir = session.site_dir;
  project.cad_model = session.cad_model;
  project.images_dir = session.images_dir;
  project.map = session.map;
  RegisterProjectOptions options;
  options.fit_planes = true;
  const RegisterProjectReport r =
      RegisterProject(project, session.cad, *session.scene, clicks, session.images_dir, options);
  w.report = r.registration;
  if (!w.report.success) return w;
  if (!r.check.error.empty()) return Error{"keyframe check: " + r.check.error};
  w.project = std::move(project);
  w.keyframe_counts = r.check.counts;
  if (Status checked_clicks = AddClickChecks(w, session, clicks, edge_positions);
      !checked_clicks.ok())
    return checked_clicks.error();
  return w;
}

Status AddClickChecks(WizardResult& w, const WizardSession& session,
                      const RegistrationClicks& clicks, const std::vector<float>& edge_positions) {
  const Keyframe& keyframe = session.map.keyframes[w.keyframe_index];
  const Camera* camera = session.map.FindCamera(keyframe.camera_id);
  if (!camera)
    return Error{"keyframe " + std::to_string(keyframe.id) + " names a camera the map lacks"};
  const Rigid3d& cam_from_cad = w.project.keyframe_cam_from_cad[w.keyframe_index];
  double sum_sq = 0;
  for (int i = 0; i < 4; ++i) {
    const std::optional<Eigen::Vector2d> px = camera->Project(cam_from_cad * clicks.cad_points[i]);
    w.predicted_px[i] =
        px.value_or(Eigen::Vector2d::Constant(std::numeric_limits<double>::quiet_NaN()));
    w.residuals_px[i] =
        px ? (*px - clicks.pixels[i]).norm() : std::numeric_limits<double>::infinity();
    sum_sq += w.residuals_px[i] * w.residuals_px[i];
  }
  w.rms_px = std::sqrt(sum_sq / 4);
  w.edges_px = ReprojectEdges(*camera, cam_from_cad, *session.scene, edge_positions);
  return Ok{};
}

Result<int> RemeasureUnderNewRegistration(ProjectData& project, const CadModel& cad) {
  if (project.measurements.empty()) return 0;
  auto db = SpatialDatabase::FromData(project, cad);
  if (!db) return db.error();
  int failed = 0;
  for (ProjectMeasurement& m : project.measurements) {
    const Keyframe* keyframe = project.map.FindKeyframe(m.keyframe_id);
    const Measurement now =
        keyframe ? MeasureOnPlane(**db,
                                  static_cast<std::size_t>(keyframe - project.map.keyframes.data()),
                                  m.from_px, m.to_px)
                 : Measurement{};
    if (!now.ok) {
      ++failed;
      continue;
    }
    m.distance_m = now.distance_m;
    m.sigma_m = now.sigma_m;
    m.method = now.method;
    m.element = now.element;
  }
  return failed;
}

}  // namespace plumbline::app
