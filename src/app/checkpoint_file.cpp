#include "app/checkpoint_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>

#include <fmt/format.h>

#include "core/read_file.h"

namespace neumann {

namespace {

constexpr const char* kMagic = "neumann checkpoint 1";

std::string one_line(std::string v) {
    for (char& c : v)
        if (c == '\n' || c == '\r') c = ' ';
    return v;
}

bool write_all(int fd, const char* p, size_t n) {
    while (n > 0) {
        const ssize_t k = ::write(fd, p, n);
        if (k < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        p += k;
        n -= size_t(k);
    }
    return true;
}

}  // namespace

std::string content_hash(const std::string& bytes) {
    uint64_t h = 0xcbf29ce484222325ull;
    for (unsigned char c : bytes) {
        h ^= c;
        h *= 0x100000001b3ull;
    }
    return fmt::format("{:016x}", h);
}

bool write_checkpoint(const std::string& path, const CheckpointIdentity& id, const std::string& state, int spp_done,
                      std::string& error) {
    std::string header = std::string(kMagic) + "\n";
    for (const auto& [k, v] : id) header += k + " " + one_line(v) + "\n";
    header += fmt::format("spp_done {}\nstate {} {}\n", spp_done, state.size(), content_hash(state));
    const std::string tmp = path + ".tmp." + std::to_string(::getpid());
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd < 0) { error = "cannot write the checkpoint '" + tmp + "': " + std::strerror(errno); return false; }
    bool ok = write_all(fd, header.data(), header.size());
    // Fault injection for the tests: die halfway through the state, as a kill -9 would.
    if (ok && std::getenv("NEUMANN_TEST_KILL_IN_CHECKPOINT")) {
        ok = write_all(fd, state.data(), state.size() / 2);
        ::fsync(fd);
        std::raise(SIGKILL);
    }
    ok = ok && write_all(fd, state.data(), state.size()) && ::fsync(fd) == 0;
    ok = (::close(fd) == 0) && ok;
    if (!ok) {
        error = "cannot write the checkpoint '" + tmp + "': " + std::strerror(errno);
        std::remove(tmp.c_str());
        return false;
    }
    if (std::rename(tmp.c_str(), path.c_str()) != 0) {
        error = "cannot rename '" + tmp + "' to '" + path + "': " + std::strerror(errno);
        std::remove(tmp.c_str());
        return false;
    }
    return true;
}

bool read_checkpoint(const std::string& path, const CheckpointIdentity& id, std::string& state, int& spp_done,
                     std::string& error) {
    std::string read_error;
    const std::optional<std::string> file = read_whole_file(path, read_error);
    if (!file) { error = read_error; return false; }
    const std::string& f = *file;
    size_t pos = 0;
    auto next_line = [&](std::string& line) {
        const size_t end = f.find('\n', pos);
        if (end == std::string::npos) return false;
        line = f.substr(pos, end - pos);
        pos = end + 1;
        return true;
    };
    std::string line;
    if (!next_line(line) || line != kMagic) { error = "'" + path + "' is not a neumann checkpoint"; return false; }
    std::vector<std::string> differences;
    for (const auto& [k, v] : id) {
        if (!next_line(line) || line.compare(0, k.size() + 1, k + " ") != 0) {
            error = "the checkpoint '" + path + "' is damaged (no '" + k + "' in its header)";
            return false;
        }
        const std::string theirs = line.substr(k.size() + 1);
        if (theirs != one_line(v)) differences.push_back(k + " '" + theirs + "' there, '" + one_line(v) + "' here");
    }
    if (!differences.empty()) {
        error = "the checkpoint '" + path + "' was written for another render: ";
        for (size_t i = 0; i < differences.size(); ++i) error += (i ? "; " : "") + differences[i];
        return false;
    }
    unsigned long long size = 0;
    char hash[17] = {};
    if (!next_line(line) || std::sscanf(line.c_str(), "spp_done %d", &spp_done) != 1 || !next_line(line) ||
        std::sscanf(line.c_str(), "state %llu %16s", &size, hash) != 2) {
        error = "the checkpoint '" + path + "' is damaged (its header is cut short)";
        return false;
    }
    if (f.size() - pos != size) {
        error = fmt::format("the checkpoint '{}' is damaged: its state has {} bytes, the header says {}", path,
                            f.size() - pos, size);
        return false;
    }
    state = f.substr(pos);
    if (content_hash(state) != hash) {
        error = "the checkpoint '" + path + "' is damaged: its state does not match its hash";
        return false;
    }
    return true;
}

}  // namespace neumann
