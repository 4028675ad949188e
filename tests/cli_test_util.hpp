// Shared by the tests that drive the real `huauv` binary (test_cli_*.cpp).
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <string>
#include <thread>
#include <vector>

namespace huauv::test {

struct CmdResult {
  int rc;
  std::string out;  // stdout and stderr together
};

// Runs a shell command, capturing its output and exit code.
inline CmdResult run_shell(const std::string& cmd) {
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int st = pclose(p);
  return {WIFEXITED(st) ? WEXITSTATUS(st) : -1, out};
}

// Runs `huauv ARGS`, capturing its output and exit code.
inline CmdResult run_huauv(const std::string& args) {
  return run_shell(std::string(HUAUV_BINARY) + " " + args + " 2>&1");
}

// Starts `huauv ARGS` (no shell), sends it `sig` after `after_ms`, and returns its exit code, or
// -1 when it did not exit normally (a crash is never an interrupted run).
inline int run_huauv_and_signal(const std::vector<std::string>& args, int sig, int after_ms) {
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>(HUAUV_BINARY)};
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(HUAUV_BINARY, argv.data());
    _exit(127);
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(after_ms));
  kill(pid, sig);
  int st = 0;
  waitpid(pid, &st, 0);
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

// A path in a per-process temporary directory.
inline std::filesystem::path tmp_path(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d / name;
}

}  // namespace huauv::test
