// A COLMAP text model: cameras.txt, images.txt, points3D.txt, split at the part marker.
#include "fuzz_input.hpp"
#include "plumbline/slam/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = plumbline::fuzz;
  const auto parts = fz::Parts(fz::Bytes(data, size), 3);
  const auto dir = fz::Scratch();
  fz::WriteBytes(dir / "cameras.txt", parts[0]);
  fz::WriteBytes(dir / "images.txt", parts[1]);
  fz::WriteBytes(dir / "points3D.txt", parts[2]);
  plumbline::fuzz::Note(plumbline::ReadColmapText(dir));
  return 0;
}
