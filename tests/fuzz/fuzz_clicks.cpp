// The registration clicks file.
#include "fuzz_input.hpp"
#include "plumbline/registration/register.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = plumbline::fuzz::Scratch() / "clicks.json";
  plumbline::fuzz::WriteBytes(file, plumbline::fuzz::Bytes(data, size));
  plumbline::fuzz::Note(plumbline::ReadClicksJson(file));
  return 0;
}
