// `plumbline eval texture` (issue 7, item 3): texture a registered project of a synthetic site by
// each method and score every model against the site's as-built renders from the same novel views.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "plumbline/eval/texture_eval.hpp"
#include "plumbline/texture/texture.hpp"
#include "plumbline/util/result.hpp"

namespace plumbline {

struct TextureMethodsOptions {
  // From ortho, paper, reference-ortho, reference-keyframe (the truth's own texture seen along
  // the normal / from the best keyframe: the upper bounds of a planar texture).
  std::vector<std::string> methods = {"ortho", "paper"};
  TextureOptions texture;   // method and progress are set per method
  TextureEvalOptions eval;  // views_prefix is set per method
  // When set, each method's model is written there as <method>.glb (and the renders,
  // eval.views_dir).
  std::filesystem::path models_dir;
  // The progress callback for one method's texturing (by its name); empty: none.
  std::function<TextureProgressFn(const std::string& method)> progress_for;
  // A line for each long stage; empty: quiet.
  std::function<void(const std::string& line)> log;

  Status Check() const;
};

struct MethodEvaluation {
  std::string method;
  TextureReport texture;  // the reference methods: success, seconds and one entry per plane only
  TextureEvalReport quality;
};

// Every method in order. Errors: the site or project unreadable, a site without ground truth,
// texturing or writing a model failed (the message names the file).
Result<std::vector<MethodEvaluation>> EvaluateTextureMethods(const std::filesystem::path& site_dir,
                                                             const std::filesystem::path& project,
                                                             TextureMethodsOptions options);

}  // namespace plumbline
