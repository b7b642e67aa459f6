// CAD model from bytes: the first byte picks the format (IFC, glb, glTF, OBJ, PLY, STL), the rest
// is the file assimp reads.
#include "fuzz_input.hpp"
#include "plumbline/cad/cad_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  static const char* kExtensions[] = {".ifc", ".glb", ".gltf", ".obj", ".ply", ".stl"};
  const auto file = plumbline::fuzz::Scratch() / (std::string("model") + kExtensions[data[0] % 6]);
  plumbline::fuzz::WriteBytes(file, plumbline::fuzz::Bytes(data + 1, size - 1));
  plumbline::fuzz::Note(plumbline::LoadCadModel(file));
  return 0;
}
