// The read in a child process (CadLoadOptions::isolate). assimp 5.2, as Debian ships
// it, dereferences null and loops forever on some damaged files (fuzzing found an IFC that
// crashes its IFC reader, docs/reliability.md); no check of ours before the read can rule that
// out, so the read happens where a crash cannot take the program with it. The child loads the
// model with LoadCadModelInProcess and sends the result back through a pipe in the small binary
// form of cad_encoding.hpp; the parent turns a crash, a timeout or a short message into an error
// naming the file. fork() copies only the calling thread; glibc's malloc is safe to use after it,
// and the child touches nothing but the file, assimp and the pipe, and leaves with _exit.
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <string_view>
#include <system_error>

#include "cad_encoding.hpp"
#include "plumbline/cad/cad_io.hpp"

namespace plumbline {

namespace {

bool WriteAll(int fd, std::string_view bytes) {
  while (!bytes.empty()) {
    const ssize_t n = write(fd, bytes.data(), bytes.size());
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    bytes.remove_prefix(static_cast<std::size_t>(n));
  }
  return true;
}

[[noreturn]] void RunChild(int fd, const std::filesystem::path& path,
                           const CadLoadOptions& options) {
  int code = 0;
  try {
    if (!WriteAll(fd, EncodeCadResult(LoadCadModelInProcess(path, options)))) code = 3;
  } catch (const std::exception& e) {  // out of memory, say: an answer rather than nothing
    WriteAll(fd, EncodeCadResult(Error{path.string() + ": cannot load model: " + e.what()}));
  }
  _exit(code);
}

#if defined(__SANITIZE_ADDRESS__)
// GCC 12's AddressSanitizer allocator takes no lock around fork(): a child forked while another
// thread allocates can wait forever on the allocator's lock (seen in make sanitize: the window's
// project opening, with llvmpipe's threads running). glibc's malloc, in a normal build, is locked
// around fork. So a sanitized process with other threads reads here; one alone still forks.
constexpr bool kAllocatorForkUnsafe = true;
#else
constexpr bool kAllocatorForkUnsafe = false;
#endif

bool OtherThreadsRunning() {
  std::error_code ec;
  int threads = 0;
  for (auto it = std::filesystem::directory_iterator("/proc/self/task", ec);
       !ec && it != std::filesystem::directory_iterator(); it.increment(ec)) {
    ++threads;
  }
  return threads > 1;
}

}  // namespace

Result<CadModel> LoadCadModelIsolated(const std::filesystem::path& path,
                                      const CadLoadOptions& options) {
  if (kAllocatorForkUnsafe && OtherThreadsRunning()) {
    return LoadCadModelInProcess(path, options);
  }
  const Status valid = options.Check();  // a precondition, as in LoadCadModelInProcess
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  const std::string file = path.string();

  int fds[2];
  if (pipe(fds) != 0) return Error{file + ": cannot start the model reader: " + strerror(errno)};
  const pid_t pid = fork();
  if (pid < 0) {
    const std::string why = strerror(errno);
    close(fds[0]);
    close(fds[1]);
    return Error{file + ": cannot start the model reader: " + why};
  }
  if (pid == 0) {
    close(fds[0]);
    RunChild(fds[1], path, options);
  }
  close(fds[1]);

  // Read until the child closes its end, or until the time is up.
  std::string answer;
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(options.read_timeout_s);
  bool timed_out = false;
  char buffer[1 << 16];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(
        deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1 << 30)));
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) continue;  // the deadline is checked above
    const ssize_t n = read(fds[0], buffer, sizeof buffer);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;
    answer.append(buffer, static_cast<std::size_t>(n));
  }
  close(fds[0]);
  if (timed_out) kill(pid, SIGKILL);
  int status = 0;
  while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%g", options.read_timeout_s);
    return Error{file + ": cannot load model: reading it took longer than " + limit +
                 " s and was stopped (a damaged file can make assimp loop forever; "
                 "CadLoadOptions::read_timeout_s sets the limit)"};
  }
  // A crash is a signal; under AddressSanitizer (make sanitize) it is exit status 1 after the
  // report instead. Either way the child did not finish its answer.
  const bool exited_cleanly = WIFEXITED(status) && WEXITSTATUS(status) == 0;
  if (!exited_cleanly) {
    const std::string how = WIFSIGNALED(status)
                                ? std::string(strsignal(WTERMSIG(status)))
                                : "exit status " + std::to_string(WEXITSTATUS(status));
    return Error{file + ": cannot load model: the model reader (assimp) crashed on this file (" +
                 how + "); the file is damaged or uses something assimp 5.2 cannot read"};
  }
  return DecodeCadResult(answer, file);
}

}  // namespace plumbline
