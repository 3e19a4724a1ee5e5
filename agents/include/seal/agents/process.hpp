// Child processes of the launchers (seal-launch, seal-sweep): started with their output in a
// log file and tied to the parent's lifetime, waited for with a stop flag.
#pragma once

#include <sys/types.h>

#include <atomic>
#include <filesystem>
#include <string>
#include <vector>

namespace seal::agents {

// Starts `args` (argv[0] looked up in PATH when it has no '/') with stdout and stderr appended
// to `log`. The child gets SIGTERM when the parent dies (PR_SET_PDEATHSIG). `own_group`: the
// child leads a new process group, so kill(-pid) reaches helpers it starts itself. Throws
// std::runtime_error when fork fails; an exec failure shows as exit code 127.
pid_t spawn_logged(const std::vector<std::string>& args, const std::filesystem::path& log,
                   bool own_group = false);

// Exit code of a waitpid status: the process's code, or 128 + signal.
[[nodiscard]] int exit_code(int wait_status);

// Runs `args` to completion (spawn_logged + wait). When `stop` becomes true the child gets
// SIGTERM and 130 is returned.
int run_to_completion(const std::vector<std::string>& args, const std::filesystem::path& log,
                      const std::atomic<bool>& stop);

}  // namespace seal::agents
