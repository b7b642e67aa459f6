#include "controller.hpp"
#include "glm_eigen.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>

#include "corner_snap_hook.hpp"
#include "plumbline/metric/measure.hpp"
#include "plumbline/util/utc_time.hpp"

namespace plumbline::app {
namespace {

std::string Format(const char* format, double a, double b = 0) {
  char text[128];
  std::snprintf(text, sizeof(text), format, a, b);
  return text;
}

}  // namespace

void Controller::ReportError(std::string message) {
  s_.status = message;
  s_.errors.push_back(std::move(message));
}

void Controller::ClearSelection() {
  s_.has_selection = false;
  s_.selection = QueryResult{};
  s_.thumbnails.clear();
  thumbnail_job_.Cancel();  // the cleared selection's thumbnails
  thumbnails_to_upload_.clear();
  s_.flights.then_and_now.clear();
  flight_thumbnail_job_.Cancel();
  flight_thumbnails_to_upload_.clear();
}

void Controller::FitView() {
  if (!s_.db) return;
  const Eigen::AlignedBox3d box = s_.db->cad().Bounds();
  if (box.isEmpty()) return;
  s_.camera.SetUp(Glm(s_.db->cad().up_axis));
  s_.camera.Fit(Glm(box.min()), Glm(box.max()));
}

void Controller::QueryAtScreen(double x, double y) {
  if (!s_.db) return;
  const PickRay ray = s_.camera.RayThrough(x, y, s_.view3d);
  QueryResult result = QueryRay(*s_.db, Eig(ray.origin_in_cad), Eig(ray.direction_in_cad));
  if (!result.ok || !result.has_hit || result.element < 0) {
    // Empty space is not an error: the click clears the selection, as in any 3D viewer.
    ClearSelection();
    s_.status =
        "nothing under the cursor" + (result.error.empty() ? "" : " (" + result.error + ")");
    return;
  }
  Select(std::move(result));
}

void Controller::QueryByName(const std::string& name_or_guid) {
  if (!s_.db) return ReportError("search: no project is open");
  if (name_or_guid.empty()) return;
  QueryResult result = QueryElement(*s_.db, name_or_guid);
  if (!result.ok) return ReportError("search: " + result.error);
  Select(std::move(result));
  FocusOnElement(s_.selection.element_name);
}

bool Controller::FocusOnElement(const std::string& name_or_guid) {
  // The open project's model, or the one the registration wizard shows.
  const CadModel* cad = s_.db               ? &s_.db->cad()
                        : s_.wizard.session ? &s_.wizard.session->cad
                                            : nullptr;
  if (!cad) return false;
  const std::optional<std::size_t> element = cad->FindElement(name_or_guid);
  if (!element) return false;
  const ElementFace face = s_.db ? OutwardFace(*s_.db, static_cast<int>(*element))
                                 : OutwardFace(*cad, static_cast<int>(*element));
  const Eigen::AlignedBox3d& box = cad->elements[*element].bbox;
  const double radius = box.isEmpty() ? 1.0 : std::max(0.5 * box.diagonal().norm(), 0.5);
  Eigen::Vector3d outward = face.normal;
  if (outward.squaredNorm() < 1e-12) outward = cad->up_axis;
  // A little above the face's normal, so that a facade is seen in context.
  s_.camera.LookAt(Glm(face.centre), Glm(outward.normalized() + 0.25 * cad->up_axis), 3.0 * radius);
  return true;
}

void Controller::Select(QueryResult result) {
  s_.has_selection = true;
  s_.selection = std::move(result);
  const QueryResult& q = s_.selection;
  s_.status = "selected " + q.element_name + " (" + std::to_string(q.views.size()) + " views)";
  s_.thumbnails.assign(q.views.size(), Thumbnail{});
  std::vector<std::filesystem::path> paths;
  for (std::size_t i = 0; i < q.views.size(); ++i) {
    s_.thumbnails[i].keyframe_index = s_.KeyframeIndex(q.views[i].keyframe);
    paths.push_back(s_.thumbnails[i].keyframe_index >= 0
                        ? s_.db->ImagePath(s_.thumbnails[i].keyframe_index)
                        : std::filesystem::path());
  }
  if (!paths.empty()) {
    thumbnail_job_.Start("loading thumbnails", [paths]() -> Result<ThumbnailImages> {
      ThumbnailImages out;
      for (const std::filesystem::path& p : paths) {
        Result<RgbaImage> image = LoadThumbnail(p, 160);
        out.errors.push_back(image.ok() ? "" : image.error().message);
        out.images.push_back(image.ok() ? std::optional<RgbaImage>(std::move(*image))
                                        : std::nullopt);
      }
      return out;
    });
  }
  // The best ranked view; without any, the paper's answer (the nearest map point's source).
  int best =
      q.views.empty() ? s_.KeyframeIndex(q.source_keyframe) : s_.thumbnails.front().keyframe_index;
  if (best >= 0) {
    ShowKeyframe(best);
  } else {
    s_.status += "; no keyframe shows it";
  }
  StartThenAndNow();  // the same window in every flight
}

void Controller::ShowKeyframe(int k) {
  if (k < 0 || k >= KeyframeCount()) return;
  if (s_.shown.index == k && (s_.shown.loaded || s_.shown.loading)) return;
  s_.shown = ShownKeyframe{};
  s_.shown.index = k;
  s_.shown.image_path = ImagePathOf(k).string();
  s_.shown.loading = true;
  s_.image_view.zoom = 0;  // fit the new image
  s_.image_view.magnifier_valid = false;
  if (s_.pending.active && s_.pending.keyframe_index != k) CancelPendingMeasurement();
  windows_job_.Cancel();  // windows of the keyframe shown before
  image_to_upload_.reset();
  const std::filesystem::path path = s_.shown.image_path;
  image_job_.Start("loading " + path.filename().string(),
                   [path] { return LoadKeyframeImage(path); });
}

void Controller::SetWindowsOverlay(bool on) {
  s_.layers.windows = on;
  if (on && s_.shown.loaded && !s_.shown.windows_done && !s_.shown.windows_running)
    StartWindowDetection();
}

void Controller::SetMode(Mode mode) {
  s_.mode = mode;
  CancelPendingMeasurement();
}

void Controller::SetLayer(bool Layers::*layer, bool on) {
  if (layer == &Layers::windows) return SetWindowsOverlay(on);
  s_.layers.*layer = on;
}

void Controller::StartWindowDetection() {
  s_.shown.windows_running = true;
  GrayImage gray = shown_gray_;
  windows_job_.Start("detecting windows", [gray]() -> Result<std::vector<DetectedWindow>> {
    return DetectWindows(gray);
  });
}

void Controller::ClickImage(const Eigen::Vector2d& clicked_px) {
  if (s_.mode == Mode::kRegister) return WizardClickImage(clicked_px);
  if (s_.mode != Mode::kMeasure || !s_.db || !s_.shown.loaded) return;
  if (clicked_px.x() < -0.5 || clicked_px.y() < -0.5 || clicked_px.x() > s_.shown.width - 0.5 ||
      clicked_px.y() > s_.shown.height - 0.5) {
    s_.status = "the click is outside the image";
    return;
  }
  Eigen::Vector2d px = clicked_px;
  std::string snap_note;
  if (s_.layers.corner_snap) {
    // Detected window corners are preferred by the snap when the overlay has found them.
    const SnappedClick snapped =
        SnapClickToCorner(shown_gray_, px, s_.shown.windows_done ? &s_.shown.windows : nullptr);
    px = snapped.pixel;
    snap_note = "; " + snapped.note;
  }
  const int k = s_.shown.index;
  if (k < 0 || k >= KeyframeCount()) return;
  if (!s_.pending.active || s_.pending.keyframe_index != k) {
    s_.pending = {true, k, px};
    s_.status = Format("first point at (%.2f, %.2f); click the second", px.x(), px.y()) + snap_note;
    return;
  }
  const Eigen::Vector2d from = s_.pending.from_px;
  s_.pending = PendingMeasurement{};
  const Measurement m = MeasureOnPlane(*s_.db, static_cast<std::size_t>(k), from, px);
  if (!m.ok) return ReportError("measurement on " + s_.shown.image_path + ": " + m.error);
  ProjectMeasurement saved;
  std::int64_t next_id = 1;
  for (const ProjectMeasurement& e : s_.measurements) next_id = std::max(next_id, e.id + 1);
  saved.id = next_id;
  saved.keyframe_id = s_.db->project().map.keyframes[k].id;
  saved.from_px = from;
  saved.to_px = px;
  saved.distance_m = m.distance_m;
  saved.sigma_m = m.sigma_m;
  saved.method = m.method;
  saved.element = m.element;
  saved.created = UtcNowIso8601();
  s_.measurements.push_back(saved);
  s_.measurements_unsaved = true;
  ++revision_;
  s_.status = Format("measured %.4f m +- %.1f mm", m.distance_m, 1000 * m.sigma_m) + " on " +
              (m.element.empty() ? std::string("a plane") : m.element) + " (" + m.plane_source +
              ")" + snap_note;
}

void Controller::CancelPendingMeasurement() { s_.pending = PendingMeasurement{}; }

void Controller::DeleteMeasurement(std::size_t i) {
  if (i >= s_.measurements.size()) return;
  s_.measurements.erase(s_.measurements.begin() + static_cast<std::ptrdiff_t>(i));
  s_.measurements_unsaved = true;
  ++revision_;
}

void Controller::Save() {
  if (!s_.db) return ReportError("save: no project is open");
  if (save_job_.busy()) return;
  s_.saving = true;
  saving_revision_ = revision_;
  saving_generation_ = s_.db_generation;
  auto db = s_.db;
  auto measurements = s_.measurements;
  saving_region_revision_ = s_.region.revision();
  auto region = RegionNames(s_.db->cad(), s_.region);
  const std::string path = s_.project_path;
  const std::string revision = file_revision_;
  auto base_measurements = file_measurements_;
  auto base_region = file_region_;
  save_job_.Start("saving " + path, [=]() -> Result<SaveOutcome> {
    ProjectData project = db->project();  // the database is immutable: copy, then add
    project.measurements = measurements;
    project.region = region;
    project.revision = revision;
    // Another program (plumbline planes, a second window) may have saved the file since this
    // window read it: then this window's edits go onto that version, and nothing of it is lost.
    const ProjectChange redo = [&](ProjectData& on_disk) -> Status {
      MergeWorkstationEdits(on_disk, base_measurements, measurements, base_region, region);
      return Ok{};
    };
    ProjectSaveReport report;
    if (Status s = SaveProjectMerging(project, path, redo, {.writer = "plumbline window"}, &report);
        !s.ok())
      return s.error();
    return SaveOutcome{report.revision, report.merges, measurements, region};
  });
}

}  // namespace plumbline::app
