// The STEP text facts of an IFC file (units, placements, storeys).
#include "fuzz_input.hpp"
#include "plumbline/cad/ifc_text.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  plumbline::fuzz::Note(
      plumbline::ParseIfcText(std::string(plumbline::fuzz::Bytes(data, size)), "fuzz.ifc"));
  return 0;
}
