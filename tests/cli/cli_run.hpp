// Runs the real `plumbline` executable for the CLI tests: arguments in, exit code, stdout and
// stderr out.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int exit_code;
  std::string out, err;
};

CliRun Plumbline(const std::string& args) {
  fs::create_directories(SCRATCH_DIR);
  const std::string err_file = std::string(SCRATCH_DIR) + "/stderr-" + std::to_string(::getpid());
  const std::string cmd = std::string(PLUMBLINE_BIN) + " " + args + " 2>" + err_file;
  CliRun r;
  FILE* pipe = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int status = ::pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream e(err_file);
  r.err.assign(std::istreambuf_iterator<char>(e), {});
  return r;
}

std::string Shared(const std::string& rel) { return std::string(PLUMBLINE_SHARED_DIR) + "/" + rel; }

}  // namespace
