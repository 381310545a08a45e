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

namespace neumann::cli_test {

namespace fs = std::filesystem;

inline const std::string exe = std::string(NEU_BINARY_DIR) + "/neumann";
inline const std::string scenes = std::string(NEU_SOURCE_DIR) + "/scenes";

/// A file in a folder of this process's own (tests run as separate processes in parallel).
inline fs::path scratch(const std::string& name) {
    const fs::path d = fs::temp_directory_path() / ("neumann_app_" + std::to_string(::getpid()));
    fs::create_directories(d);
    return d / name;
}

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
