// The tile passes (tile_pack, tile_change, tile_compact) against a CPU reference on a
// 150×70 image with 32-pixel tiles (partial last column and row): the packed halfs,
// each tile's change measure, which tiles are chosen, and the compacted wire records
// (checked by the server's own checkTileSet).
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <set>

#include "common/error.h"
#include "gl/buffer.h"
#include "render/tile_packer.h"
#include "api/tile_set.h"
#include "support/gpu_context.h"

namespace pf {
namespace {

constexpr uint32_t kWidth = 150, kHeight = 70, kTile = 32;

std::vector<float> pattern() {
    std::vector<float> rgb(size_t(kWidth) * kHeight * 3);
    for (size_t i = 0; i < rgb.size(); ++i) rgb[i] = 0.05f + 3.0f * float((i * 2654435761u) % 1000) / 1000.0f;
    rgb[7] = NAN;        // becomes 0
    rgb[8] = 1.0e6f;     // saturates to 65504
    rgb[9] = 3.0e-6f;    // a subnormal half
    rgb[10] = 0.0f;
    return rgb;
}

// What tile_pack.comp writes for tile (tx, ty): its halfs, row-major RGB.
std::vector<uint16_t> cpuTile(const std::vector<float>& rgb, const TileRect& r) {
    std::vector<uint16_t> out;
    for (uint32_t y = 0; y < r.h; ++y)
        for (uint32_t x = 0; x < r.w; ++x)
            for (int c = 0; c < 3; ++c)
                out.push_back(api::floatToHalf(rgb[3 * ((size_t(r.ty) * kTile + y) * kWidth + r.tx * kTile + x) + c]));
    return out;
}

// tile_change.comp's measure on halfs.
double cpuChange(const std::vector<uint16_t>& cur, const std::vector<uint16_t>& ref) {
    double sum = 0;
    const size_t pixels = cur.size() / 3;
    for (size_t p = 0; p < pixels; ++p) {
        double difference = 0, scale = 0;
        for (int c = 0; c < 3; ++c) {
            const double a = api::halfToFloat(cur[3 * p + c]), b = api::halfToFloat(ref[3 * p + c]);
            difference += std::fabs(a - b);
            scale += std::max(std::fabs(a), std::fabs(b));
        }
        sum += difference / (scale + 1.0 / 256.0);
    }
    return sum / double(pixels);
}

struct Parsed {
    api::TileSetHeader header;
    std::vector<api::TileRecord> records;
    std::string bytes;  // owns what records view
};

Parsed parse(const TilePacker& packer, const std::string& records, uint32_t count) {
    Parsed p;
    p.bytes = api::encodeTileHeader({kWidth, kHeight, packer.tileSize(), 3, count, 0}) + records;
    const api::TileCheck check = api::checkTileSet(p.bytes, kWidth, kHeight, 10, &p.header, &p.records);
    EXPECT_TRUE(check) << check.message;
    return p;
}

std::vector<uint16_t> halfsOf(const api::TileRecord& r) {
    std::vector<uint16_t> out(size_t(r.w) * r.h * 3);
    std::memcpy(out.data(), r.data.data(), out.size() * 2);
    return out;
}

TEST(TilePacker, PackMeasureChooseAndCompactMatchTheCpuReference) {
    test::gpuContext();
    TilePacker packer(kWidth, kHeight, kTile);
    ASSERT_EQ(packer.tilesX(), 5u);
    ASSERT_EQ(packer.tileCount(), 15u);
    EXPECT_EQ(packer.rect(14).w, 150u - 4 * 32);
    EXPECT_EQ(packer.rect(14).h, 70u - 2 * 32);

    std::vector<float> image = pattern();
    gl::Buffer resolved(image.size() * sizeof(float), image.data());

    // First measure: against the zero reference.
    std::vector<float> change = packer.measure(resolved);
    ASSERT_EQ(change.size(), 15u);
    const std::vector<uint16_t> zeros(size_t(kTile) * kTile * 3, 0);
    for (uint32_t t = 0; t < 15; ++t) {
        const auto cpu = cpuTile(image, packer.rect(t));
        const double want = cpuChange(cpu, std::vector<uint16_t>(zeros.begin(), zeros.begin() + long(cpu.size())));
        EXPECT_NEAR(change[t], want, 1e-4 * want + 1e-6) << "tile " << t;
    }

    // Everything, compacted: the records are valid wire format and hold the CPU halfs.
    std::vector<uint32_t> all(15);
    for (uint32_t t = 0; t < 15; ++t) all[t] = t;
    Parsed first = parse(packer, packer.take(all), 15);
    ASSERT_EQ(first.records.size(), 15u);
    size_t exact = 0, total = 0;
    for (uint32_t t = 0; t < 15; ++t) {
        const auto& r = first.records[t];
        EXPECT_EQ(r.tx, packer.rect(t).tx);
        EXPECT_EQ(r.ty, packer.rect(t).ty);
        const auto gpu = halfsOf(r), cpu = cpuTile(image, packer.rect(t));
        ASSERT_EQ(gpu.size(), cpu.size());
        for (size_t k = 0; k < gpu.size(); ++k) {
            ++total;
            exact += gpu[k] == cpu[k];
            EXPECT_LE(std::abs(int(gpu[k]) - int(cpu[k])), 1) << "tile " << t << " half " << k;
        }
    }
    EXPECT_GE(double(exact), 0.99 * double(total)) << "round to nearest even, as packHalf2x16";
    EXPECT_EQ(halfsOf(first.records[0])[7], 0) << "NaN packs as 0";
    EXPECT_EQ(api::halfToFloat(halfsOf(first.records[0])[8]), 65504.0f) << "saturated";
    EXPECT_EQ(halfsOf(first.records[0])[9], api::floatToHalf(3.0e-6f)) << "subnormal";
    EXPECT_EQ(halfsOf(first.records[0])[9], 50) << "3e-6 * 2^24 = 50.3";

    // Nothing changed: every change is exactly zero, nothing chosen even at the end.
    change = packer.measure(resolved);
    for (float c : change) EXPECT_EQ(c, 0.0f);
    EXPECT_TRUE(selectTiles(change, std::vector<uint8_t>(15, 0), 0.01f, true).empty());

    // Tiles 1 and 12 change a lot, tile 6 a little (0.2 %), the rest not at all.
    const std::vector<float> before = image;
    auto scaleTile = [&](uint32_t t, float f) {
        const TileRect r = packer.rect(t);
        for (uint32_t y = 0; y < r.h; ++y)
            for (uint32_t x = 0; x < r.w; ++x)
                for (int c = 0; c < 3; ++c)
                    image[3 * ((size_t(r.ty) * kTile + y) * kWidth + r.tx * kTile + x) + c] *= f;
    };
    scaleTile(1, 1.5f);
    scaleTile(12, 0.5f);
    scaleTile(6, 1.002f);
    resolved.upload(image.data(), image.size() * sizeof(float));
    change = packer.measure(resolved);
    for (uint32_t t = 0; t < 15; ++t) {
        const double want = cpuChange(cpuTile(image, packer.rect(t)), cpuTile(before, packer.rect(t)));
        EXPECT_NEAR(change[t], want, 1e-4 * want + 1e-7) << "tile " << t;
        if (t != 1 && t != 12 && t != 6) {
            EXPECT_EQ(change[t], 0.0f) << "tile " << t;
        }
    }
    EXPECT_GT(change[6], 0.0f);
    EXPECT_LT(change[6], 0.01f);
    const std::vector<uint8_t> none(15, 0);
    EXPECT_EQ(selectTiles(change, none, 0.01f, false), (std::vector<uint32_t>{1, 12}));
    EXPECT_EQ(selectTiles(change, none, 0.01f, true), (std::vector<uint32_t>{1, 6, 12}));
    std::vector<uint8_t> must = none;
    must[9] = 1;  // e.g. an upload that got 429
    EXPECT_EQ(selectTiles(change, must, 0.01f, false), (std::vector<uint32_t>{1, 9, 12}));

    // Taking 1 and 12 makes them the reference: their change drops to zero, tile 6's stays.
    Parsed second = parse(packer, packer.take({12, 1}), 2);
    ASSERT_EQ(second.records.size(), 2u);
    EXPECT_EQ(second.records[0].tx, packer.rect(12).tx);
    EXPECT_EQ(second.records[0].ty, packer.rect(12).ty);
    EXPECT_EQ(halfsOf(second.records[1]).size(), cpuTile(image, packer.rect(1)).size());
    const std::vector<float> after = packer.measure(resolved);
    EXPECT_EQ(after[1], 0.0f);
    EXPECT_EQ(after[12], 0.0f);
    EXPECT_EQ(after[6], change[6]);
}

TEST(TilePacker, RefusesOddOrOutOfRangeTileSizes) {
    test::gpuContext();
    EXPECT_THROW(TilePacker(64, 64, 33), SettingsError);
    EXPECT_THROW(TilePacker(64, 64, 4), SettingsError);
    EXPECT_THROW(TilePacker(64, 64, 1024), SettingsError);
}

}  // namespace
}  // namespace pf
