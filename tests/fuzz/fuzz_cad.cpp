// CAD model from bytes: the first byte picks the format (IFC, glb, glTF, OBJ, PLY, STL), the rest
// is the file assimp reads.
#include "fuzz_input.hpp"
#include "plumbline/cad/cad_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {".ifc", ".glb", ".gltf", ".obj", ".ply", ".stl"};
  const auto file = plumbline::fuzz::Scratch() / (std::string("model") + kExtensions[data[0] % 6]);
  plumbline::fuzz::WriteBytes(file, plumbline::fuzz::Bytes(data + 1, size - 1));
  plumbline::CadLoadOptions options;
  options.cache_dir.clear();  // every input is new: a cache would only fill the disk
#ifdef PLUMBLINE_LIBFUZZER
  // libFuzzer sees coverage of this process only, so it reads here; assimp's own crashes then end
  // the run, and scripts/fuzz.sh runs this harness in libFuzzer's fork mode to go on past them.
  // The regression replay (make test) reads in a child, as plumbline does.
  options.isolate = false;
#endif
  plumbline::fuzz::Note(plumbline::LoadCadModel(file, options));
  return 0;
}
