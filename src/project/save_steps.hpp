// The kill tests' hook (tests/project/project_kill_test.cpp, docs/reliability.md): a save counts
// its steps (every few hundred SQLite instructions while it writes, and each stage from the
// temporary file's creation to the rename and the folder's sync). With the environment variable
// PLUMBLINE_KILL_SAVE_AT=N the process sends itself SIGKILL at the N-th step, so that a test can
// kill a real `plumbline` or window at any point of its write; with PLUMBLINE_KILL_SAVE_AT=count
// each save prints "plumbline: save steps: K" to stderr. Without the variable a step costs one
// branch. Private to src/project/.
#pragma once

#include <cstdint>

namespace plumbline::save_steps {

// How many SQLite virtual-machine instructions make one step.
inline constexpr int kInstructionsPerStep = 200;

class Counter {
 public:
  Counter();  // reads PLUMBLINE_KILL_SAVE_AT once
  // One more step; raises SIGKILL when it is the chosen one.
  void Step();
  // Prints the count when asked to (PLUMBLINE_KILL_SAVE_AT=count).
  void Finish() const;
  bool active() const { return kill_at_ != 0 || counting_; }
  // For sqlite3_progress_handler: context is a Counter*; never interrupts the statement.
  static int OnProgress(void* context);

 private:
  std::int64_t kill_at_ = 0;  // 0 = never
  bool counting_ = false;
  std::int64_t steps_ = 0;
};

}  // namespace plumbline::save_steps
