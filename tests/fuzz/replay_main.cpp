// Replays files (or every file in the folders) given on the command line through a fuzz target,
// without libFuzzer. A crash or sanitizer report fails the test; so does an input that throws, and
// with --max-seconds-per-input=S one that takes longer than S (the slow inputs the fuzzer finds
// are regressions too: a bound that stops working shows as time, not as a crash).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>
#include "fuzz_target.h"

namespace fs = std::filesystem;

int main(int argc, char** argv) {
    LLVMFuzzerInitialize(&argc, &argv);
    constexpr const char* limit_flag = "--max-seconds-per-input=";
    double max_seconds = 0;  // 0: no limit
    std::vector<fs::path> files;
    for (int i = 1; i < argc; ++i) {
        if (std::strncmp(argv[i], limit_flag, std::strlen(limit_flag)) == 0) {
            max_seconds = std::atof(argv[i] + std::strlen(limit_flag));
            continue;
        }
        const fs::path p = argv[i];
        std::error_code ec;
        if (fs::is_directory(p, ec)) {
            for (const auto& e : fs::directory_iterator(p))
                if (e.is_regular_file()) files.push_back(e.path());
        } else if (fs::is_regular_file(p, ec)) {
            files.push_back(p);
        } else {
            std::fprintf(stderr, "replay: '%s' is neither a file nor a folder\n", argv[i]);
            return 2;
        }
    }
    std::sort(files.begin(), files.end());
    if (files.empty()) {
        std::fprintf(stderr, "replay: no inputs\n");
        return 2;
    }
    double slowest = 0;
    fs::path slowest_file;
    int too_slow = 0;
    for (const fs::path& f : files) {
        std::ifstream in(f, std::ios::binary);
        const std::string bytes{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
        const auto start = std::chrono::steady_clock::now();
        LLVMFuzzerTestOneInput(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
        const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (s > slowest) { slowest = s; slowest_file = f; }
        if (max_seconds > 0 && s > max_seconds) {
            std::fprintf(stderr, "replay: '%s' took %.3f s, more than %.3g s\n", f.string().c_str(), s, max_seconds);
            ++too_slow;
        }
    }
    std::printf("replay: %zu inputs ran cleanly; the slowest, '%s', took %.4f s\n", files.size(),
                slowest_file.filename().string().c_str(), slowest);
    return too_slow ? 1 : 0;
}
