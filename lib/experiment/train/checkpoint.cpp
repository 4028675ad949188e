#include "experiment/train/checkpoint.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include "experiment/version.hpp"
#include "io/atomic_file.hpp"

namespace huauv {

const FrameFormat kCheckpointFrame{{'H', 'U', 'A', 'U', 'V', 'C', 'K', 'P'}, 1, "checkpoint", 0};

namespace {

std::vector<std::uint8_t> read_file(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw std::runtime_error("checkpoint not found: " + path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot open checkpoint " + path);
  return std::vector<std::uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

}  // namespace

void save_checkpoint(const std::string& path, const std::string& identity, const rl::Agent& agent,
                     const TrainLoopState& loop) {
  ByteWriter p;
  const std::size_t begin = begin_frame(p, kCheckpointFrame);
  p.put_string(identity);
  p.put_string(version_string());
  p.put(loop.episode);
  p.put(loop.env_steps);
  p.put(loop.updates);
  p.put(loop.update_credit);
  p.put(loop.wall_time);
  p.put(loop.step_rows);
  agent.save(p);
  end_frame(p, begin);
  const auto& bytes = p.bytes();
  io::write_file_atomic(path, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

CheckpointHeader load_checkpoint(const std::string& path, rl::Agent& agent, TrainLoopState& loop) {
  return load_checkpoint_bytes(read_file(path), path, agent, loop);
}

CheckpointHeader load_checkpoint_bytes(const std::vector<std::uint8_t>& bytes, const std::string& path, rl::Agent& agent,
                                       TrainLoopState& loop) {
  CheckpointHeader h;
  try {
    ByteReader file(bytes);
    ByteReader r = read_frame(file, kCheckpointFrame, FrameEnd::input).payload;
    h.config_identity = r.get_string("config", 1 << 24);
    h.version = r.get_string("version");
    loop.episode = r.get<int>("episode");
    loop.env_steps = r.get<std::int64_t>("env_steps");
    loop.updates = r.get<std::int64_t>("updates");
    loop.update_credit = r.get<double>("update_credit");
    loop.wall_time = r.get<double>("wall_time");
    loop.step_rows = r.get<std::int64_t>("step_rows");
    // A crafted file passes the checksum: counters out of range would break the resume (an
    // update credit of inf never runs down), so they are refused here.
    if (loop.episode < 0 || loop.env_steps < 0 || loop.updates < 0 || loop.step_rows < 0 ||
        !(loop.update_credit >= 0.0 && loop.update_credit < 1.0) || !(loop.wall_time >= 0.0) ||
        !std::isfinite(loop.wall_time))
      throw FormatError("training counters out of range (episode " + std::to_string(loop.episode) + ", env_steps " +
                        std::to_string(loop.env_steps) + ", updates " + std::to_string(loop.updates) +
                        ", update_credit " + std::to_string(loop.update_credit) + ", wall_time " +
                        std::to_string(loop.wall_time) + ", step_rows " + std::to_string(loop.step_rows) + ")");
    agent.load(r);
    if (!r.at_end()) throw FormatError("trailing bytes after the agent state");
  } catch (const FormatError& e) {
    throw FormatError(path + ": " + e.what());
  }
  return h;
}

CheckpointHeader load_agent_from_checkpoint(const std::string& path, rl::Agent& agent) {
  TrainLoopState loop;
  return load_checkpoint(path, agent, loop);
}

}  // namespace huauv
