// A CSV file written row by row (RFC 4180 quoting), flushed after every row so that
// a run stopped half way still leaves what it measured.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace pf::bench {

class CsvWriter {
public:
    // Raises std::runtime_error when the file cannot be created.
    CsvWriter(const std::filesystem::path& path, const std::vector<std::string>& header);
    void row(const std::vector<std::string>& cells);

private:
    std::ofstream m_out;
    size_t m_columns;
};

// Numbers as CSV cells: %.6g, "nan" for NaN (pandas and numpy read both).
std::string cell(double v);
std::string cell(uint64_t v);
std::string cell(int v);

}  // namespace pf::bench
