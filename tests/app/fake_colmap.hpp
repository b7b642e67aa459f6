// A fake `colmap` for the workstation's tests (as tests/inputs/colmap_mapper_test.cpp fakes it): a
// bash script that prints COLMAP 3.8's progress lines and, from model_converter, writes the tiny
// site's own COLMAP text model, so that the map it "makes" fits the site's images. Every call is
// appended to <dir>/calls.txt. With sleep_at = a subcommand, that step prints one progress line
// and sleeps 30 s (to be cancelled).
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

namespace plumbline::testing {

inline std::filesystem::path WriteFakeColmap(const std::filesystem::path& dir,
                                             const std::filesystem::path& colmap_text_model,
                                             const std::string& sleep_at = "") {
  std::filesystem::create_directories(dir);
  const std::filesystem::path script = dir / "colmap";
  std::ofstream out(script);
  out << "#!/bin/bash\n"
      << "CALLS='" << (dir / "calls.txt").string() << "'\nMODEL='" << colmap_text_model.string()
      << "'\nSLEEP_AT='" << sleep_at << "'\n"
      << R"SH(echo "$*" >> "$CALLS"
cmd=$1; shift
arg() { local want=$1; shift; while [ $# -gt 0 ]; do [ "$1" = "$want" ] && { echo "$2"; return; }; shift; done; }
n=$(grep -v '^#' "$MODEL/images.txt" | awk 'NR % 2 == 1' | wc -l)
if [ "$cmd" = "$SLEEP_AT" ]; then echo "Processed file [1/$n]"; sleep 30; fi
case $cmd in
  feature_extractor)
    touch "$(arg --database_path "$@")"
    for i in $(seq 1 $n); do echo "Processed file [$i/$n]"; done;;
  sequential_matcher|exhaustive_matcher)
    for i in $(seq 1 $n); do echo "Matching image [$i/$n] in 0.010s"; done;;
  mapper)
    out=$(arg --output_path "$@"); mkdir -p "$out/0"
    printf "\x$(printf %02x $n)\x00\x00\x00\x00\x00\x00\x00" > "$out/0/images.bin"
    echo "Initializing with image pair #1 and #2"
    for r in $(seq 3 $n); do echo "Registering image #$r ($r)"; done;;
  model_converter)
    out=$(arg --output_path "$@"); cp "$MODEL"/cameras.txt "$MODEL"/images.txt "$MODEL"/points3D.txt "$out/";;
  *) echo "unknown command $cmd" >&2; exit 2;;
esac
)SH";
  out.close();
  std::filesystem::permissions(script, std::filesystem::perms::owner_all);
  return script;
}

}  // namespace plumbline::testing
