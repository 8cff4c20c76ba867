// The protocol's line decoding, field readers, names and base64.
#include <gtest/gtest.h>

#include "protocol/base64.hpp"
#include "protocol/wire.hpp"

namespace drm1::protocol {
namespace {

ErrorCode code_of(const std::string& line) {
  try {
    parse_line(line);
  } catch (const ProtocolError& e) {
    return e.code;
  }
  return ErrorCode::Internal;  // "no error"
}

TEST(Wire, LinesDecodeToObjectsOrNameTheirFault) {
  EXPECT_EQ(parse_line(R"({"type":"ping","id":3})")["id"], 3);
  EXPECT_EQ(code_of("nope"), ErrorCode::BadJson);
  EXPECT_EQ(code_of("[]"), ErrorCode::NotObject);
  EXPECT_EQ(code_of(R"({"x":1e999})"), ErrorCode::BadNumber);
  EXPECT_EQ(code_of(R"({"x":NaN})"), ErrorCode::BadNumber);
  EXPECT_EQ(code_of(R"({"x":-Infinity})"), ErrorCode::BadNumber);
  EXPECT_EQ(code_of(R"({"x":"NaN is fine inside a string"})"), ErrorCode::Internal);
  EXPECT_EQ(code_of("{\"x\":\"\xc3\x28\"}"), ErrorCode::BadJson);  // invalid UTF-8
}

TEST(Wire, FieldReadersCheckTypeAndRange) {
  const auto m = parse_line(R"({"s":"abc","n":0.5,"i":7,"b":true,"v":[1,2,3],"l":["a","b"]})");
  EXPECT_EQ(require_string(m, "s"), "abc");
  EXPECT_DOUBLE_EQ(require_number(m, "n", 0, 1), 0.5);
  EXPECT_EQ(require_integer(m, "i", 0, 10), 7);
  EXPECT_TRUE(optional_bool(m, "b", false));
  EXPECT_EQ(optional_vector(m, "v", 3, 0, 5)->size(), 3u);
  EXPECT_EQ(optional_string_list(m, "l", 4)->size(), 2u);
  auto code = [&](auto f) {
    try {
      f();
    } catch (const ProtocolError& e) {
      return e.code;
    }
    return ErrorCode::Internal;
  };
  EXPECT_EQ(code([&] { require_string(m, "missing"); }), ErrorCode::MissingField);
  EXPECT_EQ(code([&] { require_string(m, "n"); }), ErrorCode::BadType);
  EXPECT_EQ(code([&] { require_number(m, "n", 1, 2); }), ErrorCode::BadValue);
  EXPECT_EQ(code([&] { require_integer(m, "n", 0, 1); }), ErrorCode::BadType);
  EXPECT_EQ(code([&] { optional_vector(m, "v", 2, 0, 5); }), ErrorCode::BadType);
  EXPECT_EQ(code([&] { optional_vector(m, "v", 3, 0, 2); }), ErrorCode::BadValue);
  EXPECT_EQ(code([&] { optional_string_list(m, "l", 1); }), ErrorCode::BadValue);
  EXPECT_EQ(code([&] { require_string(m, "s", 2); }), ErrorCode::BadValue);
}

TEST(Wire, SafeNamesStayInsideTheirFolder) {
  EXPECT_TRUE(is_safe_name("before_deorbit-2"));
  for (const char* bad : {"", "..", "../x", "a/b", "a b", "x.scn", "\xc3\xa9"}) EXPECT_FALSE(is_safe_name(bad)) << bad;
  EXPECT_FALSE(is_safe_name(std::string(65, 'a')));
}

TEST(Wire, Base64MatchesRfc4648) {
  auto enc = [](std::string s) {
    return base64_encode({reinterpret_cast<const std::uint8_t*>(s.data()), s.size()});
  };
  EXPECT_EQ(enc(""), "");
  EXPECT_EQ(enc("f"), "Zg==");
  EXPECT_EQ(enc("fo"), "Zm8=");
  EXPECT_EQ(enc("foo"), "Zm9v");
  EXPECT_EQ(enc("foobar"), "Zm9vYmFy");
}

TEST(Wire, LinesOutAreOneLineAndSurviveBadUtf8) {
  nlohmann::json j = {{"type", "error"}, {"message", std::string("bad \xff byte")}};
  const std::string line = to_line(j);
  EXPECT_EQ(line.back(), '\n');
  EXPECT_EQ(line.find('\n'), line.size() - 1);
}

}  // namespace
}  // namespace drm1::protocol
