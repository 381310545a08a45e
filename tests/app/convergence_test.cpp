// `render --reference --error-log` and `--write-partial-images` as a user runs them: one row per
// pass whose last error is that of the final image, references of the wrong size refused before
// rendering, and partial images that are valid, say what they hold, and leave the final image as
// it would be without them.
#include <gtest/gtest.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfStringAttribute.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "core/diagnostics.h"
#include "film/image_metrics.h"
#include "film/io/image_io.h"
#include "cli_helpers.h"

namespace fs = std::filesystem;
using namespace neumann::cli_test;

namespace {

const std::string cbox = scenes + "/cornell-box.json";

neumann::Image read(const fs::path& p) {
    neumann::Diagnostics diag;
    auto img = neumann::read_image(p.string(), diag);
    EXPECT_TRUE(img) << diag.to_string();
    return img ? *img : neumann::Image();
}

struct Row { int pass, spp; double seconds, rel_mse, mape; };

std::vector<Row> read_log(const fs::path& p) {
    std::istringstream in(slurp(p));
    std::string line;
    std::getline(in, line);
    EXPECT_EQ(line, "pass,spp,seconds,relmse,mape");
    std::vector<Row> rows;
    while (std::getline(in, line)) {
        Row r{};
        EXPECT_EQ(std::sscanf(line.c_str(), "%d,%d,%lf,%lf,%lf", &r.pass, &r.spp, &r.seconds, &r.rel_mse, &r.mape), 5) << line;
        rows.push_back(r);
    }
    return rows;
}

// A reference of another seed, so that the render's error does not vanish at its spp.
const fs::path& reference() {
    static const fs::path ref = [] {
        const fs::path p = scratch("reference.exr");
        const CliRun r = run("render " + cbox + " -o " + p.string() + " --resolution 32x24 --spp 256 --seed 99 -q");
        EXPECT_EQ(r.code, 0) << r.err;
        return p;
    }();
    return ref;
}

}  // namespace

TEST(ErrorLog, OneRowPerPassAndTheLastIsTheErrorOfTheFinalImage) {
    // pssmlt has a driver of its own; sppm completes every developed image with its photon density.
    for (const std::string integrator : {"path", "bdpt", "pssmlt", "sppm"}) {
        const fs::path out = scratch(integrator + ".exr"), log = scratch(integrator + ".csv");
        const CliRun r = run("render " + cbox + " -o " + out.string() + " --integrator " + integrator +
                          " --resolution 32x24 --spp 24 --reference " + reference().string() + " --error-log " + log.string() + " -q");
        ASSERT_EQ(r.code, 0) << integrator << ": " << r.err;
        const std::vector<Row> rows = read_log(log);
        ASSERT_GE(rows.size(), 2u) << integrator;
        for (size_t i = 0; i < rows.size(); ++i) {
            EXPECT_EQ(rows[i].pass, int(i) + 1);
            EXPECT_GT(rows[i].rel_mse, 0);
            if (i > 0) {
                EXPECT_GT(rows[i].spp, rows[i - 1].spp) << integrator;
                EXPECT_GE(rows[i].seconds, rows[i - 1].seconds) << integrator;
            }
        }
        EXPECT_EQ(rows.back().spp, 24) << integrator;
        const neumann::Image final_image = read(out), ref = read(reference());
        const double e = neumann::rel_mse(final_image, ref), m = neumann::mape(final_image, ref);
        EXPECT_NEAR(rows.back().rel_mse, e, 1e-6 * e) << integrator;
        EXPECT_NEAR(rows.back().mape, m, 1e-6 * m) << integrator;
        EXPECT_EQ(r.err, "") << integrator << ": no correction of the last row may be needed";
    }
}

TEST(ErrorLog, TheErrorFallsAsSamplesGrow) {
    const fs::path out = scratch("falls.exr"), log = scratch("falls.csv");
    const CliRun r = run("render " + cbox + " -o " + out.string() + " --resolution 32x24 --spp 128 --reference " +
                      reference().string() + " --error-log " + log.string() + " -q");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::vector<Row> rows = read_log(log);
    ASSERT_GE(rows.size(), 3u);
    EXPECT_LT(rows.back().rel_mse, rows.front().rel_mse / 8) << "128 times the samples";
}

TEST(ErrorLog, BadReferencesAreRefusedBeforeRendering) {
    // 2^24 spp would take hours: an answer within seconds proves nothing was rendered.
    const std::string huge = " --spp 16777216 -q -o " + scratch("never.exr").string();
    const fs::path wrong = scratch("wrong-size.exr"), log = scratch("never.csv");
    std::string error;
    ASSERT_TRUE(neumann::write_image(wrong.string(), neumann::Image(20, 10), error)) << error;
    const auto t0 = std::chrono::steady_clock::now();
    CliRun r = run("render " + cbox + " --resolution 32x24 --reference " + wrong.string() + " --error-log " + log.string() + huge);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(wrong.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("20x10"), std::string::npos) << r.err;
    r = run("render " + cbox + " --resolution 32x24 --reference /nonexistent/ref.exr --error-log " + log.string() + huge);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("/nonexistent/ref.exr"), std::string::npos) << r.err;
    r = run("render " + cbox + " --resolution 32x24 --reference " + reference().string() + huge);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--error-log"), std::string::npos) << r.err;
    r = run("render " + cbox + " --resolution 32x24 --write-partial-images 0" + huge);
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("--write-partial-images must be a number of seconds > 0"), std::string::npos) << r.err;
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 10);
}

TEST(PartialImages, TheFinalImageIsBitIdenticalWithAndWithoutThem) {
    for (const char* ext : {".exr", ".png"}) {
        const fs::path plain = scratch(std::string("plain") + ext), partial = scratch(std::string("partial") + ext);
        const std::string common = " --integrator bdpt --resolution 32x24 --spp 64 -q";
        CliRun r = run("render " + cbox + " -o " + plain.string() + common);
        ASSERT_EQ(r.code, 0) << r.err;
        // A partial image after every pass (they are written between passes).
        r = run("render " + cbox + " -o " + partial.string() + common + " --write-partial-images 0.000001");
        ASSERT_EQ(r.code, 0) << r.err;
        EXPECT_EQ(slurp(plain), slurp(partial)) << ext;
    }
}

TEST(PartialImages, AKilledRenderLeavesAValidPartialImageThatSaysWhatItHolds) {
    // SIGKILL gives the renderer no chance to write anything: what is there is a partial image.
    const fs::path out = scratch("killed.exr");
    fs::remove(out);
    const int status = std::system(("timeout -s KILL 3 " + exe + " render " + cbox + " -o " + out.string() +
                                    " --resolution 32x24 --spp 16777216 --write-partial-images 0.3 -q 2>/dev/null")
                                       .c_str());
    ASSERT_TRUE(WIFSIGNALED(status) || (WIFEXITED(status) && WEXITSTATUS(status) == 137)) << status;
    ASSERT_TRUE(fs::exists(out));
    const neumann::Image img = read(out);
    EXPECT_EQ(img.width, 32);
    Imf::InputFile file(out.string().c_str());
    const auto* partial = file.header().findTypedAttribute<Imf::StringAttribute>("neumann:partial");
    const auto* spp = file.header().findTypedAttribute<Imf::StringAttribute>("neumann:spp");
    const auto* seconds = file.header().findTypedAttribute<Imf::StringAttribute>("neumann:seconds");
    ASSERT_TRUE(partial && spp && seconds);
    EXPECT_EQ(partial->value(), "true");
    EXPECT_GT(std::stoi(spp->value()), 0);
    EXPECT_GE(std::stod(seconds->value()), 0.3);
    // No temporary file is left beside it except possibly the one being written when killed.
    int others = 0;
    for (const auto& e : fs::directory_iterator(out.parent_path()))
        if (e.path().filename().string().rfind("killed.exr.tmp", 0) == 0) ++others;
    EXPECT_LE(others, 1);
}
