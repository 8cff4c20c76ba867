// PROTOCOL.md is the contract: every message type the server handles and every error code it
// sends is documented there, with an example line.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "protocol/wire.hpp"
#include "server/server.hpp"

namespace drm1::test {
namespace {

std::string protocol_doc() {
  std::ifstream in(std::string(DRM1_SOURCE_DIR) + "/protocol/PROTOCOL.md");
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(ProtocolDoc, EveryClientMessageIsDocumentedWithAnExample) {
  const std::string doc = protocol_doc();
  ASSERT_FALSE(doc.empty());
  for (const auto& type : server::Server::message_types()) {
    EXPECT_NE(doc.find("| `" + type + "`"), std::string::npos) << type << " is missing from the message table";
    EXPECT_NE(doc.find("> {\"type\":\"" + type + "\""), std::string::npos) << type << " has no example";
  }
}

TEST(ProtocolDoc, EveryServerMessageIsDocumentedWithAnExample) {
  const std::string doc = protocol_doc();
  for (const char* type : {"welcome", "pong", "ok", "error", "state", "event", "key_applied", "notice", "disconnect"}) {
    EXPECT_NE(doc.find(std::string("| `") + type + "`"), std::string::npos) << type;
    EXPECT_NE(doc.find(std::string("< {\"type\":\"") + type + "\""), std::string::npos) << type << " has no example";
  }
}

TEST(ProtocolDoc, EveryErrorCodeIsDocumented) {
  const std::string doc = protocol_doc();
  for (const auto code : protocol::all_error_codes()) {
    const std::string name(protocol::to_string(code));
    EXPECT_NE(doc.find("| `" + name + "` |"), std::string::npos) << name;
  }
}

}  // namespace
}  // namespace drm1::test
