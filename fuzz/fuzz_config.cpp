// libFuzzer entry point of the config harness (fuzz/harness.hpp, scripts/fuzz.sh).
#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  huauv::fuzz::run_config(data, size);
  return 0;
}
