#include "experiment/train/checkpoint.hpp"

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "experiment/version.hpp"
#include "io/atomic_file.hpp"

namespace huauv {

namespace {
constexpr char kMagic[8] = {'H', 'U', 'A', 'U', 'V', 'C', 'K', 'P'};
constexpr std::uint32_t kFormat = 1;

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error("checkpoint not found: " + path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open checkpoint " + path);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Validates framing and checksum; returns a reader over the payload.
ByteReader open_payload(const std::string& path, const std::vector<std::uint8_t>& bytes) {
  ByteReader r(bytes);
  char magic[8];
  try {
    r.get_bytes(magic, 8, "magic");
  } catch (const FormatError&) {
    throw FormatError(path + ": not a huauv checkpoint (file too short)");
  }
  if (std::memcmp(magic, kMagic, 8) != 0) throw FormatError(path + ": not a huauv checkpoint (bad magic)");
  const auto format = r.get<std::uint32_t>("format version");
  if (format != kFormat)
    throw FormatError(path + ": checkpoint format " + std::to_string(format) + ", this huauv reads " +
                      std::to_string(kFormat));
  const auto len = r.get<std::uint64_t>("payload length");
  if (len + sizeof(std::uint64_t) != r.remaining())
    throw FormatError(path + ": checkpoint truncated or padded (payload claims " + std::to_string(len) + " bytes, " +
                      std::to_string(r.remaining()) + " remain including the checksum)");
  ByteReader payload = r.sub(static_cast<std::size_t>(len), "payload");
  const auto sum = r.get<std::uint64_t>("checksum");
  if (sum != fnv1a64(payload.current(), static_cast<std::size_t>(len)))
    throw FormatError(path + ": checkpoint checksum mismatch (corrupt file)");
  return payload;
}

}  // namespace

void save_checkpoint(const std::string& path, const std::string& identity, const rl::Agent& agent,
                     const TrainLoopState& loop) {
  ByteWriter p;
  p.put_string(identity);
  p.put_string(version_string());
  p.put(loop.episode);
  p.put(loop.env_steps);
  p.put(loop.updates);
  p.put(loop.update_credit);
  p.put(loop.wall_time);
  p.put(loop.step_rows);
  agent.save(p);
  ByteWriter f;
  f.put_bytes(kMagic, 8);
  f.put(kFormat);
  f.put<std::uint64_t>(p.size());
  f.put_bytes(p.data(), p.size());
  f.put(fnv1a64(p.data(), p.size()));
  const auto& bytes = f.bytes();
  io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

CheckpointHeader load_checkpoint(const std::string& path, rl::Agent& agent, TrainLoopState& loop) {
  const auto bytes = read_file(path);
  ByteReader r = open_payload(path, bytes);
  CheckpointHeader h;
  try {
    h.config_identity = r.get_string("config", 1 << 24);
    h.version = r.get_string("version");
    loop.episode = r.get<int>("episode");
    loop.env_steps = r.get<std::int64_t>("env_steps");
    loop.updates = r.get<std::int64_t>("updates");
    loop.update_credit = r.get<double>("update_credit");
    loop.wall_time = r.get<double>("wall_time");
    loop.step_rows = r.get<std::int64_t>("step_rows");
    agent.load(r);
  } catch (const FormatError& e) {
    throw FormatError(path + ": " + e.what());
  }
  if (!r.at_end()) throw FormatError(path + ": trailing bytes after the agent state");
  return h;
}

CheckpointHeader load_agent_from_checkpoint(const std::string& path, rl::Agent& agent) {
  TrainLoopState loop;
  return load_checkpoint(path, agent, loop);
}

}  // namespace huauv
