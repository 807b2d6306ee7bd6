// Builds zip archives byte by byte for the upload tests, including the hostile ones a
// zip library refuses to write: any entry name ("../x", "C:/x", duplicates), a symlink
// entry, and declared sizes that lie. Entries are stored deflated (zlib, raw deflate)
// unless told otherwise.
#pragma once

#include <zlib.h>

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace pf::test {

struct ZipEntry {
    std::string name, bytes;
    bool deflate = true;
    bool symlink = false;                     // Unix mode 0120777: bytes is the link target
    std::optional<uint32_t> declaredSize;     // a lie about the uncompressed size
};

inline std::string deflateRaw(const std::string& in) {
    z_stream z{};
    if (deflateInit2(&z, 9, Z_DEFLATED, -15, 9, Z_DEFAULT_STRATEGY) != Z_OK) throw std::runtime_error("deflateInit2");
    std::string out(deflateBound(&z, uLong(in.size())), '\0');
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(in.data()));
    z.avail_in = uInt(in.size());
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = uInt(out.size());
    if (deflate(&z, Z_FINISH) != Z_STREAM_END) throw std::runtime_error("deflate");
    out.resize(z.total_out);
    deflateEnd(&z);
    return out;
}

inline std::string buildZip(const std::vector<ZipEntry>& entries) {
    auto u16 = [](std::string& s, uint32_t v) { s += char(v & 0xff), s += char((v >> 8) & 0xff); };
    auto u32 = [&](std::string& s, uint32_t v) { u16(s, v & 0xffff), u16(s, v >> 16); };
    std::string out, central;
    for (const auto& e : entries) {
        const std::string data = e.deflate ? deflateRaw(e.bytes) : e.bytes;
        const uint32_t crc = uint32_t(crc32(0, reinterpret_cast<const Bytef*>(e.bytes.data()), uInt(e.bytes.size())));
        const uint32_t size = e.declaredSize.value_or(uint32_t(e.bytes.size()));
        const uint32_t offset = uint32_t(out.size());
        const uint32_t method = e.deflate ? 8 : 0;
        out += std::string("PK\x03\x04", 4);
        u16(out, 20), u16(out, 0), u16(out, method), u16(out, 0), u16(out, 0x21);
        u32(out, crc), u32(out, uint32_t(data.size())), u32(out, size);
        u16(out, uint32_t(e.name.size())), u16(out, 0);
        out += e.name + data;
        central += std::string("PK\x01\x02", 4);
        u16(central, (3 << 8) | 20);  // made by Unix: the external attributes carry a mode
        u16(central, 20), u16(central, 0), u16(central, method), u16(central, 0), u16(central, 0x21);
        u32(central, crc), u32(central, uint32_t(data.size())), u32(central, size);
        u16(central, uint32_t(e.name.size())), u16(central, 0), u16(central, 0), u16(central, 0), u16(central, 0);
        u32(central, uint32_t(e.symlink ? 0120777 : 0100644) << 16);
        u32(central, offset);
        central += e.name;
    }
    const uint32_t centralOffset = uint32_t(out.size());
    out += central;
    out += std::string("PK\x05\x06", 4);
    u16(out, 0), u16(out, 0), u16(out, uint32_t(entries.size())), u16(out, uint32_t(entries.size()));
    u32(out, uint32_t(central.size())), u32(out, centralOffset), u16(out, 0);
    return out;
}

}  // namespace pf::test
