// libFuzzer entry point of the h5 harness (fuzz/harness.hpp, scripts/fuzz.sh).
#include <H5public.h>

#include "fuzz/harness.hpp"

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  // HDF5 hands blocks over its free lists' default limits (64 KiB a list) back to malloc at each
  // file close, and ASan's allocator maps and unmaps those large ones afresh at each open: most of
  // an execution went to page faults. Unlimited free lists keep them; the readers are unchanged.
  H5set_free_list_limits(-1, -1, -1, -1, -1, -1);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  huauv::fuzz::run_h5(data, size);
  return 0;
}
