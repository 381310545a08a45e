// `neumann compare` as a user runs it: a report that needs nothing outside itself, with every
// integrator's image, error images, table row and curve; given images instead of renders; and
// bad input refused with exit code 2 before anything is rendered.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>

#include "core/diagnostics.h"
#include "film/io/image_io.h"
#include "cli_helpers.h"

namespace fs = std::filesystem;
using namespace neumann::cli_test;

namespace {

const std::string cbox = scenes + "/cornell-box.json";

std::string decode_base64(const std::string& s) {
    std::string out;
    int bits = 0;
    uint32_t acc = 0;
    for (char c : s) {
        int v;
        if (c >= 'A' && c <= 'Z') v = c - 'A';
        else if (c >= 'a' && c <= 'z') v = c - 'a' + 26;
        else if (c >= '0' && c <= '9') v = c - '0' + 52;
        else if (c == '+') v = 62;
        else if (c == '/') v = 63;
        else break;
        acc = acc << 6 | uint32_t(v);
        bits += 6;
        if (bits >= 8) {
            bits -= 8;
            out += char((acc >> bits) & 0xff);
        }
    }
    return out;
}

int count(const std::string& text, const std::string& what) {
    int n = 0;
    for (size_t p = text.find(what); p != std::string::npos; p = text.find(what, p + 1)) ++n;
    return n;
}

}  // namespace

TEST(Compare, RendersEachIntegratorAndAReferenceIntoOneSelfContainedReport) {
    const fs::path report = scratch("cbox.html");
    const CliRun r = run("compare " + cbox + " --integrators path,bdpt --time 0.3 --ref-factor 2 --resolution 32x24 -o " +
                         report.string() + " -q");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string html = slurp(report);
    // Nothing from outside: every image is a PNG data URI, no script, style or link elsewhere.
    EXPECT_EQ(html.find("<link"), std::string::npos);
    EXPECT_EQ(html.find("src=\"http"), std::string::npos);
    EXPECT_EQ(html.find("<script src"), std::string::npos);
    const std::regex img_src("<img [^>]*src=\"([^\"]*)\"");
    int imgs = 0;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), img_src); it != std::sregex_iterator(); ++it, ++imgs) {
        const std::string src = (*it)[1];
        ASSERT_EQ(src.rfind("data:image/png;base64,", 0), 0u) << src.substr(0, 40);
        // Each decodes to a PNG of the render's size.
        std::string error;
        const auto png = neumann::decode_image(decode_base64(src.substr(22)), "png", true, error);
        ASSERT_TRUE(png) << error;
        EXPECT_EQ(png->width, 32);
        EXPECT_EQ(png->height, 24);
    }
    // Viewer (2), images (reference + 2), relative error (2), FLIP (2).
    EXPECT_EQ(imgs, 2 + 3 + 2 + 2);
    for (const std::string name : {"path", "bdpt"}) {
        EXPECT_NE(html.find("<tr data-name=\"" + name + "\">"), std::string::npos) << name;
        EXPECT_NE(html.find("class=\"curve\" data-name=\"" + name + "\""), std::string::npos) << name;
    }
    // The pre-exposed PNGs of the exposure control, 7 per image, besides those of the <img>s.
    EXPECT_EQ(count(html, "\"data:image/png;base64,"), 3 * 7 + imgs);
    // The reference is kept beside the report and named in it.
    const fs::path ref = scratch("cbox-reference.exr");
    EXPECT_TRUE(fs::exists(ref));
    EXPECT_NE(html.find("bdpt for 0.6 s"), std::string::npos);
    EXPECT_NE(html.find(ref.string()), std::string::npos);
}

TEST(Compare, GivenImagesAreComparedWithoutRendering) {
    const fs::path ref = scratch("given-ref.exr"), a = scratch("a.exr"), b = scratch("b.pfm"), report = scratch("given.html");
    ASSERT_EQ(run("render " + cbox + " -o " + ref.string() + " --resolution 32x24 --spp 64 --seed 5 -q").code, 0);
    ASSERT_EQ(run("render " + cbox + " -o " + a.string() + " --resolution 32x24 --spp 4 -q").code, 0);
    ASSERT_EQ(run("render " + cbox + " -o " + b.string() + " --resolution 32x24 --spp 16 -q").code, 0);
    const CliRun r = run("compare " + cbox + " --reference " + ref.string() + " --images four=" + a.string() + ",sixteen=" + b.string() +
                         " -o " + report.string() + " -q");
    ASSERT_EQ(r.code, 0) << r.err;
    const std::string html = slurp(report);
    EXPECT_NE(html.find("<tr data-name=\"four\">"), std::string::npos);
    EXPECT_NE(html.find("<tr data-name=\"sixteen\">"), std::string::npos);
    EXPECT_NE(html.find("the file " + a.string()), std::string::npos);
    EXPECT_EQ(html.find("class=\"curve\""), std::string::npos) << "given images have no curve";
    // Sixteen samples are closer to the reference than four: the relMSE column says so.
    const std::regex row("<tr data-name=\"(four|sixteen)\">(?:<td>[^<]*</td>){4}<td>([^<]*)</td>");
    std::map<std::string, double> e;
    for (auto it = std::sregex_iterator(html.begin(), html.end(), row); it != std::sregex_iterator(); ++it) e[(*it)[1]] = std::stod((*it)[2]);
    ASSERT_EQ(e.size(), 2u);
    EXPECT_LT(e["sixteen"], e["four"]);
}

TEST(Compare, BadInputExitsWithCode2BeforeRendering) {
    const fs::path report = scratch("never.html"), small = scratch("small.exr");
    std::string error;
    ASSERT_TRUE(neumann::write_image(small.string(), neumann::Image(8, 8), error)) << error;
    const std::string out = " -o " + report.string() + " -q";
    struct Case { std::string args, message; };
    const Case cases[] = {
        {"--integrators path,nope --time 1", "unknown integrator 'nope'"},
        {"--integrators path --time -1", "--time must be a number of seconds > 0"},
        {"--integrators path --time abc", "--time must be a number of seconds > 0"},
        {"--integrators path", "--time is needed"},
        {"--integrators path,path --time 1", "named twice"},
        {"--integrators path --time 1 --reference /nonexistent/ref.exr", "/nonexistent/ref.exr"},
        {"--integrators path --time 1 --ref-integrator nope", "unknown --ref-integrator 'nope'"},
        {"--images a=" + small.string() + " --reference /nonexistent/ref.exr", "/nonexistent/ref.exr"},
        {"--images a=/nonexistent/a.exr --reference " + small.string(), "/nonexistent/a.exr"},
        {"--images broken --reference " + small.string(), "name=file"},
        {"", "nothing to compare"},
    };
    for (const Case& c : cases) {
        const auto t0 = std::chrono::steady_clock::now();
        const CliRun r = run("compare " + cbox + " " + c.args + out);
        EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
        EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0.9) << c.args << " rendered first";
    }
    // A reference of another size than the render: refused by the render command before rendering.
    const CliRun r = run("compare " + cbox + " --integrators path --time 30 --resolution 32x24 --reference " + small.string() + out);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find(small.string() + "' is 8x8"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(report));
}
