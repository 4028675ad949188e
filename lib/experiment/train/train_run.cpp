#include "experiment/train/train_run.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <ctime>
#include <fstream>
#include <sstream>

#include "config/config.hpp"
#include "experiment/run_attrs.hpp"
#include "experiment/version.hpp"
#include "io/atomic_file.hpp"

namespace huauv {

namespace fs = std::filesystem;

RunPaths::RunPaths(const std::string& out)
    : out_dir(out),
      dir(out),
      h5(dir / "train.h5"),
      snapshot(dir / "train.snapshot.h5"),  // consistent copy at each checkpoint
      config_copy(dir / "config.yaml"),
      lock(dir / ".lock"),
      checkpoint(checkpoint_path(out)) {}

namespace {

// "host H pid P started YYYY-MM-DDTHH:MM:SSZ": what a refused second process reports.
std::string holder_line() {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  ::gmtime_r(&now, &utc);
  char when[32];
  std::strftime(when, sizeof when, "%Y-%m-%dT%H:%M:%SZ", &utc);
  return "host " + this_host() + " pid " + std::to_string(::getpid()) + " started " + when + "\n";
}

std::string read_all(int fd) {
  std::string s;
  char buf[512];
  ssize_t n;
  off_t at = 0;
  while ((n = ::pread(fd, buf, sizeof buf, at)) > 0) {
    s.append(buf, static_cast<std::size_t>(n));
    at += n;
  }
  while (!s.empty() && (s.back() == '\n' || s.back() == '\0')) s.pop_back();
  return s;
}

}  // namespace

RunLock::RunLock(const RunPaths& p) {
  fs::create_directories(p.dir);
  // No O_TRUNC: a refused process must not touch the holder's line. O_CLOEXEC: a child
  // process must not inherit (and so prolong) the lock.
  fd_ = ::open(p.lock.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw std::runtime_error("cannot open lock file " + p.lock.string() + ": " + std::strerror(errno));
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    const int err = errno;
    std::string holder = err == EWOULDBLOCK ? read_all(fd_) : std::string();
    ::close(fd_);
    fd_ = -1;
    if (err != EWOULDBLOCK)
      throw std::runtime_error("cannot lock " + p.lock.string() + ": " + std::strerror(err));
    if (holder.empty()) holder = "holder not recorded yet";
    throw RunBusyError(p.out_dir + " is in use by another training (" + holder + ", lock " + p.lock.string() +
                       "); wait for it to end or stop it, then --resume");
  }
  // The line is advisory (the flock is the lock): a full disk here fails the run later, at
  // the write that matters, with that file's name.
  const std::string line = holder_line();
  if (::ftruncate(fd_, 0) == 0) {
    [[maybe_unused]] const ssize_t n = ::pwrite(fd_, line.data(), line.size(), 0);
  }
}

RunLock::~RunLock() {
  if (fd_ < 0) return;
  // Empty while idle, so a finished run's files read the same after a no-op --resume.
  [[maybe_unused]] const int rc = ::ftruncate(fd_, 0);
  ::close(fd_);
}

int other_trainings(const fs::path& dir) {
  const std::string host = this_host();
  if (host == "?") return 0;
  const fs::path self = fs::weakly_canonical(fs::absolute(dir));
  std::error_code ec;
  int n = 0;
  for (fs::directory_iterator it(self.parent_path(), ec), end; !ec && it != end; it.increment(ec)) {
    std::error_code ec2;
    if (!it->is_directory(ec2) || fs::weakly_canonical(it->path(), ec2) == self) continue;
    std::ifstream f(it->path() / ".lock");
    std::string word, h, pid_word;
    long long pid = 0;
    // "host H pid P started T" (holder_line)
    if (!(f >> word >> h >> pid_word >> pid) || word != "host" || h != host || pid_word != "pid" || pid <= 0) continue;
    if (::kill(static_cast<pid_t>(pid), 0) == 0 || errno == EPERM) ++n;
  }
  return n;
}

TrainLog::TrainLog(const RunPaths& p, const ExperimentConfig& cfg) {
  file_.emplace(io::H5Output::open_append(p.h5.string()));
  episodes_.emplace(*file_, "/episodes");
  if (cfg.train.log_steps) steps_.emplace(*file_, "/steps");
}

TrainLog TrainLog::create(const RunPaths& p, const ExperimentConfig& cfg, const TrainOptions& opt) {
  fs::create_directories(p.dir);
  {
    // create() writes a .partial; training logs live in place so that a resume can append.
    io::H5Output f = io::H5Output::create(p.h5.string());
    write_run_attrs(f, "train", opt.config_yaml, opt.seed, cfg);
    io::TableOf<EpisodeRecord>(f, "/episodes");
    if (cfg.train.log_steps) io::TableOf<StepRow>(f, "/steps");
    f.commit(false);
  }
  return TrainLog(p, cfg);
}

TrainLog TrainLog::reopen(const RunPaths& p, const ExperimentConfig& cfg, const TrainLoopState& loop) {
  // A kill during a flush can damage train.h5; the snapshot taken with the checkpoint is then
  // the consistent copy to continue from.
  std::optional<TrainLog> log;
  try {
    if (!fs::exists(p.h5)) throw io::IoError(p.h5.string() + " is missing");
    log.emplace(TrainLog(p, cfg));
  } catch (const io::IoError& e) {
    if (!fs::exists(p.snapshot))
      throw std::runtime_error("--resume: " + std::string(e.what()) + " and no snapshot exists");
    log.reset();
    io::copy_file_atomic(p.snapshot.string(), p.h5.string());
    log.emplace(TrainLog(p, cfg));
  }
  if (log->episodes_->rows() < loop.episode)
    throw std::runtime_error("--resume: " + p.h5.string() + " holds " + std::to_string(log->episodes_->rows()) +
                             " episodes but the checkpoint is at " + std::to_string(loop.episode));
  log->episodes_->truncate(loop.episode);
  if (log->steps_) log->steps_->truncate(loop.step_rows);
  return std::move(*log);
}

void write_config_copy(const RunPaths& p, const TrainOptions& opt, int resumed_at_episode) {
  if (opt.resume && fs::exists(p.config_copy)) {
    std::ifstream in(p.config_copy, std::ios::binary);
    std::ostringstream old;
    old << in.rdbuf();
    io::write_file_atomic(p.config_copy.string(), old.str() + "# resumed at episode " +
                                                      std::to_string(resumed_at_episode) + " by huauv " +
                                                      version_string() + "\n");
  } else {
    io::write_file_atomic(p.config_copy.string(), "# huauv " + version_string() + "\n" + opt.config_yaml);
  }
}

void CheckpointCadence::save(TrainLog& log, const rl::Agent& agent, TrainLoopState& loop) const {
  log.file().set_attr("/", "episodes_completed", loop.episode);
  loop.step_rows = log.step_rows();
  log.file().snapshot(p_.snapshot.string());  // flushes, then copies
  save_checkpoint(p_.checkpoint, identity_, agent, loop);
  // A kept copy is a byte copy of the checkpoint taken with its train.snapshot.h5.
  if (keep_due(loop.episode)) {
    const fs::path kept = kept_checkpoint_path(p_.out_dir, loop.episode);
    fs::create_directories(kept.parent_path());
    io::copy_file_atomic(p_.checkpoint, kept.string());
  }
}

}  // namespace huauv
