// A .bcfzip from another tool.
#include "fuzz_input.hpp"
#include "plumbline/bcf/bcf.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = plumbline::fuzz::Scratch() / "topics.bcfzip";
  plumbline::fuzz::WriteBytes(file, plumbline::fuzz::Bytes(data, size));
  plumbline::fuzz::Note(plumbline::ReadBcf(file));
  return 0;
}
