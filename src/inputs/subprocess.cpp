#include "plumbline/inputs/subprocess.hpp"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <fstream>

#include "plumbline/util/result.hpp"

extern char** environ;

namespace plumbline {
namespace {

using Clock = std::chrono::steady_clock;

// Owns a file descriptor.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { Close(); }
  int get() const { return fd_; }
  void Close() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

 private:
  int fd_;
};

// Owns posix_spawn's attribute and file-action objects.
struct SpawnSetup {
  posix_spawnattr_t attr;
  posix_spawn_file_actions_t actions;
  SpawnSetup() {
    posix_spawnattr_init(&attr);
    posix_spawn_file_actions_init(&actions);
  }
  ~SpawnSetup() {
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
  }
  SpawnSetup(const SpawnSetup&) = delete;
  SpawnSetup& operator=(const SpawnSetup&) = delete;
};

// A started child that is killed and reaped if it is still running when this goes out of scope
// (an exception from on_line, say), so that no orphan keeps running.
class Child {
 public:
  explicit Child(pid_t pid) : pid_(pid) {}
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() {
    if (reaped_) return;
    ::kill(-pid_, SIGKILL);
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
  }
  pid_t pid() const { return pid_; }
  // Non-blocking reap; true once the child has ended (status filled in).
  bool TryReap(int& status) {
    if (!reaped_ && ::waitpid(pid_, &status, WNOHANG) == pid_) reaped_ = true;
    return reaped_;
  }
  // Signals the child's whole process group (it is the group leader).
  void SignalGroup(int sig) const { ::kill(-pid_, sig); }

 private:
  pid_t pid_;
  bool reaped_ = false;
};

// Splits the byte stream into lines on '\n', '\r' or "\r\n" and hands each to the sinks.
class LineSplitter {
 public:
  LineSplitter(const SubprocessOptions& options) : on_line_(options.on_line) {
    if (!options.log_file.empty()) log_.open(options.log_file, std::ios::app);
  }
  void Feed(const char* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      const char c = data[i];
      if (c == '\n' && last_was_cr_) {
        last_was_cr_ = false;
        continue;
      }
      last_was_cr_ = c == '\r';
      if (c == '\n' || c == '\r') {
        Emit();
      } else {
        line_ += c;
      }
    }
  }
  void Finish() {
    if (!line_.empty()) Emit();
    if (log_.is_open()) log_.flush();
  }

 private:
  void Emit() {
    if (log_.is_open()) log_ << line_ << '\n';
    if (on_line_) on_line_(line_);
    line_.clear();
  }
  const std::function<void(const std::string&)>& on_line_;
  std::ofstream log_;
  std::string line_;
  bool last_was_cr_ = false;
};

// Reads what is available without blocking; false once the write end is closed everywhere.
bool Drain(int fd, LineSplitter& lines) {
  char buffer[4096];
  for (;;) {
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n > 0) {
      lines.Feed(buffer, static_cast<std::size_t>(n));
    } else if (n == 0) {
      return false;
    } else if (errno == EINTR) {
      continue;
    } else {
      return errno == EAGAIN || errno == EWOULDBLOCK;
    }
  }
}

// The parent's environment with the overrides applied; the strings own the storage.
std::vector<std::string> MergedEnvironment(const SubprocessOptions& options) {
  std::vector<std::string> env;
  for (char** e = environ; e && *e; ++e) {
    const std::string entry = *e;
    bool overridden = false;
    for (const auto& [name, value] : options.env)
      overridden = overridden || entry.compare(0, name.size() + 1, name + "=") == 0;
    if (!overridden) env.push_back(entry);
  }
  for (const auto& [name, value] : options.env) env.push_back(name + "=" + value);
  return env;
}

std::string SpawnError(const std::string& program, int error, SubprocessResult& result) {
  if (error == ENOENT) {
    result.not_found = true;
    return program.find('/') == std::string::npos ? program + ": program not found on PATH"
                                                  : program + ": program not found";
  }
  if (error == EACCES) return program + ": cannot run it (permission denied; not executable?)";
  return program + ": cannot start: " + std::strerror(error);
}

// The child's process attributes and descriptors: its own process group (so cancel reaches
// grandchildren), default signal handling and no blocked signals whatever the calling thread has
// set up; stdin from /dev/null, stdout and stderr into the pipe's write end.
void ConfigureSpawn(const SubprocessOptions& options, int write_fd, SpawnSetup& setup) {
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int sig : {SIGPIPE, SIGTERM, SIGINT, SIGHUP}) sigaddset(&defaults, sig);
  posix_spawnattr_setflags(&setup.attr,
                           POSIX_SPAWN_SETPGROUP | POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  posix_spawnattr_setpgroup(&setup.attr, 0);
  posix_spawnattr_setsigmask(&setup.attr, &none);
  posix_spawnattr_setsigdefault(&setup.attr, &defaults);
  posix_spawn_file_actions_addopen(&setup.actions, 0, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&setup.actions, write_fd, 1);
  posix_spawn_file_actions_adddup2(&setup.actions, write_fd, 2);
  if (!options.working_dir.empty())
    posix_spawn_file_actions_addchdir_np(&setup.actions, options.working_dir.c_str());
}

// Forwards the child's output line by line until it ends, cancelling it (SIGTERM to its group,
// SIGKILL after kill_after_ms) when asked to; returns its wait status.
int FollowChild(const SubprocessOptions& options, int read_fd, Child& child,
                SubprocessResult& result) {
  LineSplitter lines(options);
  bool open = true, term_sent = false, kill_sent = false;
  Clock::time_point term_time;
  int status = 0;
  for (;;) {
    if (open) {
      pollfd p{read_fd, POLLIN, 0};
      if (::poll(&p, 1, options.poll_ms) > 0) open = Drain(read_fd, lines);
    } else {
      // The child closed its output: it is about to exit (or runs on silently); look again soon.
      ::poll(nullptr, 0, std::min(options.poll_ms, 10));
    }
    if (child.TryReap(status)) break;
    if (!term_sent && options.cancelled && options.cancelled()) {
      child.SignalGroup(SIGTERM);
      term_sent = true;
      term_time = Clock::now();
      result.cancelled = true;
    }
    if (term_sent && !kill_sent &&
        Clock::now() - term_time > std::chrono::milliseconds(options.kill_after_ms)) {
      child.SignalGroup(SIGKILL);
      kill_sent = true;
    }
  }
  // What the child wrote before it ended is still in the pipe; a grandchild that keeps the pipe
  // open must not make us wait, hence the non-blocking drain.
  if (open) Drain(read_fd, lines);
  if (result.cancelled) child.SignalGroup(SIGKILL);  // stragglers of the group
  lines.Finish();
  return status;
}

}  // namespace

SubprocessResult RunSubprocess(const SubprocessOptions& options) {
  PLUMBLINE_CHECK(!options.argv.empty(), "RunSubprocess needs a program");
  const Status valid = options.Check();  // as an empty argv: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  SubprocessResult result;

  int pipe_fds[2];
  if (::pipe2(pipe_fds, O_CLOEXEC) != 0) {
    result.message = options.argv[0] + ": cannot create a pipe: " + std::strerror(errno);
    return result;
  }
  Fd read_end(pipe_fds[0]), write_end(pipe_fds[1]);

  SpawnSetup setup;
  ConfigureSpawn(options, write_end.get(), setup);
  std::vector<std::string> env = MergedEnvironment(options);
  std::vector<char*> envp, argv;
  for (std::string& e : env) envp.push_back(e.data());
  envp.push_back(nullptr);
  std::vector<std::string> args = options.argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);

  pid_t pid = -1;
  // posix_spawnp searches the caller's PATH and reports exec failures (ENOENT) as its result.
  const int error =
      ::posix_spawnp(&pid, argv[0], &setup.actions, &setup.attr, argv.data(), envp.data());
  if (error != 0) {
    result.message = SpawnError(options.argv[0], error, result);
    return result;
  }
  result.started = true;
  Child child(pid);
  write_end.Close();  // the child holds the only write end now: EOF when it exits
  ::fcntl(read_end.get(), F_SETFL, ::fcntl(read_end.get(), F_GETFL) | O_NONBLOCK);

  const int status = FollowChild(options, read_end.get(), child, result);
  if (WIFEXITED(status)) result.exit_code = WEXITSTATUS(status);
  if (WIFSIGNALED(status)) result.signal = WTERMSIG(status);
  return result;
}

}  // namespace plumbline
