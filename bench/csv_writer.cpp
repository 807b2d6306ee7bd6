#include "csv_writer.h"

#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace pf::bench {
namespace {

std::string quoted(const std::string& s) {
    if (s.find_first_of(",\"\n") == std::string::npos) return s;
    std::string out = "\"";
    for (char c : s) {
        if (c == '"') out += '"';
        out += c;
    }
    return out + "\"";
}

}  // namespace

CsvWriter::CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& header)
    : m_out(path), m_columns(header.size()) {
    if (!m_out) throw std::runtime_error("CsvWriter: cannot create " + path.string());
    row(header);
}

void CsvWriter::row(const std::vector<std::string>& cells) {
    if (cells.size() != m_columns)
        throw std::logic_error("CsvWriter::row(): " + std::to_string(cells.size()) + " cells for " +
                               std::to_string(m_columns) + " columns");
    for (size_t i = 0; i < cells.size(); ++i) m_out << (i ? "," : "") << quoted(cells[i]);
    m_out << "\n";
    m_out.flush();
}

std::string cell(double v) {
    if (std::isnan(v)) return "nan";
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.6g", v);
    return buf;
}
std::string cell(uint64_t v) { return std::to_string(v); }
std::string cell(int v) { return std::to_string(v); }

}  // namespace pf::bench
