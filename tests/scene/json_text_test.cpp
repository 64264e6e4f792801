// The one JSON string writer of the tools (GLB, --stats, image comparison): escapes, and invalid
// UTF-8 replaced so that the text stays JSON a strict parser accepts.
#include "scene/json_text.h"

#include <gtest/gtest.h>

namespace tessera::scene {
namespace {

TEST(JsonText, EscapesQuotesBackslashesAndControlCharacters) {
    EXPECT_EQ(json_string("plain"), "\"plain\"");
    EXPECT_EQ(json_string("a\"b\\c"), "\"a\\\"b\\\\c\"");
    EXPECT_EQ(json_string(std::string_view("\x01\n\x1f", 3)), "\"\\u0001\\u000a\\u001f\"");
    EXPECT_EQ(json_string(std::string_view("\0", 1)), "\"\\u0000\"");
}

TEST(JsonText, ValidUtf8IsKeptInvalidBecomesReplacementCharacters) {
    EXPECT_EQ(json_string("caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80"),
              "\"caf\xc3\xa9 \xe2\x82\xac \xf0\x9f\x98\x80\"");
    // Latin-1, a lone continuation byte, an overlong encoding, a surrogate, a cut sequence.
    EXPECT_EQ(json_string("caf\xe9"), "\"caf\\ufffd\"");
    EXPECT_EQ(json_string("\x80"), "\"\\ufffd\"");
    EXPECT_EQ(json_string("\xc0\xaf"), "\"\\ufffd\\ufffd\"");
    EXPECT_EQ(json_string("\xed\xa0\x80"), "\"\\ufffd\\ufffd\\ufffd\"");
    EXPECT_EQ(json_string("\xe2\x82"), "\"\\ufffd\\ufffd\"");
}

}  // namespace
}  // namespace tessera::scene
