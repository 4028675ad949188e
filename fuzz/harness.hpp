// The fuzz harnesses' bodies (docs/testing.md, "Fuzzing"): each reads one input as huauv reads
// that kind of file and returns "" when it was accepted, else the refusal's message (a
// ConfigError, FormatError, UsageError or io::IoError: a clean exit of the command). Anything
// else escapes: a bug. So does a broken invariant (HarnessFailure). fuzz/fuzz_*.cpp hand them
// to libFuzzer; tests/test_fuzz_regressions.cpp runs the corpora and the inputs of past finds.
#pragma once
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace huauv::fuzz {

// An invariant the harness checks failed (a config that resolves but whose dump does not read
// back, a checkpoint that loads but does not save back to its bytes, ...).
struct HarnessFailure : std::logic_error {
  using std::logic_error::logic_error;
};

// Config: NUL-separated parts. A part that starts with "--set " is one --set argument
// (KEY=VALUE); the others are, in order, the files c0.yaml (the CONFIG), c1.yaml, ... c5.yaml of
// one folder, which `base:` and `scenario:` may name. Resolved as `huauv train c0.yaml --set ...`
// resolves it; an accepted config's dump must read back (parse_stored_config) to the same
// dump.
std::string run_config(const std::uint8_t* data, std::size_t size);

// Checkpoint: the bytes of a checkpoint.bin, loaded as `train --resume` loads it into the
// agent of tiny_overrides() whose method the bytes name (DDPG where they name none).
// Checksums are recomputed first (fix_checksums), so that mutations reach the payload. An
// accepted checkpoint must save back to its bytes, and the agent must then act, learn and end
// an episode.
std::string run_checkpoint(const std::uint8_t* data, std::size_t size);

// Policy file: the bytes of a .policy file, loaded as `eval --policy` loads it (checksum
// recomputed). An accepted file must save back to its bytes; its policy then acts and its
// embedded config resolves as `eval --policy` resolves it.
std::string run_policy(const std::uint8_t* data, std::size_t size);

// HDF5: the bytes of one file, read as the eval file RUN/eval/e.h5 (alone) and as the training
// file RUN/train/r/train.h5: by `huauv report RUN` and by the report's training-file reader.
// Returns the report's refusal where neither reads it.
std::string run_h5(const std::uint8_t* data, std::size_t size);

// The --set arguments of the tiny agents the checkpoint harness builds (and
// fuzz/make_corpus.py trains): `huauv train quick --set method=M <these>`.
const std::vector<std::string>& tiny_overrides();

// Recomputes the FNV-1a checksum of every huauv frame (common/framing.hpp) whose head and
// length fit in the bytes: the agent frames inside first, then the file's.
void fix_checksums(std::vector<std::uint8_t>& bytes);

}  // namespace huauv::fuzz
