// The fuzz harnesses (fuzz/harness.hpp) in the ordinary build: every seed of fuzz/corpus/, a
// real file, is accepted; every input a fuzzer found (tests/data/fuzz/<harness>/) is refused
// with the message its fix gives, where it crashed or broke an invariant before.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "fuzz/harness.hpp"

namespace fs = std::filesystem;
using namespace huauv::fuzz;

namespace {

using Harness = std::string (*)(const std::uint8_t*, std::size_t);

struct Named {
  const char* name;
  Harness run;
};
const Named kHarnesses[] = {{"config", run_config}, {"checkpoint", run_checkpoint}, {"policy", run_policy}, {"h5", run_h5}};

std::vector<std::uint8_t> bytes_of(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

std::string run_file(Harness h, const fs::path& p) {
  const auto b = bytes_of(p);
  return h(b.data(), b.size());
}

Harness harness(const std::string& name) {
  for (const auto& h : kHarnesses)
    if (name == h.name) return h.run;
  return nullptr;
}

// A found input and what the fixed huauv says of it (a part of the message), or nullptr where
// the fixed huauv accepts it and the harness's invariants hold.
struct Find {
  const char* harness;
  const char* file;  // under tests/data/fuzz/<harness>/
  const char* refusal;
};
const std::vector<Find> kFinds = {
    // Found while writing the harnesses, before the fuzzers ran:
    // aliases of aliases, 564 bytes that stand for 10^9 values, took minutes of CPU to walk;
    {"config", "alias_bomb", "c0.yaml: the YAML expands to more than 100000 values"},
    {"config", "alias_bomb_set", ": the YAML expands to more than 100000 values"},
    // an update credit of 1e20 per step never ran down (x - 1 == x past 2^53): training hung;
    {"config", "updates_per_step_1e20", "agent.updates_per_step: must be in [0, 1000], got 1e20"},
    // a crafted checkpoint (checksum recomputed) with an infinite update credit: resume hung.
    {"checkpoint", "update_credit_inf", "fuzz.ckpt: training counters out of range"},
    // Found by fuzz_config in 27,030 executions: a scenario file whose only test is air_water
    // read back, stored, with env 1's water_air too (the dump no longer read back to itself).
    {"config", "stored_tests_merged", nullptr},
    // Found by fuzz_config after 3,753 executions: an alias inside its own anchor; the node
    // count's walk recursed until the stack ran out (ASan: stack-overflow).
    {"config", "alias_in_own_anchor", "c0.yaml: the YAML nests more than 100 levels deep"},
    // Found by fuzz_config after 899,532 executions (632,477 of its campaign): a scenario name
    // of bytes that are not UTF-8, with a carriage return and NULs; the dump wrote another name.
    {"config", "name_not_utf8", "scenario.name: expected one line of printable UTF-8 text, got not UTF-8 (byte 0xFD at 1)"},
    // Found by fuzz_h5 after 256 executions: a format-1 eval file whose global heap has a free
    // space of size 0; HDF5 1.10 walked it for good (huauv report hung, SIGTERM or not).
    {"h5", "global_heap_hang", "eval/e.h5: attribute 'kind' of / (HDF5: driver read request failed"},
    // Found by fuzz_h5 after 2,391 executions: an object header whose size asks HDF5 for 8 TiB.
    // HDF5 reported the failed malloc; ASan aborted on it (fuzz/harness.cpp sets its options).
    // Since the header sizes are checked before HDF5 allocates for them (continuation_4gib):
    {"h5", "header_size_8tib",
     "eval/e.h5: /: corrupt object header (object header continuation past the end of the file)"},
    // Found by fuzz_h5 after 14,258 executions (7,134 of its campaign): a format-1 file whose
    // version-1 root header (no checksum) holds an attribute whose dataspace is 64,008 bytes long
    // in a 64-byte message; HDF5 1.10 copied the value from past the header's heap block (ASan:
    // heap-buffer-overflow in H5O_attr_decode). Such headers are checked before an object opens.
    {"h5", "attr_value_past_header",
     "eval/e.h5: /: corrupt object header (attribute's name, datatype and dataspace past its message)"},
    // Found by fuzz_h5 after 2,553 executions of the next campaign and 3,818 of the one after:
    // format-1 files whose root header sent HDF5 1.10 to a wild pointer: a link info message
    // whose fractal heap address holds no heap (H5F__accum_read, from H5G__obj_get_linfo); a
    // string attribute whose heap ID names an object its global heap lacks (H5HG_read). Both
    // are checked with the header, before any lookup in the group.
    {"h5", "link_info_wild", "eval/e.h5: /: corrupt object header (link info names no fractal heap at its address)"},
    {"h5", "heap_read_wild",
     "eval/e.h5: /: corrupt object header (attribute's variable-length value not in its global heap)"},
    // Found by fuzz_h5 after 10,757 executions of its campaign (about 32,400 in all): a format-1
    // training file whose column claims 2^43 rows; the reader allocated for them (ASan: out of
    // memory, 64 TiB). Refused now: no column of huauv's holds more values than its file's bytes
    // deflated at deflate's best. (The harness then reports the report's refusal.)
    {"h5", "column_larger_than_file", "eval: no huauv eval files found"},
    // Found by fuzz_h5 after 2,217 executions of its campaign (about 34,700 in all): a format-1
    // root header's continuation (its message size damaged to 0, which HDF5 ignores) of 4 GiB at
    // an address past the file; HDF5 allocated the 4 GiB before reading (libFuzzer: out of
    // memory). Every chunk of a header is checked against the file before HDF5 loads it; since
    // every message of a version-1 header is checked, the walk stops earlier, at a message whose
    // flags HDF5 1.10 would take for a shared message's.
    {"h5", "continuation_4gib", "eval/e.h5: /: corrupt object header (message flags 16 (shared or unknown))"},
    // Found by fuzz_h5 after 8,961 executions of its campaign (about 43,600 in all): a format-1
    // string attribute whose variable-length datatype states 6 bytes, not a heap ID's 16;
    // H5A__read copied 16 (ASan: heap-buffer-overflow). The element sizes of attributes are checked.
    {"h5", "vlen_size_6",
     "eval/e.h5: /: corrupt object header (attribute's variable-length datatype of 6 bytes, not 16)"},
    // Found by fuzz_h5 after 6,693 executions of its campaign (about 50,300 in all): a format-1
    // string attribute whose base type, a 1-byte integer, states a size of 1,128,726,529 bytes;
    // HDF5 took 3.3 GB and 8 s converting its 3 characters (libFuzzer: RSS over 4 GB). Number
    // types, and a string's base type, must be 1, 2, 4 or 8 bytes with their bits inside them.
    {"h5", "vlen_base_size", "eval/e.h5: /: corrupt object header (attribute's number datatype of 1128726529 bytes)"},
    // Found by fuzz_h5 after about 2,800 executions of the test command's 20 s (on a clean clone;
    // a campaign found it too, after about 8,000): the header check read 0 bytes into an empty
    // buffer, memset on its null data pointer (UBSan). A read of nothing returns at once now;
    // the truncated file is HDF5's to refuse.
    {"h5", "superblock_read_empty", "eval/e.h5 for reading (HDF5: truncated file: eof = 7777"},
};

}  // namespace

TEST(FuzzCorpus, EverySeedIsAccepted) {
  for (const auto& h : kHarnesses) {
    const fs::path dir = fs::path(HUAUV_SOURCE_DIR) / "fuzz" / "corpus" / h.name;
    int n = 0;
    for (const auto& e : fs::directory_iterator(dir)) {
      EXPECT_EQ(run_file(h.run, e.path()), "") << e.path();
      ++n;
    }
    EXPECT_GE(n, 3) << dir;
  }
}

TEST(FuzzCorpus, AFlippedChecksumIsRepairedByTheHarness) {
  // fix_checksums lets the mutations reach the payload: a corrupted checksum alone loads.
  auto b = bytes_of(fs::path(HUAUV_SOURCE_DIR) / "fuzz" / "corpus" / "checkpoint" / "sac");
  b[b.size() - 1] ^= 0xff;
  EXPECT_EQ(run_checkpoint(b.data(), b.size()), "");
  // A flipped byte inside the agent's state is caught by the state's own checks, or loads.
  b[b.size() / 2] ^= 0x01;
  EXPECT_NO_THROW(run_checkpoint(b.data(), b.size()));
}

TEST(FuzzFinds, EachIsRefusedByNameOrAccepted) {
  for (const Find& f : kFinds) {
    const fs::path p = fs::path(HUAUV_SOURCE_DIR) / "tests" / "data" / "fuzz" / f.harness / f.file;
    ASSERT_TRUE(fs::exists(p)) << p;
    const std::string msg = run_file(harness(f.harness), p);  // a HarnessFailure fails the test
    if (!f.refusal) {
      EXPECT_EQ(msg, "") << p;
      continue;
    }
    EXPECT_NE(msg.find(f.refusal), std::string::npos) << p << ": '" << msg << "' lacks '" << f.refusal << "'";
    EXPECT_FALSE(msg.empty()) << p;
  }
}

TEST(FuzzFinds, EveryFileIsListed) {
  for (const auto& h : kHarnesses) {
    const fs::path dir = fs::path(HUAUV_SOURCE_DIR) / "tests" / "data" / "fuzz" / h.name;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      bool listed = false;
      for (const Find& f : kFinds) listed |= h.name == std::string(f.harness) && e.path().filename() == f.file;
      EXPECT_TRUE(listed) << e.path() << " is not in kFinds";
    }
  }
}
