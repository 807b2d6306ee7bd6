// The tile wire format (api/openapi.yaml: TileSet), shared by the worker (it sends one
// after a pass), the server (checks it strictly, stores the tiles, serves them back in
// the same format) and tests. Little-endian throughout:
//
//   header, 32 bytes:  "PFT1"  u32 width  u32 height  u32 tileSize  u32 pass  u32 count
//                      u32 version (0 in an upload; the server's tile version in a reply;
//                                   an interactive job's frame number in a frame reply)
//                      u32 view (the camera version an interactive job's frame was
//                                rendered at, so a client never mixes two views; 0 in
//                                every other tile set)
//   count records:     u32 tx  u32 ty  u32 w  u32 h       (tile column and row, size)
//                      f16 rgb[w * h * 3]                 (linear radiance, row-major,
//                                                          top row first)
//                      zero bytes to a multiple of 4
//
// Tile (tx, ty) covers pixels [tx*T, tx*T + w) × [ty*T, ty*T + h), where w and h are T
// except in the last column and row. Header-only; part of api/, so the server needs no engine code.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "api/error_code.h"

namespace pf::api {

constexpr size_t kTileHeaderBytes = 32;
constexpr size_t kTileRecordHeaderBytes = 16;
constexpr uint32_t kMinTileSize = 8, kMaxTileSize = 512;

struct TileSetHeader {
    uint32_t width = 0, height = 0, tileSize = 0, pass = 0, count = 0, version = 0;
    uint32_t view = 0;
};

struct TileRecord {
    uint32_t tx = 0, ty = 0, w = 0, h = 0;
    std::string_view data;  // w*h*3 half floats plus padding (tileDataBytes)
};

inline uint32_t tilesAcross(uint32_t pixels, uint32_t tileSize) { return (pixels + tileSize - 1) / tileSize; }
inline size_t tileDataBytes(uint32_t w, uint32_t h) { return (size_t(w) * h * 6 + 3) & ~size_t(3); }
inline size_t tileRecordBytes(uint32_t w, uint32_t h) { return kTileRecordHeaderBytes + tileDataBytes(w, h); }
// The largest valid tile set of an image: every tile once.
inline size_t fullTileSetBytes(uint32_t width, uint32_t height, uint32_t tileSize) {
    const size_t tiles = size_t(tilesAcross(width, tileSize)) * tilesAcross(height, tileSize);
    return kTileHeaderBytes + tiles * kTileRecordHeaderBytes +
           ((size_t(width) * height * 6 + 3 * tiles + 3) & ~size_t(3));
}

inline void putU32(std::string& out, uint32_t v) {
    const char b[4] = {char(v & 0xff), char((v >> 8) & 0xff), char((v >> 16) & 0xff), char(v >> 24)};
    out.append(b, 4);
}

inline uint32_t getU32(std::string_view bytes, size_t at) {
    const auto* p = reinterpret_cast<const unsigned char*>(bytes.data() + at);
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

inline std::string encodeTileHeader(const TileSetHeader& h) {
    std::string out = "PFT1";
    for (uint32_t v : {h.width, h.height, h.tileSize, h.pass, h.count, h.version, h.view}) putU32(out, v);
    return out;
}

inline std::string encodeTileRecordHeader(uint32_t tx, uint32_t ty, uint32_t w, uint32_t h) {
    std::string out;
    for (uint32_t v : {tx, ty, w, h}) putU32(out, v);
    return out;
}

// IEEE 754 binary16 → float (exact).
inline float halfToFloat(uint16_t h) {
    const uint32_t sign = uint32_t(h >> 15) << 31, exponent = (h >> 10) & 0x1f, mantissa = h & 0x3ff;
    float magnitude;
    if (exponent == 0) magnitude = std::ldexp(float(mantissa), -24);
    else if (exponent == 31) magnitude = mantissa ? NAN : INFINITY;
    else magnitude = std::ldexp(float(mantissa | 0x400), int(exponent) - 25);
    uint32_t bits;
    std::memcpy(&bits, &magnitude, 4);
    bits |= sign;
    std::memcpy(&magnitude, &bits, 4);
    return magnitude;
}

// float → binary16, round to nearest even, what packHalf2x16 does on the GPU; values
// beyond the half range saturate to ±65504 and NaN becomes 0, as tile_pack.comp does.
inline uint16_t floatToHalf(float f) {
    if (std::isnan(f)) return 0;
    f = std::fmax(-65504.0f, std::fmin(65504.0f, f));
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    const uint32_t sign = (bits >> 16) & 0x8000;
    const float a = std::fabs(f);
    if (a < 6.103515625e-05f) {  // subnormal half: a multiple of 2^-24, rounded to even
        const float q = std::nearbyint(a * 16777216.0f);  // default rounding: to nearest even
        return uint16_t(sign | uint32_t(q));
    }
    uint32_t u;
    std::memcpy(&u, &a, 4);
    const uint32_t exponent = (u >> 23) - 127 + 15, mantissa = u & 0x7fffff;
    uint32_t h = (exponent << 10) | (mantissa >> 13);
    const uint32_t rest = mantissa & 0x1fff;
    if (rest > 0x1000 || (rest == 0x1000 && (h & 1))) ++h;  // carries into the exponent correctly
    return uint16_t(sign | h);
}

// Why a tile set was refused: HTTP status (400 malformed or lying, 413 larger than the
// image allows), error code and message. status 0: accepted.
struct TileCheck {
    int status = 0;
    ErrorCode code = ErrorCode::kInvalidTiles;
    std::string message;
    explicit operator bool() const { return status == 0; }
};

// Checks bytes strictly against a width × height image with at most maxPass passes:
// magic, flags, tile size, count, every record inside the image with its exact size,
// no tile twice, padding zero, every half finite, nothing after the last record.
// frame: an interactive job's frame, whose view may be any camera version.
inline TileCheck checkTileSet(std::string_view bytes, uint32_t width, uint32_t height, uint32_t maxPass,
                              TileSetHeader* header, std::vector<TileRecord>* records, bool frame = false) {
    auto bad = [](std::string message) { return TileCheck{400, ErrorCode::kInvalidTiles, std::move(message)}; };
    if (bytes.size() < kTileHeaderBytes || bytes.substr(0, 4) != "PFT1")
        return bad("not a photonfarm tile set (magic PFT1)");
    TileSetHeader h;
    h.width = getU32(bytes, 4);
    h.height = getU32(bytes, 8);
    h.tileSize = getU32(bytes, 12);
    h.pass = getU32(bytes, 16);
    h.count = getU32(bytes, 20);
    h.version = getU32(bytes, 24);
    h.view = getU32(bytes, 28);
    if (h.view != 0 && !frame) return bad("view must be 0 outside an interactive job's frame");
    if (h.version != 0) return bad("version must be 0 in an upload (the server assigns it)");
    if (h.width != width || h.height != height)
        return bad("the tile set is " + std::to_string(h.width) + "x" + std::to_string(h.height) + ", the job is " +
                   std::to_string(width) + "x" + std::to_string(height));
    if (h.tileSize < kMinTileSize || h.tileSize > kMaxTileSize)
        return bad("tileSize must be " + std::to_string(kMinTileSize) + ".." + std::to_string(kMaxTileSize));
    if (h.pass > maxPass)
        return bad("pass " + std::to_string(h.pass) + " is beyond the job's " + std::to_string(maxPass));
    const uint32_t across = tilesAcross(width, h.tileSize), down = tilesAcross(height, h.tileSize);
    if (h.count == 0) return bad("count must be at least 1");
    if (uint64_t(h.count) > uint64_t(across) * down)
        return {413, ErrorCode::kTooManyTiles, "count " + std::to_string(h.count) + " exceeds the image's " +
                                           std::to_string(uint64_t(across) * down) + " tiles"};
    if (bytes.size() > fullTileSetBytes(width, height, h.tileSize))
        return {413, ErrorCode::kTooLarge, "the body is larger than every tile of the image"};
    std::set<std::pair<uint32_t, uint32_t>> seen;
    std::vector<TileRecord> out;
    size_t at = kTileHeaderBytes;
    for (uint32_t i = 0; i < h.count; ++i) {
        const std::string where = "tile record " + std::to_string(i);
        if (bytes.size() - at < kTileRecordHeaderBytes) return bad(where + " is cut short");
        TileRecord r{getU32(bytes, at), getU32(bytes, at + 4), getU32(bytes, at + 8), getU32(bytes, at + 12), {}};
        if (r.tx >= across || r.ty >= down) return bad(where + " lies outside the image");
        const uint32_t w = std::min(h.tileSize, width - r.tx * h.tileSize);
        const uint32_t hh = std::min(h.tileSize, height - r.ty * h.tileSize);
        if (r.w != w || r.h != hh)
            return bad(where + " declares " + std::to_string(r.w) + "x" + std::to_string(r.h) + ", tile (" +
                       std::to_string(r.tx) + ", " + std::to_string(r.ty) + ") is " + std::to_string(w) + "x" +
                       std::to_string(hh));
        if (!seen.insert({r.tx, r.ty}).second) return bad(where + " repeats a tile");
        at += kTileRecordHeaderBytes;
        const size_t n = tileDataBytes(r.w, r.h);
        if (bytes.size() - at < n) return bad(where + " is cut short");
        r.data = bytes.substr(at, n);
        const size_t halfs = size_t(r.w) * r.h * 3;
        for (size_t k = 0; k < halfs; ++k) {
            const auto* p = reinterpret_cast<const unsigned char*>(r.data.data() + 2 * k);
            if (((p[1] >> 2) & 0x1f) == 0x1f) return bad(where + " holds a value that is not finite");
        }
        for (size_t k = halfs * 2; k < n; ++k)
            if (r.data[k] != 0) return bad(where + ": padding must be zero");
        at += n;
        out.push_back(r);
    }
    if (at != bytes.size()) return bad(std::to_string(bytes.size() - at) + " bytes after the last tile record");
    if (header) *header = h;
    if (records) *records = std::move(out);
    return {};
}

}  // namespace pf::api
