// plumbline texture: the photo-textured as-built model of a registered project (paper section 5.6)
// as .glb or .obj; plumbline eval texture: both methods against a site's ground truth.
#include <chrono>
#include <cstdio>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/eval/texture_methods.hpp"
#include "plumbline/texture/texture.hpp"
#include "plumbline/texture/texture_io.hpp"

namespace plumbline::cli {
namespace {

using nlohmann::json;

// A one-line progress bar on stderr, redrawn in place.
TextureProgressFn StderrProgress(const std::string& label) {
  return [label](const std::string& stage, int done, int total) {
    const int width = 30, filled = total > 0 ? width * done / total : width;
    std::fprintf(stderr, "\r%s %-7s [%s%s] %d/%d", label.c_str(), stage.c_str(),
                 std::string(filled, '#').c_str(), std::string(width - filled, '.').c_str(), done,
                 total);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

// One comma-separated list option, every occurrence, empty entries skipped.
std::vector<std::string> CommaList(const std::vector<std::string>& values) {
  std::vector<std::string> out;
  for (const std::string& list : values) {
    std::stringstream in(list);
    for (std::string entry; std::getline(in, entry, ',');)
      if (!entry.empty()) out.push_back(entry);
  }
  return out;
}

// An integer option in [lo, hi] into *out; empty or the error `key must be what`.
std::string IntOption(const Args& args, const std::string& key, long lo, long hi,
                      const std::string& what, int* out) {
  const auto v = args.Get(key);
  if (!v) return "";
  long n = 0;
  if (!ParseInt(*v, &n) || n < lo || n > hi) return key + " must be " + what;
  *out = static_cast<int>(n);
  return "";
}

// An on|off option into *out; empty or the error.
std::string OnOffOption(const Args& args, const std::string& key, bool* out) {
  const auto v = args.Get(key);
  if (!v) return "";
  if (*v != "on" && *v != "off") return key + " must be on or off";
  *out = *v == "on";
  return "";
}

// Fills options from --method, --region, --texel-size, --texel-samples, --threads, --bands,
// --cad-faces, --align, --windows; empty or an error message.
std::string ParseTextureOptions(const Args& args, TextureOptions* options) {
  if (auto m = args.Get("--method"))
    if (!ParseTextureMethod(*m, &options->method)) return "--method must be ortho or paper";
  for (const std::string& entry : CommaList(args.GetAll("--region")))
    options->region.elements.push_back(entry);
  if (auto t = args.Get("--texel-size"))
    if (!ParseDouble(*t, &options->texel_size_m) || !(options->texel_size_m >= 0.001) ||
        options->texel_size_m > 1)
      return "--texel-size must be metres per texel, 0.001 .. 1";
  for (const std::string& e :
       {IntOption(args, "--threads", 0, 256, "0 (all) .. 256", &options->threads),
        IntOption(args, "--texel-samples", 1, 8, "1 .. 8", &options->texel_samples),
        IntOption(args, "--bands", 0, 10, "0 (hard seams) .. 10", &options->blend_bands),
        OnOffOption(args, "--cad-faces", &options->region.cad_face_charts),
        OnOffOption(args, "--align", &options->align_views),
        OnOffOption(args, "--windows", &options->window_openings)})
    if (!e.empty()) return e;
  return "";
}

json ReportJson(const TextureReport& r, const TexturedModel* model = nullptr) {
  json planes = json::array();
  for (size_t i = 0; i < r.planes.size(); ++i) {
    const auto& p = r.planes[i];
    json corners = json::array();
    if (model && i < model->planes.size())
      for (const auto& c : model->planes[i].plane.CornersInCad())
        corners.push_back({c.x(), c.y(), c.z()});
    const int cad_face = model && i < model->planes.size() ? model->planes[i].plane.cad_face : -1;
    const std::string& name = p.name;
    // Window openings cut out of the plane: each hole's corners in the CAD frame (CornersInCad
    // order).
    json holes = json::array();
    if (model && i < model->planes.size()) {
      const TexturePlane& tp = model->planes[i].plane;
      for (const Eigen::AlignedBox2d& h : tp.holes) {
        json hole = json::array();
        // Plane y is downwards: (min x, min y) is the top-left corner.
        for (const Eigen::Vector2d& c : {h.min(), Eigen::Vector2d(h.max().x(), h.min().y()),
                                         h.max(), Eigen::Vector2d(h.min().x(), h.max().y())}) {
          const Eigen::Vector3d q = tp.cad_from_plane * Eigen::Vector3d(c.x(), c.y(), 0);
          hole.push_back({q.x(), q.y(), q.z()});
        }
        holes.push_back(hole);
      }
    }
    planes.push_back({{"plane", p.plane},
                      {"cad_face", cad_face},
                      {"name", name},
                      {"holes", holes},
                      {"corners_in_cad", corners},
                      {"texels", {p.width_px, p.height_px}},
                      {"candidate_views", p.candidate_views},
                      {"views_used", p.views_used},
                      {"seen_texels", p.seen_texels},
                      {"textured_texels", p.textured_texels},
                      {"ok", p.ok},
                      {"message", p.message},
                      {"seconds", p.seconds}});
    // The paper method's mosaic, composed and as predicted before compositing
    // (docs/reliability.md).
    if (r.method == TextureMethod::kPaper)
      planes.back()["mosaic"] = {
          {"composed_px", {p.mosaic_px.x(), p.mosaic_px.y()}},
          {"predicted_by_stitcher_px", {p.mosaic_stitcher_px.x(), p.mosaic_stitcher_px.y()}},
          {"predicted_by_poses_px", {p.mosaic_poses_px.x(), p.mosaic_poses_px.y()}}};
  }
  json out = {{"method", TextureMethodName(r.method)},
              {"success", r.success},
              {"message", r.message},
              {"atlas", {r.atlas_width, r.atlas_height}},
              {"coverage", r.Coverage()},
              {"seconds", r.seconds},
              {"planes", planes}};
  if (r.method == TextureMethod::kOrtho)
    out["windows"] = {{"considered", r.windows_considered},
                      {"opened", r.windows_opened},
                      {"left_closed", r.window_messages}};
  if (r.alignment.ran) {
    const ViewAlignmentReport& a = r.alignment;
    json views = json::array();
    for (const auto& v : a.views)
      views.push_back({{"keyframe", v.keyframe},
                       {"dx_px", v.dx_px},
                       {"dy_px", v.dy_px},
                       {"scale_px", v.scale_px},
                       {"roll_px", v.roll_px}});
    out["alignment"] = {{"views_aligned", a.views_aligned},
                        {"pairs_used", a.pairs_used},
                        {"patches_measured", a.patches_measured},
                        {"patches_used", a.patches_used},
                        {"median_shift_px", a.median_shift_px},
                        {"max_shift_px", a.max_shift_px},
                        {"residual_rms_px", a.residual_rms_px},
                        {"seconds", a.seconds},
                        {"views", views}};
    if (!a.unreadable_images.empty()) out["alignment"]["unreadable_images"] = a.unreadable_images;
  }
  return out;
}

// The planes left without texture and why, one a line on stderr after the run: a plane the method
// could not texture or whose texturing failed does not stop the others (texture.hpp).
void PrintPlanesWithoutTexture(const TextureReport& r) {
  std::vector<const PlaneTextureReport*> failed;
  for (const auto& p : r.planes)
    if (!p.ok) failed.push_back(&p);
  if (failed.empty()) return;
  std::fprintf(stderr, "texture: %zu of %zu planes without texture:\n", failed.size(),
               r.planes.size());
  for (const PlaneTextureReport* p : failed) {
    const bool named = p->message.rfind(p->name, 0) == 0;
    std::fprintf(stderr, "  %s%s%s\n", named ? "" : p->name.c_str(), named ? "" : ": ",
                 p->message.c_str());
  }
  for (const std::string& why : r.alignment.unreadable_images)
    std::fprintf(stderr, "texture: left out of the view alignment: %s\n", why.c_str());
}

const std::vector<std::string> kTextureValueKeys = {
    "--out",   "--method",        "--region",    "--texel-size", "--threads",
    "--bands", "--texel-samples", "--cad-faces", "--align",      "--windows"};

// Fills the options of `eval texture` (those of `texture`, --views, --supersample, --methods,
// --out, --quiet); empty or an error message.
std::string ParseEvalTextureOptions(const Args& args, TextureMethodsOptions* eval) {
  TextureOptions options;
  if (auto e = ParseTextureOptions(args, &options); !e.empty()) return e;
  eval->texture = options;
  for (const std::string& e :
       {IntOption(args, "--views", 1, 1000, "1 .. 1000", &eval->eval.views),
        IntOption(args, "--supersample", 1, 8, "1 .. 8", &eval->eval.supersample)})
    if (!e.empty()) return e;
  if (auto m = args.Get("--methods")) eval->methods = CommaList({*m});
  if (auto s = eval->Check(); !s) return s.error().message;
  eval->eval.threads = options.threads;
  if (auto dir = args.Get("--out")) eval->eval.views_dir = *dir, eval->models_dir = *dir;
  if (!args.Has("--quiet")) {
    eval->progress_for = [](const std::string& method) { return StderrProgress(method); };
    eval->log = [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); };
  }
  return "";
}

// One method's texturing report and quality figures, per view and per class too.
json MethodEvaluationJson(const MethodEvaluation& e) {
  const TextureEvalReport& q = e.quality;
  json views = json::array();
  for (const auto& v : q.views)
    views.push_back({{"psnr_db", v.psnr_db},
                     {"ssim", v.ssim},
                     {"facade_pixels", v.facade_pixels},
                     {"hole_pixels", v.hole_pixels},
                     {"edges", v.edges},
                     {"edge_max_dev_px", v.edge_max_dev_px},
                     {"truth_edge_max_dev_px", v.truth_edge_max_dev_px}});
  json class_json = json::array();
  for (const auto& c : q.classes)
    class_json.push_back({{"class", c.name}, {"pixels", c.pixels}, {"psnr_db", c.psnr_db}});
  return {{"method", e.method},
          {"texture", ReportJson(e.texture)},
          {"mean_psnr_db", q.mean_psnr_db},
          {"pooled_psnr_db", q.pooled_psnr_db},
          {"classes", class_json},
          {"mean_ssim", q.mean_ssim},
          {"facade_hole_fraction", q.facade_hole_fraction},
          {"texel_coverage", q.texel_coverage},
          {"truth_seen_texels", q.truth_seen_texels},
          {"truth_edges", q.truth_edges},
          {"edges", q.edges},
          {"edge_max_dev_px", q.edge_max_dev_px},
          {"edge_p95_dev_px", q.edge_p95_dev_px},
          {"edge_median_dev_px", q.edge_median_dev_px},
          {"edge_median_rms_px", q.edge_median_rms_px},
          {"edges_within_1px", q.edges_within_1px},
          {"edge_offset_median_px", q.edge_offset_median_px},
          {"edge_offset_p95_px", q.edge_offset_p95_px},
          {"truth_edge_max_dev_px", q.truth_edge_max_dev_px},
          {"truth_edge_p95_dev_px", q.truth_edge_p95_dev_px},
          {"truth_edge_median_dev_px", q.truth_edge_median_dev_px},
          {"truth_edge_median_rms_px", q.truth_edge_median_rms_px},
          {"views", views}};
}

// `eval texture --json`: the site, the project and every method.
json EvaluationsJson(const std::string& site, const std::string& project,
                     const std::vector<MethodEvaluation>& evaluations) {
  json results = json::array();
  for (const MethodEvaluation& e : evaluations) results.push_back(MethodEvaluationJson(e));
  return json{{"site", site}, {"project", project}, {"methods", results}};
}

// One method's row of the Markdown table.
std::string TableRow(const MethodEvaluation& e) {
  const TextureReport& report = e.texture;
  const TextureEvalReport& q = e.quality;
  int failed = 0;
  for (const auto& p : report.planes) failed += p.ok ? 0 : 1;
  char row[768];
  std::snprintf(row, sizeof row,
                "| %s | %.1f | %zu (%d failed) | %.2f / %.2f | %.3f | %.2f%% | %.2f%% | %d / %d "
                "| %.2f / %.2f / %.2f | "
                "%.2f | %.1f%% | %.2f / %.2f | %.2f / %.2f / %.2f |\n",
                e.method.c_str(), report.seconds, report.planes.size(), failed, q.mean_psnr_db,
                q.pooled_psnr_db, q.mean_ssim, 100 * q.facade_hole_fraction, 100 * q.texel_coverage,
                q.edges, q.truth_edges, q.edge_max_dev_px, q.edge_p95_dev_px, q.edge_median_dev_px,
                q.edge_median_rms_px, 100 * q.edges_within_1px, q.edge_offset_median_px,
                q.edge_offset_p95_px, q.truth_edge_max_dev_px, q.truth_edge_p95_dev_px,
                q.truth_edge_median_dev_px);
  return row;
}

// One method's line of PSNR by class with each class's share of the scored pixels.
std::string ClassesLine(const MethodEvaluation& e) {
  const TextureEvalReport& q = e.quality;
  std::ostringstream classes;
  classes << e.method << ":";
  std::int64_t class_total = 0;
  for (const auto& c : q.classes) class_total += c.pixels;
  char row[768];
  for (const auto& c : q.classes) {
    std::snprintf(row, sizeof row, "  %s %.2f dB (%.1f%%)", c.name.c_str(), c.psnr_db,
                  100.0 * c.pixels / std::max<std::int64_t>(1, class_total));
    classes << row;
  }
  classes << "\n";
  return classes.str();
}

// `eval texture` without --json: a Markdown table of the methods, then PSNR by class.
std::string EvaluationsTable(const std::vector<MethodEvaluation>& evaluations) {
  std::ostringstream table, classes;
  table << "| method | texturing s | planes | PSNR dB (mean of views / pooled) | SSIM | facade "
           "holes | "
           "texel coverage | edges (located / in truth) | edge max / p95 / median px | edge median "
           "RMS px | "
           "edges < 1 px | edge offset median / p95 px | as-built (floor) max / p95 / median px |\n"
           "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const MethodEvaluation& e : evaluations) {
    table << TableRow(e);
    classes << ClassesLine(e);
  }
  return table.str() + "\nPSNR by as-built surface (share of scored pixels):\n" + classes.str();
}

}  // namespace

int RunTexture(int argc, char** argv) {
  Args args;
  std::vector<std::string> keys = kTextureValueKeys;
  keys.push_back("--flight");
  if (auto e = ParseArgs(argc, argv, 2, keys, {"--help", "--quiet"}, &args); !e.empty())
    return Fail("texture", e);
  if (args.Has("--help") || args.positional.size() != 1 || !args.Get("--out")) {
    std::cout
        << "usage: plumbline texture PROJECT --out FILE.glb|FILE.obj [--method ortho|paper]\n"
           "                         [--region NAME,GUID,PREFIX...] [--texel-size M] [--bands N] "
           "[--threads N]\n"
           "                         [--cad-faces on|off] [--align on|off] [--windows on|off]\n"
           "                         [--flight DATE|N]\n"
           "  textures the facade planes of the region (default: the project's saved region, else "
           "every\n"
           "  plane a keyframe sees) from the registered keyframes, and (--cad-faces on, the "
           "default) the\n"
           "  CAD faces no plane covers (column and slab sides); .obj also writes FILE.mtl and\n"
           "  FILE.png; report as JSON on stdout\n";
    return args.Has("--help") ? 0 : 1;
  }
  TextureOptions options;
  if (auto e = ParseTextureOptions(args, &options); !e.empty()) return Fail("texture", e);
  const std::string project = args.positional[0];
  const std::string out = *args.Get("--out");
  {
    const std::string ext = std::filesystem::path(out).extension().string();
    if (ext != ".glb" && ext != ".obj")
      return Fail("texture", out + ": --out must end in .glb or .obj");
  }
  if (!args.Has("--quiet")) options.progress = StderrProgress("texture");
  auto db = SpatialDatabase::Open(project, args.Get("--flight").value_or(""));
  if (!db) return Fail("texture", db.error().message);
  // Without --region, the region the engineer marked in the workstation (saved in the project).
  if (options.region.elements.empty() && !(*db)->project().region.empty()) {
    options.region.elements = (*db)->project().region;
    if (!args.Has("--quiet"))
      std::fprintf(stderr, "texture: the project's region, %zu element%s\n",
                   options.region.elements.size(), options.region.elements.size() == 1 ? "" : "s");
  }
  TextureReport report;
  auto model = TextureRegion(**db, options, &report);
  if (!model) {
    if (options.progress) std::fputc('\n', stderr);  // end the progress line
    return Fail("texture", project + ": " + model.error().message);
  }
  if (auto s = WriteTexturedModel(*model, out); !s) return Fail("texture", s.error().message);
  json j = ReportJson(report, &*model);
  j["project"] = project;
  j["out"] = out;
  std::cout << j.dump(2) << "\n";
  PrintPlanesWithoutTexture(report);
  return 0;
}

int RunEvalTexture(int argc, char** argv) {
  Args args;
  std::vector<std::string> keys = kTextureValueKeys;
  keys.insert(keys.end(), {"--views", "--methods", "--supersample"});
  if (auto e = ParseArgs(argc, argv, 3, keys, {"--help", "--quiet", "--json"}, &args); !e.empty())
    return Fail("eval", e);
  if (args.Has("--help") || args.positional.size() != 2) {
    std::cout << "usage: plumbline eval texture SITE_DIR PROJECT [--views N] [--texel-size M] "
                 "[--region ...]\n"
                 "                              [--methods LIST] [--supersample N] [--cad-faces "
                 "on|off] [--out DIR]\n"
                 "                              [--align on|off] [--windows on|off] [--json]\n"
                 "  textures PROJECT by both methods (ortho, paper) and compares renders of each "
                 "from N novel\n"
                 "  viewpoints with as-built renders of the site: PSNR (per material class too), "
                 "SSIM, holes,\n"
                 "  texel coverage, window edge straightness; --methods picks from ortho, paper,\n"
                 "  reference-ortho, reference-keyframe (the truth's own texture seen along the "
                 "normal / from\n"
                 "  the best keyframe: upper bounds for a planar texture; default ortho,paper);\n"
                 "  --supersample N renders the model with N x N rays per pixel (default: as the "
                 "truth);\n"
                 "  --out DIR keeps the models (<method>.glb) and the renders\n";
    return args.Has("--help") ? 0 : 1;
  }
  TextureMethodsOptions eval;
  if (auto e = ParseEvalTextureOptions(args, &eval); !e.empty()) return Fail("eval", e);
  auto evaluations = EvaluateTextureMethods(args.positional[0], args.positional[1], eval);
  if (!evaluations) return Fail("eval", evaluations.error().message);
  if (args.Has("--json"))
    std::cout << EvaluationsJson(args.positional[0], args.positional[1], *evaluations).dump(2)
              << "\n";
  else
    std::cout << EvaluationsTable(*evaluations);
  return 0;
}

}  // namespace plumbline::cli
