// What the command-line tests share: the neumann executable, a scratch folder of the test
// process's own, whole-file reads, and running a command with its exit code and standard error.
#pragma once
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include "process_scratch.h"

namespace neumann::cli_test {

namespace fs = std::filesystem;

inline const std::string exe = std::string(NEU_BINARY_DIR) + "/neumann";
inline const std::string scenes = std::string(NEU_SOURCE_DIR) + "/scenes";

/// A file in a folder of this process's own (tests run as separate processes in parallel).
inline fs::path scratch(const std::string& name) { return test::process_scratch_dir("neumann_app") / name; }

inline std::string slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
}

struct CliRun {
    int code;         // the exit status; 128 + the signal when a signal ended it; -1 otherwise
    std::string err;  // what it wrote to standard error
};

/// Runs `env neumann args` through the shell, standard output discarded.
inline CliRun run(const std::string& args, const std::string& env = "") {
    const fs::path err = scratch("stderr.txt");
    const int status = std::system((env + (env.empty() ? "" : " ") + exe + " " + args + " 2> " + err.string() + " > /dev/null").c_str());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1);
    return {code, slurp(err)};
}

}  // namespace neumann::cli_test
