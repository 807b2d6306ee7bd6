#include "store/stored_zip.h"

#include <zlib.h>

#include <ctime>

namespace pf::server {
namespace {

void put16(std::string& s, uint32_t v) {
    s += char(v & 0xff);
    s += char((v >> 8) & 0xff);
}
void put32(std::string& s, uint32_t v) {
    put16(s, v & 0xffff);
    put16(s, v >> 16);
}

}  // namespace

StoredZip::StoredZip(Sink out, int64_t unixSeconds) : m_out(std::move(out)) {
    const std::time_t t = std::time_t(unixSeconds);
    std::tm tm{};
    gmtime_r(&t, &tm);
    const int year = tm.tm_year + 1900 < 1980 ? 1980 : tm.tm_year + 1900;
    m_dosTime = uint16_t((tm.tm_hour << 11) | (tm.tm_min << 5) | (tm.tm_sec / 2));
    m_dosDate = uint16_t(((year - 1980) << 9) | ((tm.tm_mon + 1) << 5) | tm.tm_mday);
}

bool StoredZip::fits(size_t entries, uint64_t totalBytes, size_t totalNameBytes) {
    const uint64_t overhead = uint64_t(entries) * (30 + 46) + 2 * totalNameBytes + 22;
    return entries <= 0xffff && totalBytes + overhead < 0xffffffffull;
}

bool StoredZip::emit(std::string_view bytes) {
    m_offset += bytes.size();
    return m_out(bytes);
}

bool StoredZip::add(const std::string& name, std::string_view bytes) {
    Entry e;
    e.name = name;
    e.crc = uint32_t(crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(bytes.data()), uInt(bytes.size())));
    e.size = uint32_t(bytes.size());
    e.offset = uint32_t(m_offset);
    std::string h;
    put32(h, 0x04034b50);  // local file header
    put16(h, 20);          // version needed: 2.0
    put16(h, 0);           // flags
    put16(h, 0);           // method: stored
    put16(h, m_dosTime);
    put16(h, m_dosDate);
    put32(h, e.crc);
    put32(h, e.size);  // compressed size = size
    put32(h, e.size);
    put16(h, uint32_t(name.size()));
    put16(h, 0);  // no extra field
    h += name;
    m_entries.push_back(e);
    return emit(h) && emit(bytes);
}

bool StoredZip::finish() {
    const uint32_t start = uint32_t(m_offset);
    std::string cd;
    for (const Entry& e : m_entries) {
        put32(cd, 0x02014b50);  // central directory header
        put16(cd, 20);          // made by: 2.0, MS-DOS attributes
        put16(cd, 20);
        put16(cd, 0);
        put16(cd, 0);
        put16(cd, m_dosTime);
        put16(cd, m_dosDate);
        put32(cd, e.crc);
        put32(cd, e.size);
        put32(cd, e.size);
        put16(cd, uint32_t(e.name.size()));
        put16(cd, 0);  // extra
        put16(cd, 0);  // comment
        put16(cd, 0);  // disk
        put16(cd, 0);  // internal attributes
        put32(cd, 0);  // external attributes
        put32(cd, e.offset);
        cd += e.name;
    }
    const uint32_t dirSize = uint32_t(cd.size());
    put32(cd, 0x06054b50);  // end of central directory
    put16(cd, 0);           // this disk
    put16(cd, 0);           // the directory's disk
    put16(cd, uint32_t(m_entries.size()));
    put16(cd, uint32_t(m_entries.size()));
    put32(cd, dirSize);
    put32(cd, start);
    put16(cd, 0);  // no comment
    return emit(cd);
}

}  // namespace pf::server
