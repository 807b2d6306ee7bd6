// SHA-256 (FIPS 180-4), for content-addressing scene files: the loader stamps each
// Scene with the hash of its main file, and the server stores uploads under it.
// Small and dependency-free on purpose; not constant-time, not for secrets.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <string_view>

namespace pf {

class Sha256 {
public:
    Sha256();
    void update(std::span<const uint8_t> bytes);
    void update(std::string_view text);
    // Pads and returns the digest; the object is reset afterwards and can be reused.
    std::array<uint8_t, 32> finish();
    // finish() as 64 lowercase hex digits.
    std::string finishHex();

private:
    void compressBlock(const uint8_t* block);
    void reset();

    std::array<uint32_t, 8> m_state;
    std::array<uint8_t, 64> m_block;
    size_t m_blockFill = 0;
    uint64_t m_totalBytes = 0;
};

// Hex SHA-256 of a whole byte string.
std::string sha256Hex(std::span<const uint8_t> bytes);

}  // namespace pf
