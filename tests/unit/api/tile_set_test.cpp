// The tile wire format's half-float conversion (what tile_pack.comp must match) and a
// tile set encoded with its helpers passing checkTileSet. The many ways a body can lie
// are covered against the live server in tests/integration/tiles_test.cpp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "api/tile_set.h"

namespace pf::api {
namespace {

TEST(TileFormat, EveryFiniteHalfSurvivesTheRoundTrip) {
    for (uint32_t h = 0; h < 65536; ++h) {
        if (((h >> 10) & 0x1f) == 0x1f) continue;  // inf, NaN
        const float f = halfToFloat(uint16_t(h));
        EXPECT_EQ(floatToHalf(f), h == 0x8000 ? 0x8000 : h) << h;
    }
}

TEST(TileFormat, FloatToHalfRoundsToNearestEvenAndSaturates) {
    // Halfway between 1 (0x3c00) and the next half (0x3c01): to even, 0x3c00.
    EXPECT_EQ(floatToHalf(1.0f + 0x1p-11f), 0x3c00);
    // Halfway between 0x3c01 and 0x3c02: to even, 0x3c02.
    EXPECT_EQ(floatToHalf(1.0f + 3 * 0x1p-11f), 0x3c02);
    EXPECT_EQ(floatToHalf(1.0f + 0x1p-11f + 0x1p-20f), 0x3c01);
    EXPECT_EQ(floatToHalf(1e9f), 0x7bff);   // 65504
    EXPECT_EQ(floatToHalf(-1e9f), 0xfbff);  // -65504
    EXPECT_EQ(floatToHalf(INFINITY), 0x7bff);
    EXPECT_EQ(floatToHalf(NAN), 0);
    EXPECT_EQ(floatToHalf(0x1p-24f), 1);     // the smallest subnormal
    EXPECT_EQ(floatToHalf(0x1p-26f), 0);     // below half of it
    EXPECT_EQ(floatToHalf(65519.0f), 0x7bff);
    EXPECT_EQ(halfToFloat(0x3555), 0.333251953125f);
}

TEST(TileFormat, EncodedSetPassesTheCheck) {
    // 20×10 with 16-pixel tiles: (0, 0) is 16×10, (1, 0) is 4×10.
    std::string body = encodeTileHeader({20, 10, 16, 2, 2, 0});
    for (auto [tx, w] : {std::pair<uint32_t, uint32_t>{1, 4}, {0, 16}}) {
        body += encodeTileRecordHeader(tx, 0, w, 10);
        body += std::string(tileDataBytes(w, 10), '\0');
    }
    TileSetHeader header;
    std::vector<TileRecord> records;
    const TileCheck check = checkTileSet(body, 20, 10, 2, &header, &records);
    ASSERT_TRUE(check) << check.message;
    EXPECT_EQ(header.pass, 2u);
    ASSERT_EQ(records.size(), 2u);
    EXPECT_EQ(records[0].tx, 1u);
    EXPECT_EQ(records[0].data.size(), tileDataBytes(4, 10));
    EXPECT_LE(body.size(), fullTileSetBytes(20, 10, 16));
    EXPECT_EQ(checkTileSet(body, 20, 10, 1, nullptr, nullptr).status, 400) << "pass 2 of a 1-pass job";
    EXPECT_EQ(checkTileSet(body, 20, 11, 2, nullptr, nullptr).status, 400) << "another image size";
}

// Random corruptions of a valid set (bytes changed, cut, grown): the check never reads
// outside the body, and whatever it accepts stays inside the image.
TEST(TileFormat, CorruptedSetsAreRefusedOrStayInBounds) {
    std::string valid = encodeTileHeader({33, 25, 16, 1, 3, 0});
    for (auto [tx, ty] : {std::pair<uint32_t, uint32_t>{0, 0}, {2, 1}, {1, 1}}) {
        const uint32_t w = std::min(16u, 33 - tx * 16), h = std::min(16u, 25 - ty * 16);
        valid += encodeTileRecordHeader(tx, ty, w, h) + std::string(tileDataBytes(w, h), '\0');
    }
    ASSERT_TRUE(checkTileSet(valid, 33, 25, 4, nullptr, nullptr));
    std::mt19937 rng(12345);
    int accepted = 0;
    for (int i = 0; i < 20000; ++i) {
        std::string body = valid;
        const int kind = int(rng() % 3);
        if (kind == 0) {
            for (int n = 1 + int(rng() % 4); n > 0; --n) body[rng() % body.size()] = char(rng());
        } else if (kind == 1) {
            body.resize(rng() % body.size());
        } else {
            body += std::string(1 + rng() % 8, char(rng()));
        }
        std::vector<TileRecord> records;
        const TileCheck check = checkTileSet(body, 33, 25, 4, nullptr, &records);
        if (!check) {
            EXPECT_TRUE(check.status == 400 || check.status == 413) << check.status;
            continue;
        }
        ++accepted;
        for (const auto& r : records) {
            EXPECT_GE(r.data.data(), body.data());
            EXPECT_LE(r.data.data() + r.data.size(), body.data() + body.size());
            EXPECT_LE(r.tx * 16 + r.w, 33u);
            EXPECT_LE(r.ty * 16 + r.h, 25u);
        }
    }
    EXPECT_GT(accepted, 0) << "changes to the halfs alone stay valid";
}

}  // namespace
}  // namespace pf::api
