// libFuzzer entry point of the policy harness (fuzz/harness.hpp, scripts/fuzz.sh).
#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  huauv::fuzz::run_policy(data, size);
  return 0;
}
