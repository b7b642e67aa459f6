// plumbline's native map JSON.
#include "fuzz_input.hpp"
#include "plumbline/slam/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = plumbline::fuzz::Scratch() / "map.json";
  plumbline::fuzz::WriteBytes(file, plumbline::fuzz::Bytes(data, size));
  plumbline::fuzz::Note(plumbline::ReadMapJson(file));
  return 0;
}
