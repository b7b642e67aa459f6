#include "texture_job.hpp"

namespace plumbline::app {

Result<TexturingResult> RunTexturing(std::shared_ptr<const SpatialDatabase> db,
                                     TextureOptions options,
                                     std::shared_ptr<TextureProgress> progress, int db_generation) {
  options.progress = [progress](const std::string& stage, int done, int total) {
    progress->Set(stage, done, total);
  };
  options.cancelled = [progress] { return progress->cancelled(); };
  TexturingResult out;
  out.db_generation = db_generation;
  out.region_size = options.region.elements.size();
  Result<TexturedModel> model = TextureRegion(*db, options, &out.report);
  if (!model.ok()) return model.error();
  out.model = std::make_shared<const TexturedModel>(std::move(*model));
  return out;
}

}  // namespace plumbline::app
