// Shared by the tests that drive the real `huauv` binary (test_cli_*.cpp).
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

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

// A path in a per-process temporary directory.
inline std::filesystem::path tmp_path(const std::string& prefix, const std::string& name) {
  const auto d = std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()));
  std::filesystem::create_directories(d);
  return d / name;
}

}  // namespace huauv::test
