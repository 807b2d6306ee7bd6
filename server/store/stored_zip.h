// A zip archive written as a stream, entries stored (not compressed: the results are
// EXR, already compressed). Each entry is written whole — local header with its
// CRC-32 (zlib) and sizes, then the bytes — so only one entry is ever in memory, and
// finish() writes the central directory. Limits of the classic format, no zip64:
// at most 65535 entries and 4 GiB in all (fits() says whether a set of sizes does).
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace pf::server {

class StoredZip {
public:
    // out receives the archive's bytes in order; it returns false to abort.
    using Sink = std::function<bool(std::string_view)>;
    explicit StoredZip(Sink out, int64_t unixSeconds);

    bool add(const std::string& name, std::string_view bytes);
    bool finish();
    uint64_t bytesWritten() const { return m_offset; }

    static bool fits(size_t entries, uint64_t totalBytes, size_t totalNameBytes);

private:
    struct Entry {
        std::string name;
        uint32_t crc = 0, size = 0, offset = 0;
    };
    bool emit(std::string_view bytes);

    Sink m_out;
    uint16_t m_dosTime = 0, m_dosDate = 0;
    uint64_t m_offset = 0;
    std::vector<Entry> m_entries;
};

}  // namespace pf::server
