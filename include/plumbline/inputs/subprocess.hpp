// Runs an external program (COLMAP) without a shell and streams its output line by line.
//
// The child gets stdout and stderr merged into one pipe, so lines arrive in the order the program
// wrote them (COLMAP prints progress on stdout and errors on stderr). It runs in its own process
// group so that cancelling also stops anything it started (a shell script's `sleep`, say); the
// caller that wants Ctrl-C to stop it turns SIGINT into `cancelled`.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline {

struct SubprocessOptions {
  // argv[0] is looked up on PATH unless it contains a '/'. Must not be empty.
  std::vector<std::string> argv;
  // Added to (or replacing in) the parent's environment, e.g. {"QT_QPA_PLATFORM", "offscreen"}.
  std::vector<std::pair<std::string, std::string>> env;
  // The child's working folder; empty keeps the parent's.
  std::filesystem::path working_dir;
  // Called on the calling thread for every output line, without its '\n' or '\r'.
  std::function<void(const std::string&)> on_line;
  // Polled about every poll_ms; when it returns true the child gets SIGTERM, then SIGKILL after
  // kill_after_ms, and is reaped before RunSubprocess returns.
  std::function<bool()> cancelled;
  // When set, every line is appended to this file (the file is created if missing).
  std::filesystem::path log_file;
  int poll_ms = 100;
  int kill_after_ms = 2000;

  // Ok, or an Error naming the field that is out of range and its value.
  Status Check() const;
};

struct SubprocessResult {
  bool started = false;    // false: the program could not be run at all (see not_found, message)
  bool not_found = false;  // the program is not on PATH / the path does not exist
  bool cancelled = false;  // `cancelled` returned true and the child was stopped
  int exit_code = -1;      // the exit status when the child exited normally, else -1
  int signal = 0;          // the signal that ended the child, else 0
  std::string message;     // why it could not start, naming the program; empty otherwise

  bool Succeeded() const { return started && !cancelled && signal == 0 && exit_code == 0; }
};

// Runs the program to completion (or cancellation) and returns how it ended. Never throws for a
// program that fails; a programmer error (empty argv) throws via PLUMBLINE_CHECK.
SubprocessResult RunSubprocess(const SubprocessOptions& options);

}  // namespace plumbline
