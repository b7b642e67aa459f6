// Texturing the inspection region from the workstation (paper section 5.6, issue 7 item 4): what
// the engineer chose, how far the background run is (TextureOptions::progress), and what the last
// run made. Plain data in the AppState; the run itself is the Controller's job
// (controller_region.cpp), the model on the GPU the TexturedPainter's.
#pragma once

#include <cstddef>
#include <string>

namespace plumbline::app {

struct Texturing {
  // Options the Region panel offers (the rest are TextureOptions' defaults).
  double texel_size_m = 0.01;
  bool paper_method = false;  // TextureMethod::kPaper instead of kOrtho

  // The run in progress, from the progress callback.
  bool running = false;
  std::string stage;  // "planes", "align", "ortho", "stitch", "windows", "atlas"
  int done = 0, total = 0;
  double seconds = 0;

  // The last finished run; `has_model` while its model is the one the fly-through shows.
  bool has_model = false;
  int planes = 0, failed_planes = 0;
  int atlas_width = 0, atlas_height = 0;
  double coverage = 0;  // TextureReport::Coverage
  double run_seconds = 0;
  std::size_t region_size = 0;  // elements in the region it textured; 0 = every facade plane
  std::string summary;          // one line for the panel

  // Another project opened: no run and no model, the engineer's options kept.
  void ResetKeepingOptions() {
    Texturing fresh;
    fresh.texel_size_m = texel_size_m;
    fresh.paper_method = paper_method;
    *this = fresh;
  }
};

}  // namespace plumbline::app
