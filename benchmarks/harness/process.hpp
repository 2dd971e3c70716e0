// Runs other programs with an argument vector, never through a shell, so file
// names need no quoting and cannot inject commands: the plot script's interpreter
// (run_program) and the harness's own runs, one child process each (spawn_program,
// wait_for_child).
#pragma once

#include <sys/types.h>

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace bc {

/// Run `arguments[0]` (searched on PATH when it has no '/') with the given arguments,
/// stdin/stdout/stderr inherited; wait for it. Returns its exit code, 128 + signal if
/// it was killed, or −1 if it could not be started.
int run_program(const std::vector<std::string>& arguments);

/// The running program's own executable (/proc/self/exe); empty if unknown.
std::filesystem::path self_executable();

/// Start `arguments[0]` (a path, not searched on PATH) with stdin from /dev/null and
/// stdout and stderr into `log_file` (created or truncated). Returns the child's id;
/// throws std::runtime_error with the reason if it cannot be started.
pid_t spawn_program(const std::vector<std::string>& arguments,
                    const std::filesystem::path& log_file);

/// This process's own peak resident memory [kB]: VmHWM of /proc/self/status, 0 where
/// it cannot be read. Unlike getrusage/wait4's ru_maxrss it starts afresh at exec: a
/// child started by posix_spawn (vfork semantics) otherwise reports at least the
/// peak of the harness that started it.
long own_peak_rss_kb();

/// How a child ended, with its peak resident memory (wait4's ru_maxrss; a floor of the
/// parent's own peak, see own_peak_rss_kb).
struct ChildExit {
  pid_t pid = -1;
  int exit_code = -1;  ///< when it exited normally, else −1
  int signal = 0;      ///< the signal that killed it, else 0
  long peak_rss_kb = 0;
};

/// Wait for any child of this process to end (`block` = false: return nothing when
/// none has ended yet). Nothing either when there is no child left.
std::optional<ChildExit> wait_for_child(bool block);

}  // namespace bc
