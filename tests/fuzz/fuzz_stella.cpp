// A stella_vslam map database (msgpack).
#include "fuzz_input.hpp"
#include "plumbline/slam/map_io.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = plumbline::fuzz::Scratch() / "map.msg";
  plumbline::fuzz::WriteBytes(file, plumbline::fuzz::Bytes(data, size));
  plumbline::fuzz::Note(plumbline::ReadStellaMsgpack(file));
  return 0;
}
