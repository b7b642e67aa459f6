// plumbline: the command-line dispatcher over the core library (no logic lives here).
#include <malloc.h>

#include <cstdio>
#include <cstring>
#include <iostream>
#include <string>

#include "commands.hpp"

namespace {

void Usage() {
  std::cout <<
      R"(plumbline - construction inspection through a spatial database

usage: plumbline <command> [options]

commands:
  info FILE_OR_SITE       JSON summary of a CAD model, a SLAM map, a site folder or a project
  synth --out DIR         generate a synthetic inspection site with exact ground truth
        [--preset tiny|sample|paper|large | --config FILE] [--set key=value ...]
        [--model CAD_FILE] [--force] [--threads N]
  new PROJECT --model FILE --images DIR (--map PATH | --mapper colmap) [--video FILE]
                          an unregistered project from the engineer's own files, all checked
  map --images DIR --out MAP_DIR [--video FILE]
                          a map from photos or a video, with COLMAP as the mapper
  register PROJECT --clicks FILE [--method paper|refined]
                          align the project's map to its CAD model from four clicks, in place
  register SITE_DIR --out PROJECT [--clicks FILE] [--map PATH] [--method paper|refined]
                          the same for a synthetic site folder, saved as a new project
  add-flight PROJECT --images DIR (--map PATH | --mapper colmap) --date YYYY-MM-DD --clicks FILE
                          a later flight over the same building, registered and kept beside the others
  history PROJECT [--element NAME] [--json]
                          each window's state and size through the flights, and what changed when
  place PROJECT --clicks FILE [--clicks FILE ...]
                          place keyframes the check excluded by clicks of their own
  relink PROJECT [--model FILE] [--images DIR]
                          point a project at moved inputs (checked to be the same)
  planes PROJECT [--threshold M]
                          fit planes to the registered map and keep them in the project
  measure PROJECT --keyframe K --from u,v --to u,v
                          the real distance between two clicks on a keyframe
  eval paper SITE_DIR [--click-noise PX] [--json]
                          the paper's experiment (Tables 1-3, Figure 6) on a site with ground truth
  inspect PROJECT [--out DIR] [--tolerance M] [--truth SITE_DIR]
                          every window measured in its best views against the design
  report PROJECT --out DIR [--formats bcf,html,csv] [--tolerance M] [--bcf-version 2.1|3.0]
                          the findings as BCF topics (photo, camera, IfcGuid), HTML and CSV
  texture PROJECT --out FILE.glb|FILE.obj [--method ortho|paper] [--region ...] [--texel-size M]
                          the photo-textured as-built model of the region's facade planes
  eval clicks SITE_DIR --image NAME --out FILE
                          the clicks an engineer would make in that keyframe, from the truth
  eval click-faults SITE_DIR [--keyframes N] [--json]   faulty clicks: refused, right or WRONG
  eval texture SITE_DIR PROJECT [--views N]
                          both texturing methods against the site's ground truth (PSNR, SSIM, holes)
  query PROJECT (--ray ox,oy,oz,dx,dy,dz | --point X,Y,Z | --element NAME) [--top K]
                          the images that show an element, best first

A project may hold several flights (add-flight); query, measure, planes, inspect, report,
texture, place and info take --flight DATE|N (default: the latest).
'plumbline <command> --help' shows a command's options.
)";
}

}  // namespace

namespace {

// glibc maps every allocation over its (adaptive) threshold, 128 KiB to 32 MiB, with a fresh mmap
// and gives it back on free, so the many image-sized buffers of a batch command (decoded keyframes,
// texture patches, pyramids) are page-faulted in anew each time: 9.5 % of `texture`'s samples were
// in the kernel. Kept in the heap instead, and trimmed only past 1 GiB free (the same settings
// through GLIBC_TUNABLES, two pairs of runs), `texture` on the paper site took 6.47 -> 5.50 s and
// 5.57 -> 5.01 s, peak RSS +40 MiB. A command runs once and exits.
void KeepLargeAllocationsInTheHeap() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
}

}  // namespace

int main(int argc, char** argv) {
  KeepLargeAllocationsInTheHeap();
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h") ||
      !std::strcmp(argv[1], "help")) {
    Usage();
    return argc < 2 ? 1 : 0;
  }
  const std::string command = argv[1];
  try {
    if (command == "info") return plumbline::cli::RunInfo(argc, argv);
    if (command == "synth") return plumbline::cli::RunSynth(argc, argv);
    if (command == "register") return plumbline::cli::RunRegister(argc, argv);
    if (command == "new") return plumbline::cli::RunNew(argc, argv);
    if (command == "add-flight") return plumbline::cli::RunAddFlight(argc, argv);
    if (command == "history") return plumbline::cli::RunHistory(argc, argv);
    if (command == "place") return plumbline::cli::RunPlace(argc, argv);
    if (command == "relink") return plumbline::cli::RunRelink(argc, argv);
    if (command == "map") return plumbline::cli::RunMap(argc, argv);
    if (command == "query") return plumbline::cli::RunQuery(argc, argv);
    if (command == "planes") return plumbline::cli::RunPlanes(argc, argv);
    if (command == "measure") return plumbline::cli::RunMeasure(argc, argv);
    if (command == "texture") return plumbline::cli::RunTexture(argc, argv);
    if (command == "eval" && argc > 2 && !std::strcmp(argv[2], "texture"))
      return plumbline::cli::RunEvalTexture(argc, argv);
    if (command == "eval" && argc > 2 && !std::strcmp(argv[2], "clicks"))
      return plumbline::cli::RunEvalClicks(argc, argv);
    if (command == "eval" && argc > 2 && !std::strcmp(argv[2], "click-faults"))
      return plumbline::cli::RunEvalClickFaults(argc, argv);
    if (command == "eval") return plumbline::cli::RunEval(argc, argv);
    if (command == "inspect") return plumbline::cli::RunInspect(argc, argv);
    if (command == "report") return plumbline::cli::RunReport(argc, argv);
  } catch (const std::exception& e) {
    // A programmer error (failed check) still gets a message and a non-zero exit, not an abort.
    return plumbline::cli::Fail(command.c_str(), std::string("internal error: ") + e.what());
  }
  std::cerr << "plumbline: unknown command '" << command << "' (see plumbline --help)\n";
  return 1;
}
