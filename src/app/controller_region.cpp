// The Controller's inspection region (paper Figure 2a) and texturing it (section 5.6): marking
// elements, box selection, the region a project saved, and the texturing job's progress and
// result (issue 7 item 4).
#include <algorithm>
#include <cstdio>

#include "controller.hpp"
#include "glm_eigen.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline::app {
namespace {

std::string CountText(std::size_t n) {
  return std::to_string(n) + (n == 1 ? " element" : " elements");
}

}  // namespace

void Controller::ToggleRegionElement(int element) {
  if (!s_.db || element < 0 || element >= static_cast<int>(s_.db->cad().elements.size())) return;
  const bool added = s_.region.Toggle(element) && s_.region.Contains(element);
  s_.status = std::string(added ? "region: added " : "region: removed ") +
              s_.db->cad().elements[element].name + " (" + CountText(s_.region.size()) + ")";
}

void Controller::SelectRegionBox(const ScreenRect& box, bool remove) {
  if (!s_.db) return;
  int changed = 0;
  for (int e : ElementsInScreenBox(*s_.db, s_.camera, s_.view3d, box))
    changed += remove ? s_.region.Remove(e) : s_.region.Add(e);
  s_.status = std::string("region: ") + (remove ? "removed " : "added ") +
              CountText(static_cast<std::size_t>(changed)) + " in the box (" +
              CountText(s_.region.size()) + " in the region)";
}

void Controller::ClearRegion() {
  if (s_.region.Clear()) s_.status = "region cleared: texturing takes every facade plane";
}

void Controller::AdoptRegion() {
  std::vector<std::string> missing;
  s_.region = RegionFromNames(s_.db->cad(), s_.db->project().region, &missing);
  if (missing.empty()) {
    s_.region.MarkSaved(s_.region.revision());
  } else {
    // Left unsaved: the window's region lacks them, and saving takes them out of the file.
    std::string names;
    for (std::size_t i = 0; i < missing.size() && i < 5; ++i) names += (i ? ", " : "") + missing[i];
    if (missing.size() > 5) names += ", ...";
    ReportError("region: " + CountText(missing.size()) +
                " of the project's region not in the model " + s_.db->cad().source + " (" + names +
                "); left out");
  }
  // A new project has no textured model yet; its fly-through starts at its own scale.
  if (s_.fly.active) LeaveFlyThrough();
  s_.texturing.ResetKeepingOptions();
  textured_to_upload_.reset();
  const Eigen::AlignedBox3d box = s_.db->cad().Bounds();
  const Eigen::Vector3d up = s_.db->cad().up_axis;
  if (!box.isEmpty()) {
    s_.fly.camera.SetScene(Glm(up), Glm(box.min()), Glm(box.max()));
    // Crossing the model takes about 15 s at the start speed.
    s_.fly.speed_m_per_s = std::clamp(box.diagonal().norm() / 15.0, 0.5, 20.0);
  }
}

void Controller::SetTexturingOptions(double texel_size_m, bool paper_method) {
  s_.texturing.texel_size_m = texel_size_m;
  s_.texturing.paper_method = paper_method;
}

void Controller::StartTexturing() {
  if (!s_.db) return ReportError("texture: no project is open");
  if (texture_job_.busy()) return;
  TextureOptions options;
  options.method = s_.texturing.paper_method ? TextureMethod::kPaper : TextureMethod::kOrtho;
  options.texel_size_m = s_.texturing.texel_size_m;
  options.region.elements = RegionNames(s_.db->cad(), s_.region);
  // One core stays with the window, so that it keeps drawing while the texels are computed.
  options.threads = std::max(1, ThreadCount(0) - 1);
  if (Status s = options.Check(); !s) return ReportError("texture: " + s.error().message);
  texture_progress_ = std::make_shared<TextureProgress>();
  s_.texturing.running = true;
  s_.texturing.stage = "starting";
  s_.texturing.done = s_.texturing.total = 0;
  s_.texturing.seconds = 0;
  s_.status = "texturing " +
              (options.region.elements.empty()
                   ? std::string("every facade plane")
                   : "the region (" + CountText(options.region.elements.size()) + ")") +
              " ...";
  auto db = s_.db;
  auto progress = texture_progress_;
  const int generation = s_.db_generation;
  texture_job_.Start("texturing", [db, options, progress, generation] {
    return RunTexturing(db, options, progress, generation);
  });
}

void Controller::CancelTexturing() {
  if (texture_progress_) texture_progress_->Cancel();
  texture_job_.Cancel();
  if (s_.texturing.running) s_.status = "texturing cancelled";
  s_.texturing.running = false;
}

void Controller::PollTexturing() {
  Texturing& t = s_.texturing;
  if (texture_job_.busy() && texture_progress_) {
    texture_progress_->Get(&t.stage, &t.done, &t.total);
    t.seconds = texture_job_.seconds();
  }
  std::optional<Result<TexturingResult>> r = texture_job_.Poll();
  if (!r) return;
  t.running = false;
  if (!r->ok()) return ReportError("texture: " + r->error().message);
  TexturingResult& result = r->value();
  if (result.db_generation != s_.db_generation) return;  // made for a project no longer open
  const TextureReport& report = result.report;
  t.has_model = true;
  t.planes = static_cast<int>(report.planes.size());
  t.failed_planes = 0;
  for (const PlaneTextureReport& p : report.planes) {
    if (p.ok) continue;
    ++t.failed_planes;
    ReportError("texture: " + p.name + " left untextured: " + p.message);
  }
  t.atlas_width = report.atlas_width;
  t.atlas_height = report.atlas_height;
  t.coverage = report.Coverage();
  t.run_seconds = report.seconds;
  t.region_size = result.region_size;
  char text[200];
  std::snprintf(text, sizeof(text), "%d charts%s, atlas %dx%d, %.1f%% of seen texels, %.1f s",
                t.planes, t.failed_planes ? " (some failed)" : "", t.atlas_width, t.atlas_height,
                100 * t.coverage, t.run_seconds);
  t.summary = text;
  s_.status = std::string("textured ") + text + "; T flies through it";
  textured_to_upload_ = std::move(result.model);
}

std::shared_ptr<const TexturedModel> Controller::TakeTexturedModel() {
  return std::exchange(textured_to_upload_, nullptr);
}

}  // namespace plumbline::app
