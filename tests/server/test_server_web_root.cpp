// The HTTP port's web root (`serve --web-root`): the browser application's files at `/` with
// the content types a browser needs, nothing outside the root whatever the path says, and the
// routes untouched by it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "server_fixture.hpp"
#include "ws_client.hpp"

namespace drm1::test {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::json;

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream(p, std::ios::binary) << text;
}

/// A folder holding a web root and, beside it, a file no request may reach.
struct WebRootFolder {
  WebRootFolder() {
    write_file(root / "index.html", "<!doctype html><title>mission control</title>\n");
    write_file(root / "src" / "plugin.js", "export default function plugin() {}\n");
    write_file(root / "style.css", "body { margin: 0 }\n");
    write_file(root / "maps" / "index.html", "<p>maps</p>\n");
    write_file(root / ".hidden", "not for browsers\n");
    write_file(outside, "the state directory's secrets\n");
    // Two megabytes, written out a piece at a time by the server.
    std::string big;
    for (int i = 0; big.size() < 2u << 20; ++i) big += std::to_string(i) + ",";
    write_file(root / "big.js", big);
    fs::create_symlink(outside, root / "link-out.txt");
  }
  ~WebRootFolder() { fs::remove_all(base); }
  fs::path base = fs::temp_directory_path() / ("drm1-web-root-" + std::to_string(::getpid()));
  fs::path root = base / "web";
  fs::path outside = base / "secret.txt";
};

server::ServerOptions with_web_root(const fs::path& root) {
  auto o = http_test_options();
  o.web_root = root;
  return o;
}

TEST(ServerWebRoot, ServesTheApplicationsFilesWithTheirContentTypes) {
  WebRootFolder folder;
  TestServer server(with_web_root(folder.root));
  const unsigned short port = server.http_port();
  const HttpReply index = http_get(port, "/");
  ASSERT_EQ(index.status, 200) << index.body;
  EXPECT_EQ(index.headers.at("content-type"), "text/html; charset=utf-8");
  EXPECT_EQ(index.body, "<!doctype html><title>mission control</title>\n");
  EXPECT_EQ(http_get(port, "/index.html").body, index.body);
  const HttpReply js = http_get(port, "/src/plugin.js");
  EXPECT_EQ(js.status, 200);
  EXPECT_EQ(js.headers.at("content-type"), "text/javascript; charset=utf-8");
  EXPECT_EQ(js.headers.at("x-content-type-options"), "nosniff");
  EXPECT_EQ(http_get(port, "/style.css").headers.at("content-type"), "text/css; charset=utf-8");
  EXPECT_EQ(http_get(port, "/maps/").body, "<p>maps</p>\n");
  EXPECT_EQ(http_get(port, "/maps").body, "<p>maps</p>\n");
  EXPECT_EQ(http_get(port, "/src/%70lugin.js").status, 200) << "a %-escaped name is the name";
  std::ifstream in(folder.root / "big.js", std::ios::binary);
  const std::string big((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const HttpReply whole = http_get(port, "/big.js");
  EXPECT_EQ(whole.status, 200);
  EXPECT_EQ(whole.body.size(), big.size());
  EXPECT_TRUE(whole.body == big) << "the large file came back changed";
}

TEST(ServerWebRoot, NothingOutsideTheRootIsReachable) {
  WebRootFolder folder;
  TestServer server(with_web_root(folder.root));
  const unsigned short port = server.http_port();
  // Each is refused as a missing file would be, and says nothing of what lies outside.
  expect_http_refusals(port, {
                                 {"/../secret.txt", 404, "not_found"},
                                 {"/src/../../secret.txt", 404, "not_found"},
                                 {"/%2e%2e/secret.txt", 404, "not_found"},
                                 {"/%2E%2E%2Fsecret.txt", 404, "not_found"},
                                 {"/src/..%2f..%2fsecret.txt", 404, "not_found"},
                                 {"/..%5csecret.txt", 404, "not_found"},
                                 {"/link-out.txt", 404, "not_found"},
                                 {"/.hidden", 404, "not_found"},
                                 {"/index.html%00.png", 404, "not_found"},
                                 {"/missing.js", 404, "not_found"},
                                 {"/%zz", 404, "not_found"},
                             });
  // Straight bytes on the socket, as a client that does not tidy its path would send them.
  const std::string raw =
      http_raw(port, "GET /../secret.txt HTTP/1.1\r\nHost: x\r\nConnection: close\r\n\r\n");
  EXPECT_EQ(raw.rfind("HTTP/1.1 404", 0), 0u) << raw.substr(0, 200);
  EXPECT_EQ(raw.find("secrets"), std::string::npos);
}

TEST(ServerWebRoot, TheRoutesStayTheRoutesAndAnEmptyRootLeavesTheIndex) {
  WebRootFolder folder;
  {
    TestServer server(with_web_root(folder.root));
    const HttpReply routes = http_get(server.http_port(), "/routes");
    ASSERT_EQ(routes.status, 200);
    EXPECT_EQ(json::parse(routes.body)["server"], "drm1-server");
    EXPECT_EQ(http_get(server.http_port(), "/history").status, 400) << "still the route";
    WsClient ws(server.http_port());
    EXPECT_EQ(ws.hello("browser")["type"], "welcome");
  }
  // A web root without an index.html (the app not built yet): `/` is the JSON index.
  fs::remove(folder.root / "index.html");
  TestServer server(with_web_root(folder.root));
  const HttpReply index = http_get(server.http_port(), "/");
  ASSERT_EQ(index.status, 200);
  EXPECT_EQ(index.headers.at("content-type"), "application/json");
  EXPECT_TRUE(json::parse(index.body).contains("routes"));
}

}  // namespace
}  // namespace drm1::test
