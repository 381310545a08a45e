// Distributed rendering (docs/distributed.md): `mpirun -np N neumann render` must write the
// bit-identical image of the one-process render for every integrator, and a rank that dies must
// leave no image behind. Skipped when neumann was built without MPI or mpirun was not found.
#include <gtest/gtest.h>

#include <sstream>

#include "app/cli_helpers.h"

namespace neumann {
namespace {

using namespace cli_test;

#ifdef NEU_MPIEXEC
// OpenMPI refuses root without these and more ranks than cores without oversubscription; other
// MPIs ignore the variables.
const std::string mpi_env =
    "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1 "
    "PRTE_MCA_rmaps_default_mapping_policy=:oversubscribe";

/// The sanitizers' options for the ranks: MPI's own libraries leak at MPI_Finalize by design,
/// so a sanitizer build checks the ranks for everything but leaks (one process is still checked
/// for leaks, by the renders of run()).
std::string sanitizer_env() {
    const char* a = std::getenv("ASAN_OPTIONS");
    return std::string("ASAN_OPTIONS=") + (a && *a ? std::string(a) + ":" : "") + "detect_leaks=0";
}

/// `mpirun -np ranks neumann args` with `env` set for every rank.
CliRun mpirun(int ranks, const std::string& args, const std::string& env = "") {
    const fs::path err = scratch("mpi_stderr.txt");
    const std::string cmd = "env " + mpi_env + " " + sanitizer_env() + " " + env + " " + NEU_MPIEXEC + " -np " + std::to_string(ranks) + " " + exe +
                            " " + args + " 2> " + err.string() + " > /dev/null";
    const int status = std::system(cmd.c_str());
    const int code = WIFEXITED(status) ? WEXITSTATUS(status) : (WIFSIGNALED(status) ? 128 + WTERMSIG(status) : -1);
    return {code, slurp(err)};
}

/// Small and quick, every integrator's own budget kept small; the chains' bootstraps too.
std::string render_args(const std::string& integrator, const fs::path& out, const std::string& extra = "",
                        const std::string& resolution = "64x48", int threads = 1) {
    std::string a = "render " + scenes + "/cornell-box.json -q --resolution " + resolution + " --spp 3 --seed 7 --threads " + std::to_string(threads) + " --integrator " + integrator +
                    " -o " + out.string() + " " + extra;
    if (integrator == "pssmlt" || integrator == "mmlt") a += " --param bootstrap=2000 --param chains=64";
    if (integrator == "erpt") a += " --param bootstrap=2000";
    return a;
}

/// The names `neumann info --integrators` lists (one per line that starts with a name).
std::vector<std::string> integrators() {
    const fs::path out = scratch("integrators.txt");
    EXPECT_EQ(std::system((exe + " info --integrators > " + out.string()).c_str()), 0);
    std::istringstream in(slurp(out));
    std::vector<std::string> names;
    for (std::string line; std::getline(in, line);)
        if (!line.empty() && line[0] >= 'a' && line[0] <= 'z') names.push_back(line.substr(0, line.find(' ')));
    return names;
}

TEST(MpiRender, EveryIntegratorGivesTheOneProcessImageWithTwoRanks) {
    const std::vector<std::string> names = integrators();
    ASSERT_GE(names.size(), 10u);
    for (const std::string& name : names) {
        const fs::path one = scratch("one_" + name + ".pfm"), two = scratch("two_" + name + ".pfm");
        ASSERT_EQ(run(render_args(name, one)).code, 0) << name;
        const CliRun r = mpirun(2, render_args(name, two));
        ASSERT_EQ(r.code, 0) << name << ": " << r.err;
        const std::string a = slurp(one), b = slurp(two);
        EXPECT_FALSE(a.empty()) << name;
        EXPECT_TRUE(a == b) << name << ": the image of two ranks differs from the one-process image";
    }
}

TEST(MpiRender, ThreeRanksSplitTheTilesUnevenlyAndKeepTheLayers) {
    // 72x24: 5x2 tiles, partly outside the image, 4 + 3 + 3 of them; mmlt's 64 chains: 22 + 21 + 21.
    for (const std::string name : {"path", "sppm", "mmlt"}) {
        const std::string aov = "--aov albedo,variance";
        const fs::path one = scratch("one3_" + name + ".exr"), three = scratch("three_" + name + ".exr");
        ASSERT_EQ(run(render_args(name, one, aov, "72x24")).code, 0) << name;
        // Two threads each: the threads' split of a rank's tiles changes nothing either.
        const CliRun r = mpirun(3, render_args(name, three, aov, "72x24", 2));
        ASSERT_EQ(r.code, 0) << name << ": " << r.err;
        EXPECT_TRUE(slurp(one) == slurp(three)) << name << ": the image of three ranks differs";
    }
}

TEST(MpiRender, StrategyImagesAndCropsAreTheOneProcessOnes) {
    // BDPT's per-strategy images come from rank 0 alone and hold every rank's splats; a crop's
    // tiles are the window's.
    const fs::path d1 = scratch("strategies1"), d2 = scratch("strategies2");
    const fs::path one = scratch("crop1.exr"), two = scratch("crop2.exr");
    const std::string extra = "--crop 5,7,50,40 --write-strategies ";
    ASSERT_EQ(run(render_args("bdpt", one, extra + d1.string())).code, 0);
    const CliRun r = mpirun(2, render_args("bdpt", two, extra + d2.string()));
    ASSERT_EQ(r.code, 0) << r.err;
    EXPECT_TRUE(slurp(one) == slurp(two));
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(d1)) {
        ++files;
        EXPECT_TRUE(slurp(e.path()) == slurp(d2 / e.path().filename())) << e.path().filename();
    }
    EXPECT_GT(files, 10u);
}

TEST(MpiRender, RanksWithAnotherSeedGiveAnotherImage) {
    // The comparison above can fail: ranks 1.. with another seed change their tiles.
    for (const std::string name : {"path", "bdpt"}) {
        const fs::path one = scratch("neg1_" + name + ".pfm"), two = scratch("neg2_" + name + ".pfm");
        ASSERT_EQ(run(render_args(name, one)).code, 0);
        ASSERT_EQ(mpirun(2, render_args(name, two), "NEU_TEST_MPI_SEED_OFFSET=1").code, 0);
        EXPECT_FALSE(slurp(one) == slurp(two)) << name;
    }
}

TEST(MpiRender, ARankThatDiesLeavesNoImage) {
    const fs::path out = scratch("dies.pfm");
    fs::remove(out);
    CliRun r = mpirun(2, render_args("path", out), "NEU_TEST_MPI_ABORT_RANK=1");
    EXPECT_NE(r.code, 0);
    EXPECT_FALSE(fs::exists(out));
    // An image already there stays as it was.
    { std::ofstream(out) << "earlier image"; }
    r = mpirun(2, render_args("bdpt", out), "NEU_TEST_MPI_ABORT_RANK=1");
    EXPECT_NE(r.code, 0);
    EXPECT_EQ(slurp(out), "earlier image");
    for (const auto& e : fs::directory_iterator(out.parent_path()))
        EXPECT_EQ(e.path().filename().string().find("dies.pfm."), std::string::npos) << e.path();
}

TEST(MpiRender, StatsNameTheRanksAndUnsupportedOptionsAreRefused) {
    const fs::path out = scratch("stats.pfm"), stats = scratch("stats.json");
    ASSERT_EQ(mpirun(2, render_args("path", out, "--stats " + stats.string())).code, 0);
    EXPECT_NE(slurp(stats).find("\"ranks\": 2"), std::string::npos) << slurp(stats);
    const CliRun r = mpirun(2, render_args("path", out, "--checkpoint " + scratch("c.ckpt").string()));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--checkpoint is not supported by a distributed render"), std::string::npos) << r.err;
}
#else
TEST(MpiRender, SkippedWithoutMpi) { GTEST_SKIP() << "neumann was built without MPI, or mpirun was not found"; }
#endif

}  // namespace
}  // namespace neumann
