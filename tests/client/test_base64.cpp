// Base64 decoding: RFC 4648's test vectors, whitespace, padding and refusals.
#include <gtest/gtest.h>

#include "protocol/base64.hpp"

using drm1::protocol::base64_decode;

TEST(Base64, DecodesTheRfcVectors) {
  EXPECT_EQ(base64_decode(""), "");
  EXPECT_EQ(base64_decode("Zg=="), "f");
  EXPECT_EQ(base64_decode("Zm8="), "fo");
  EXPECT_EQ(base64_decode("Zm9v"), "foo");
  EXPECT_EQ(base64_decode("Zm9vYg=="), "foob");
  EXPECT_EQ(base64_decode("Zm9vYmE="), "fooba");
  EXPECT_EQ(base64_decode("Zm9vYmFy"), "foobar");
}

TEST(Base64, DecodesBinaryAndThePngSignature) {
  const auto png = base64_decode("iVBORw0KGgo=");
  ASSERT_TRUE(png);
  EXPECT_EQ(*png, std::string("\x89PNG\r\n\x1a\n", 8));
  const auto all = base64_decode("AP8Q7w==");
  ASSERT_TRUE(all);
  EXPECT_EQ(*all, std::string("\x00\xff\x10\xef", 4));
  EXPECT_EQ(base64_decode("+/+/"), std::string("\xfb\xff\xbf", 3));
}

TEST(Base64, SkipsWhitespaceAndAcceptsMissingPadding) {
  EXPECT_EQ(base64_decode("Zm9v\r\nYmFy\n"), "foobar");
  EXPECT_EQ(base64_decode(" Zm 9v "), "foo");
  EXPECT_EQ(base64_decode("Zm8"), "fo");
  EXPECT_EQ(base64_decode("Zg"), "f");
}

TEST(Base64, RefusesWhatIsNotBase64) {
  for (const char* bad : {"Zm9v!", "Z", "Zm9vY", "=Zm9", "Zg=", "Zg===", "Zg==Zg==", "Zm9v-_", "Zm\x80v"})
    EXPECT_FALSE(base64_decode(bad)) << bad;
}
