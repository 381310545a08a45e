// `render --serve`'s bad input: a malformed address, a non-loopback one without --serve-remote,
// a port already taken. Each exits 2 before rendering and leaves an existing output untouched.
// (tests/app/preview_in_chromium.py drives the page itself.)
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>

#include "cli_helpers.h"

namespace neumann::cli_test {
namespace {

const std::string kScene = scenes + "/cornell-box.json";

class PreviewCli : public ::testing::Test {
  protected:
    void SetUp() override {
#ifndef NEU_HAVE_PREVIEW
        GTEST_SKIP() << "this build has no live preview (cpp-httplib was not found)";
#endif
    }
};

TEST_F(PreviewCli, BadServeAddressesExit2AndKeepTheOutput) {
    const fs::path out = scratch("preview_keep.pfm");
    std::ofstream(out) << "precious";
    struct Case { std::string args, message; };
    const Case cases[] = {
        {"--serve 127.0.0.1:99999", "is not HOST:PORT"},
        {"--serve nonsense:port", "is not HOST:PORT"},
        {"--serve ::1:80", "IPv6 address in brackets"},
        {"--serve 0.0.0.0:0", "is not a loopback address"},
        {"--serve 192.0.2.1:8080", "is not a loopback address"},
    };
    for (const Case& c : cases) {
        const CliRun r = run("render " + kScene + " --spp 1 --resolution 8x8 -o " + out.string() + " " + c.args);
        EXPECT_EQ(r.code, 2) << c.args << ": " << r.err;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.args << ": " << r.err;
        EXPECT_EQ(slurp(out), "precious") << c.args;
    }
}

TEST_F(PreviewCli, APortInUseExits2) {
    const int sock = ::socket(AF_INET, SOCK_STREAM, 0);
    ASSERT_GE(sock, 0);
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    addr.sin_port = 0;
    ASSERT_EQ(::bind(sock, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)), 0);
    ASSERT_EQ(::listen(sock, 1), 0);
    socklen_t len = sizeof(addr);
    ASSERT_EQ(::getsockname(sock, reinterpret_cast<sockaddr*>(&addr), &len), 0);
    const int port = ntohs(addr.sin_port);
    const fs::path out = scratch("preview_busy.pfm");
    const CliRun r = run("render " + kScene + " --spp 1 --resolution 8x8 -o " + out.string() + " --serve 127.0.0.1:" +
                         std::to_string(port));
    ::close(sock);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_NE(r.err.find("cannot listen"), std::string::npos) << r.err;
    EXPECT_FALSE(fs::exists(out));
}

TEST_F(PreviewCli, AServedRenderThatRunsToTheEndIsTheSameImage) {
    // Nobody presses stop: the render reaches --spp, says where the page was, and the output is
    // bit for bit the one without --serve.
    const fs::path a = scratch("served.pfm"), b = scratch("plain.pfm");
    const std::string common = "render " + kScene + " --spp 8 --resolution 32x24 --seed 3 --quiet ";
    const CliRun served = run(common + "-o " + a.string() + " --serve 127.0.0.1:0");
    ASSERT_EQ(served.code, 0) << served.err;
    EXPECT_NE(served.err.find("live preview at http://127.0.0.1:"), std::string::npos) << served.err;
    ASSERT_EQ(run(common + "-o " + b.string()).code, 0);
    EXPECT_EQ(slurp(a), slurp(b));
}

}  // namespace
}  // namespace neumann::cli_test
