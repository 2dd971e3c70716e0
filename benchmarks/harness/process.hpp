// Runs another program (the plot script's interpreter) with an argument vector,
// never through a shell, so file names need no quoting and cannot inject commands.
#pragma once

#include <string>
#include <vector>

namespace bc {

/// Run `arguments[0]` (searched on PATH when it has no '/') with the given arguments,
/// stdin/stdout/stderr inherited; wait for it. Returns its exit code, 128 + signal if
/// it was killed, or −1 if it could not be started.
int run_program(const std::vector<std::string>& arguments);

}  // namespace bc
