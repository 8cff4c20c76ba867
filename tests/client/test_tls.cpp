// drm1-cli --tls against drm1-server serve --tls-cert/--tls-key over loopback: certificates made
// for the test with the openssl command; a trusted one works end to end (ping, a key pressed),
// and every way of not being trusted fails the handshake with a message that says so.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "tests/client/process.hpp"

using namespace drm1::client::testing;
using namespace std::chrono_literals;

namespace {

std::filesystem::path temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() /
                   ("drm1_tls_" + std::to_string(getpid()) + "_" +
                    ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::create_directories(dir);
  return dir;
}

// A self-signed certificate and its key, for the names in `san` (openssl's subjectAltName).
bool make_certificate(const std::filesystem::path& dir, const std::string& name,
                      const std::string& san) {
  const ProcessResult r =
      run_process({"/usr/bin/env", "openssl", "req", "-x509", "-newkey", "ec", "-pkeyopt",
                   "ec_paramgen_curve:prime256v1", "-nodes", "-days", "2", "-subj", "/CN=" + name,
                   "-addext", "subjectAltName=" + san, "-keyout", (dir / (name + ".key")).string(),
                   "-out", (dir / (name + ".pem")).string()},
                  30s);
  if (r.exit_code != 0) ADD_FAILURE() << r.output;
  return r.exit_code == 0;
}

class Tls : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = temp_dir();
    ASSERT_TRUE(make_certificate(dir_, "server", "IP:127.0.0.1,DNS:localhost"));
    ASSERT_TRUE(make_certificate(dir_, "stranger", "IP:127.0.0.1"));
    ASSERT_TRUE(make_certificate(dir_, "elsewhere", "DNS:example.org"));
  }
  void TearDown() override {
    server_.stop();
    if (HasFailure()) std::cerr << "server log:\n" << server_.log() << "\n";
    std::filesystem::remove_all(dir_);
  }
  bool start(const std::string& cert) {
    return server_.start({"--scenario",
                          std::string(DRM1_SOURCE_DIR) + "/scenarios/deorbit-autopilot.scn",
                          "--state-dir", "", "--tls-cert", (dir_ / (cert + ".pem")).string(),
                          "--tls-key", (dir_ / (cert + ".key")).string()});
  }
  ProcessResult cli(const std::vector<std::string>& args) {
    std::vector<std::string> argv = {DRM1_CLI_BINARY, "--port", std::to_string(server_.port())};
    argv.insert(argv.end(), args.begin(), args.end());
    return run_process(argv, 30s);
  }
  std::string ca(const std::string& name) const { return (dir_ / (name + ".pem")).string(); }

  std::filesystem::path dir_;
  ServerProcess server_;
};

TEST_F(Tls, ATrustedCertificateCarriesTheProtocol) {
  ASSERT_TRUE(start("server")) << server_.why();
  const ProcessResult ping = cli({"--tls", "--ca", ca("server"), "ping"});
  EXPECT_EQ(ping.exit_code, 0) << ping.output;
  EXPECT_NE(ping.output.find("pong"), std::string::npos) << ping.output;
  const ProcessResult key = cli({"--tls", "--ca", ca("server"), "key", "cargo_lander1", "q"});
  EXPECT_EQ(key.exit_code, 0) << key.output;
  EXPECT_NE(key.output.find("deorbit program on"), std::string::npos) << key.output;
  // The name checked is the one connected to: localhost is in the certificate too.
  const ProcessResult by_name = cli({"--host", "localhost", "--tls", "--ca", ca("server"), "ping"});
  EXPECT_EQ(by_name.exit_code, 0) << by_name.output;
}

TEST_F(Tls, EveryUntrustedWayInIsRefusedAndSaysWhy) {
  ASSERT_TRUE(start("server")) << server_.why();
  const ProcessResult plain = cli({"ping"});
  EXPECT_NE(plain.exit_code, 0) << plain.output;
  const ProcessResult other_ca = cli({"--tls", "--ca", ca("stranger"), "ping"});
  EXPECT_NE(other_ca.exit_code, 0);
  EXPECT_NE(other_ca.output.find("certificate verify failed"), std::string::npos)
      << other_ca.output;
  const ProcessResult no_file = cli({"--tls", "--ca", (dir_ / "none.pem").string(), "ping"});
  EXPECT_NE(no_file.exit_code, 0);
  EXPECT_NE(no_file.output.find("none.pem"), std::string::npos) << no_file.output;
  // The server goes on serving the trusted after all of that.
  EXPECT_EQ(cli({"--tls", "--ca", ca("server"), "ping"}).exit_code, 0);
}

TEST_F(Tls, ACertificateForAnotherHostIsRefused) {
  ASSERT_TRUE(start("elsewhere")) << server_.why();
  const ProcessResult r = cli({"--tls", "--ca", ca("elsewhere"), "ping"});
  EXPECT_NE(r.exit_code, 0);
  EXPECT_NE(r.output.find("certificate verify failed"), std::string::npos) << r.output;
}

TEST_F(Tls, ServeRefusesAKeyThatIsNotTheCertificatesAndHalfAPair) {
  const std::string server = DRM1_SERVER_BINARY;
  const std::string scenario = std::string(DRM1_SOURCE_DIR) + "/scenarios/deorbit-autopilot.scn";
  const ProcessResult mismatch =
      run_process({server, "serve", "--scenario", scenario, "--state-dir", "", "--port", "0",
                   "--tls-cert", ca("server"), "--tls-key", (dir_ / "stranger.key").string()},
                  30s);
  EXPECT_EQ(mismatch.exit_code, 1) << mismatch.output;
  EXPECT_NE(mismatch.output.find("not a PEM private key of --tls-cert"), std::string::npos)
      << mismatch.output;
  const ProcessResult half = run_process({server, "serve", "--scenario", scenario, "--state-dir",
                                          "", "--port", "0", "--tls-cert", ca("server")},
                                         30s);
  EXPECT_EQ(half.exit_code, 2) << half.output;
}

}  // namespace
