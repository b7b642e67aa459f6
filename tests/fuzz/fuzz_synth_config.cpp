// A synthetic-site configuration (the JSON of a preset or --config file).
#include "fuzz_input.hpp"
#include "plumbline/inputs/site_config.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  plumbline::fuzz::Note(
      plumbline::ParseSiteConfig(std::string(plumbline::fuzz::Bytes(data, size)), "fuzz"));
  return 0;
}
