#include "plumbline/eval/texture_methods.hpp"

#include <chrono>
#include <optional>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/spatial/spatial_database.hpp"
#include "plumbline/synth/building.hpp"
#include "plumbline/texture/texture_io.hpp"

namespace plumbline {
namespace {

bool IsReference(const std::string& method) {
  return method == "reference-ortho" || method == "reference-keyframe";
}

// The reference texture of a layout: rendered from the as-built scene, timed as texturing is.
MethodEvaluation ReferenceModel(const std::string& name, const TexturedModel& layout,
                                const Site& site, const RayCaster& asbuilt_scene, int threads,
                                TexturedModel* model) {
  MethodEvaluation e;
  e.method = name;
  const auto start = std::chrono::steady_clock::now();
  *model = RenderReferenceTexture(
      layout, site, asbuilt_scene,
      name == "reference-ortho" ? ReferenceTexture::kOrthographic : ReferenceTexture::kBestKeyframe,
      2, threads);
  e.texture.success = true;
  e.texture.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  e.texture.planes.resize(model->planes.size());
  return e;
}

}  // namespace

Status TextureMethodsOptions::Check() const {
  if (methods.empty()) return Error{"--methods names no method"};
  for (const std::string& m : methods)
    if (m != "ortho" && m != "paper" && !IsReference(m))
      return Error{"--methods: unknown method '" + m +
                   "' (ortho, paper, reference-ortho, reference-keyframe)"};
  if (Status s = texture.Check(); !s) return Error{"texture." + s.error().message};
  if (Status s = eval.Check(); !s) return Error{"eval." + s.error().message};
  return Ok{};
}

Result<std::vector<MethodEvaluation>> EvaluateTextureMethods(const std::filesystem::path& site_dir,
                                                             const std::filesystem::path& project,
                                                             TextureMethodsOptions o) {
  if (auto s = o.Check(); !s) return s.error();
  auto site = LoadSite(site_dir);
  if (!site) return site.error();
  if (!site->has_ground_truth)
    return Error{site->dir.string() + ": the site has no ground_truth.json"};
  auto asbuilt = LoadCadModel(site->asbuilt_model);
  if (!asbuilt) return asbuilt.error();
  RemapToSynthMaterials(*asbuilt);  // the file's material order -> the renderer's materials
  auto db = SpatialDatabase::Open(project.string());
  if (!db) return db.error();
  const RayCaster asbuilt_scene(*asbuilt);
  if (o.log) o.log("eval texture: rendering " + std::to_string(o.eval.views) + " as-built views");
  const TruthViews truth = RenderTruthViews(*site, asbuilt_scene, o.eval);

  std::vector<MethodEvaluation> out;
  std::optional<TexturedModel> ortho_model;  // the layout of the reference textures
  for (const std::string& name : o.methods) {
    MethodEvaluation e;
    e.method = name;
    std::optional<TexturedModel> model;
    if (!IsReference(name) || !ortho_model) {
      ParseTextureMethod(name == "paper" ? "paper" : "ortho", &o.texture.method);
      o.texture.progress =
          o.progress_for ? o.progress_for(TextureMethodName(o.texture.method)) : nullptr;
      auto m = TextureRegion(**db, o.texture, &e.texture);
      if (!m) return Error{project.string() + ": " + m.error().message};
      if (o.texture.method == TextureMethod::kOrtho) ortho_model = *m;
      model = std::move(*m);
    }
    if (IsReference(name)) {
      if (o.log) o.log("eval texture: " + name + " texture from the as-built scene");
      model.emplace();
      e = ReferenceModel(name, *ortho_model, *site, asbuilt_scene, o.texture.threads, &*model);
    }
    if (!o.models_dir.empty())
      if (auto s = WriteGlb(*model, o.models_dir / (name + ".glb")); !s) return s.error();
    o.eval.views_prefix = name;
    e.quality = EvaluateTexture(*site, *asbuilt, asbuilt_scene, truth, *model, o.eval);
    out.push_back(std::move(e));
  }
  return out;
}

}  // namespace plumbline
