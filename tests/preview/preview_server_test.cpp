// The live preview's server in process, through cpp-httplib's client: the address rules of
// --serve, the answers to each route, and that only POST /stop sets the stop flag.
#include <gtest/gtest.h>
#include <httplib.h>

#include "film/io/image_io.h"
#include "preview/preview_server.h"

namespace neumann {
namespace {

TEST(ServeAddress, ParsesHostPortForms) {
    ServeAddress a;
    std::string error;
    ASSERT_TRUE(parse_serve_address("127.0.0.1:8080", a, error)) << error;
    EXPECT_EQ(a.host, "127.0.0.1");
    EXPECT_EQ(a.port, 8080);
    ASSERT_TRUE(parse_serve_address(":0", a, error));
    EXPECT_EQ(a.host, "127.0.0.1");
    EXPECT_EQ(a.port, 0);
    ASSERT_TRUE(parse_serve_address("9000", a, error));
    EXPECT_EQ(a.port, 9000);
    ASSERT_TRUE(parse_serve_address("[::1]:7", a, error));
    EXPECT_EQ(a.host, "::1");
    EXPECT_EQ(a.port, 7);
    ASSERT_TRUE(parse_serve_address("localhost:80", a, error));
    EXPECT_EQ(a.host, "localhost");
}

TEST(ServeAddress, RejectsMalformed) {
    ServeAddress a;
    for (const char* bad : {"127.0.0.1:", "127.0.0.1:65536", "host:port", "::1:80", "[::1]80", "[::1", "x:-1", "1:123456"}) {
        std::string error;
        EXPECT_FALSE(parse_serve_address(bad, a, error)) << bad;
        EXPECT_NE(error.find("--serve"), std::string::npos) << bad;
    }
}

TEST(ServeAddress, LoopbackOnlyThisMachine) {
    EXPECT_TRUE(is_loopback_host("127.0.0.1"));
    EXPECT_TRUE(is_loopback_host("127.1.2.3"));
    EXPECT_TRUE(is_loopback_host("::1"));
    EXPECT_TRUE(is_loopback_host("localhost"));
    EXPECT_FALSE(is_loopback_host("0.0.0.0"));
    EXPECT_FALSE(is_loopback_host("192.168.1.2"));
    EXPECT_FALSE(is_loopback_host("128.0.0.1"));
    EXPECT_FALSE(is_loopback_host("127.0.0.1.example.com"));
    EXPECT_FALSE(is_loopback_host("::"));
}

class PreviewServerTest : public ::testing::Test {
  protected:
    void SetUp() override {
        PreviewInfo info;
        info.scene = "box \"quoted\".json";
        info.integrator = "path";
        info.width = 4;
        info.height = 2;
        std::string error;
        ASSERT_TRUE(server.start({"127.0.0.1", 0}, info, error)) << error;
        ASSERT_GT(server.port(), 0);
    }
    httplib::Client client() { return httplib::Client("127.0.0.1", server.port()); }
    PreviewServer server;
};

TEST_F(PreviewServerTest, ServesThePageAndStatus) {
    auto c = client();
    auto page = c.Get("/");
    ASSERT_TRUE(page);
    EXPECT_EQ(page->status, 200);
    EXPECT_NE(page->body.find("id=\"stop\""), std::string::npos);
    EXPECT_NE(page->body.find("id=\"exposure\""), std::string::npos);
    PreviewProgress p;
    p.spp = 12;
    p.target_spp = 64;
    p.fraction = 0.1875;
    server.set_progress(p);
    auto status = c.Get("/status");
    ASSERT_TRUE(status);
    EXPECT_EQ(status->status, 200);
    EXPECT_NE(status->body.find("\"spp\": 12"), std::string::npos) << status->body;
    EXPECT_NE(status->body.find("\"target_spp\": 64"), std::string::npos);
    EXPECT_NE(status->body.find("\"state\": \"rendering\""), std::string::npos);
    EXPECT_NE(status->body.find("box \\\"quoted\\\".json"), std::string::npos) << status->body;
    EXPECT_NE(status->body.find("\"image_version\": 0"), std::string::npos);
}

TEST_F(PreviewServerTest, ImageIsThePngOfTheLatestPass) {
    auto c = client();
    auto none = c.Get("/image.png");
    ASSERT_TRUE(none);
    EXPECT_EQ(none->status, 503);  // no pass has finished yet
    server.set_image(Image(4, 2, Spectrum(0.5f)));
    auto first = c.Get("/image.png");
    ASSERT_TRUE(first);
    ASSERT_EQ(first->status, 200);
    EXPECT_EQ(first->get_header_value("Content-Type"), "image/png");
    std::string error;
    const auto decoded = decode_image(first->body, "png", false, error);
    ASSERT_TRUE(decoded) << error;
    EXPECT_EQ(decoded->width, 4);
    EXPECT_EQ(decoded->height, 2);
    auto brighter = c.Get("/image.png?exposure=2");
    ASSERT_TRUE(brighter);
    ASSERT_EQ(brighter->status, 200);
    EXPECT_NE(brighter->body, first->body);  // the exposure reaches the tone mapping
    server.set_image(Image(4, 2, Spectrum(0.0f)));
    auto second = c.Get("/image.png");
    ASSERT_TRUE(second);
    EXPECT_NE(second->body, first->body);  // a new pass's image replaces the old one
    auto status = c.Get("/status");
    EXPECT_NE(status->body.find("\"image_version\": 2"), std::string::npos);
}

TEST_F(PreviewServerTest, BadRequestsAre4xxAndDoNotStop) {
    auto c = client();
    server.set_image(Image(4, 2));
    for (const char* q : {"/image.png?exposure=abc", "/image.png?exposure=", "/image.png?exposure=21",
                          "/image.png?exposure=nan", "/image.png?exposure=1x"}) {
        auto r = c.Get(q);
        ASSERT_TRUE(r) << q;
        EXPECT_EQ(r->status, 400) << q;
    }
    auto missing = c.Get("/nothing-here");
    ASSERT_TRUE(missing);
    EXPECT_EQ(missing->status, 404);
    auto get_stop = c.Get("/stop");
    ASSERT_TRUE(get_stop);
    EXPECT_EQ(get_stop->status, 405);
    auto big = c.Post("/stop", std::string(5000, 'x'), "text/plain");
    ASSERT_TRUE(big);
    EXPECT_EQ(big->status, 413);
    EXPECT_FALSE(server.stop_requested());
    auto stop = c.Post("/stop");
    ASSERT_TRUE(stop);
    EXPECT_EQ(stop->status, 202);
    EXPECT_TRUE(server.stop_requested());
    EXPECT_TRUE(server.stop_flag()->load());
    EXPECT_NE(c.Get("/status")->body.find("\"state\": \"stopping\""), std::string::npos);
    server.set_finished("stopped");
    EXPECT_NE(c.Get("/status")->body.find("\"state\": \"stopped\""), std::string::npos);
}

TEST(PreviewServer, RefusesAPortInUse) {
    PreviewServer a, b;
    std::string error;
    ASSERT_TRUE(a.start({"127.0.0.1", 0}, {}, error)) << error;
    EXPECT_FALSE(b.start({"127.0.0.1", a.port()}, {}, error));
    EXPECT_NE(error.find("cannot listen"), std::string::npos) << error;
}

}  // namespace
}  // namespace neumann
