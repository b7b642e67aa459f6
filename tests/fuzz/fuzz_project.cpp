// A project file: the bytes are the SQLite database image, written to a file and opened.
#include "fuzz_input.hpp"
#include "plumbline/project/project.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const auto file = plumbline::fuzz::Scratch() / "site.plumbline";
  plumbline::fuzz::WriteBytes(file, plumbline::fuzz::Bytes(data, size));
  plumbline::fuzz::Note(plumbline::LoadProject(file));
  return 0;
}
