#include "common/sha256.h"

#include <gtest/gtest.h>

#include <string>

namespace pf {
namespace {

std::string hex(const std::string& text) {
    Sha256 h;
    h.update(text);
    return h.finishHex();
}

TEST(Sha256, MatchesTheFipsTestVectors) {
    EXPECT_EQ(hex(""),
              "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
    EXPECT_EQ(hex("abc"),
              "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    EXPECT_EQ(hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
              "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
}

TEST(Sha256, IsIndependentOfHowTheInputIsSplit) {
    Sha256 h;
    const std::string chunk(1000, 'a');
    for (int i = 0; i < 1000; ++i) h.update(chunk);
    EXPECT_EQ(h.finishHex(),
              "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
    // 55, 56 and 64 bytes straddle the padding's boundaries.
    for (size_t n : {55u, 56u, 63u, 64u, 65u}) {
        const std::string text(n, 'x');
        Sha256 split;
        split.update(text.substr(0, 7));
        split.update(text.substr(7));
        EXPECT_EQ(split.finishHex(), hex(text)) << n;
    }
    const std::vector<uint8_t> bytes = {'a', 'b', 'c'};
    EXPECT_EQ(sha256Hex(bytes), hex("abc"));
}

}  // namespace
}  // namespace pf
