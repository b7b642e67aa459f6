// A site folder's site.json and ground_truth.json, split at the part marker.
#include "fuzz_input.hpp"
#include "plumbline/inputs/site.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  namespace fz = plumbline::fuzz;
  const auto parts = fz::Parts(fz::Bytes(data, size), 2);
  const auto dir = fz::Scratch();
  fz::WriteBytes(dir / "site.json", parts[0]);
  if (!parts[1].empty()) fz::WriteBytes(dir / "ground_truth.json", parts[1]);
  plumbline::fuzz::Note(plumbline::LoadSite(dir));
  return 0;
}
