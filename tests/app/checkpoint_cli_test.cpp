// --checkpoint and --resume from the command line: a render killed with SIGKILL and resumed is bit
// for bit the straight render; a kill in the middle of writing a checkpoint leaves the previous one
// intact; a checkpoint of another render or a damaged one is refused with exit 2 saying why.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "cli_helpers.h"

namespace fs = std::filesystem;
using namespace neumann::cli_test;

namespace {

const std::string cornell = scenes + "/cornell-box.json";

CliRun quiet(const std::string& args, const std::string& env = "") { return run(args + " -q", env); }

const std::string kRender = cornell + " --integrator bdpt --resolution 48x48 --max-depth 5 --seed 4";

}  // namespace

TEST(CheckpointCli, KilledWithSigkillAndResumedIsTheStraightRender) {
    const fs::path straight = scratch("straight.pfm"), resumed = scratch("resumed.pfm"), ck = scratch("kill.ckpt");
    ASSERT_EQ(quiet("render " + kRender + " --spp 96 -o " + straight.string()).code, 0);
    fs::remove(ck);
    // Checkpoints after every pass; the render is killed (no chance to clean up) once one exists.
    const pid_t pid = ::fork();
    ASSERT_GE(pid, 0);
    if (pid == 0) {
        const std::string cmd = exe + " render " + kRender + " --spp 96 -q -o " + scratch("killed.pfm").string() +
                                " --checkpoint " + ck.string() + " --checkpoint-every 0.01";
        ::execl("/bin/sh", "sh", "-c", ("exec " + cmd).c_str(), static_cast<char*>(nullptr));
        ::_exit(127);
    }
    const auto t0 = std::chrono::steady_clock::now();
    while (!fs::exists(ck) && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60))
        std::this_thread::sleep_for(std::chrono::milliseconds(5));
    ::kill(pid, SIGKILL);
    int status = 0;
    ::waitpid(pid, &status, 0);
    ASSERT_TRUE(fs::exists(ck)) << "no checkpoint was written";
    const CliRun r = quiet("render " + kRender + " --spp 96 -o " + resumed.string() + " --resume " + ck.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(resumed), slurp(straight)) << "the resumed render differs from the straight one";
}

TEST(CheckpointCli, AKillDuringTheWriteLeavesThePreviousCheckpoint) {
    const fs::path straight = scratch("straight2.pfm"), out = scratch("out2.pfm"), ck = scratch("write.ckpt");
    ASSERT_EQ(quiet("render " + kRender + " --spp 8 -o " + straight.string()).code, 0);
    ASSERT_EQ(quiet("render " + kRender + " --spp 4 -o " + out.string() + " --checkpoint " + ck.string()).code, 0);
    const std::string before = slurp(ck);
    // Resumed and checkpointed again, but killed halfway through writing that checkpoint.
    const CliRun killed = quiet("render " + kRender + " --spp 8 -o " + out.string() + " --resume " + ck.string() +
                               " --checkpoint " + ck.string(),
                           "NEUMANN_TEST_KILL_IN_CHECKPOINT=1");
    EXPECT_EQ(killed.code, 128 + SIGKILL) << killed.err;
    EXPECT_EQ(slurp(ck), before) << "the previous checkpoint was touched";
    const CliRun r = quiet("render " + kRender + " --spp 8 -o " + out.string() + " --resume " + ck.string());
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_EQ(slurp(out), slurp(straight));
}

TEST(CheckpointCli, AnotherRenderOrADamagedFileIsRefused) {
    const fs::path out = scratch("out3.pfm"), ck = scratch("other.ckpt"), cut = scratch("cut.ckpt"), flipped = scratch("flipped.ckpt");
    ASSERT_EQ(quiet("render " + kRender + " --spp 2 -o " + out.string() + " --checkpoint " + ck.string()).code, 0);
    fs::remove(out);
    const std::string other = cornell + " --integrator bdpt --resolution 48x48 --max-depth 6 --seed 5";
    CliRun r = quiet("render " + other + " --spp 4 -o " + out.string() + " --resume " + ck.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("seed '4' there, '5' here"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("max_depth '5' there, '6' here"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out)) << "nothing may be written";
    const std::string bytes = slurp(ck);
    std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() - 10);
    r = quiet("render " + kRender + " --spp 4 -o " + out.string() + " --resume " + cut.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("damaged"), std::string::npos) << r.err;
    std::string changed = bytes;
    changed[changed.size() - 3] ^= 0x10;
    std::ofstream(flipped, std::ios::binary) << changed;
    r = quiet("render " + kRender + " --spp 4 -o " + out.string() + " --resume " + flipped.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("does not match its hash"), std::string::npos) << r.err;
    r = quiet("render " + kRender + " --spp 4 -o " + out.string() + " --resume " + scratch("missing.ckpt").string());
    EXPECT_EQ(r.code, 2);
    r = quiet("render " + kRender + " --spp 4 -o " + out.string() + " --checkpoint-every 5");
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--checkpoint-every needs --checkpoint"), std::string::npos) << r.err;
}
