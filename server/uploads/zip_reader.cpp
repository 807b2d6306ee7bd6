#include "uploads/zip_reader.h"

#include <sys/stat.h>
#include <zip.h>

#include <algorithm>
#include <memory>

#include "handlers/api_error.h"

namespace pf::server {
namespace {

[[noreturn]] void invalid(const std::string& message, const std::string& entry = "") {
    throw ApiError(422, ErrorCode::kInvalidZip, message,
                   entry.empty() ? nlohmann::json() : nlohmann::json{{"entry", entry}});
}

bool endsWith(std::string name, std::string_view suffix) {
    std::transform(name.begin(), name.end(), name.begin(), [](unsigned char c) { return std::tolower(c); });
    return name.size() >= suffix.size() && name.compare(name.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// By name, or by the first bytes once inflated (zip, gzip, bzip2, xz, 7z, rar, zstd).
bool looksLikeArchive(const std::string& name, std::string_view head) {
    for (auto suffix : {".zip", ".gz", ".tgz", ".tar", ".bz2", ".xz", ".7z", ".rar", ".zst"})
        if (endsWith(name, suffix)) return true;
    for (std::string_view magic : {std::string_view("PK\x03\x04", 4), std::string_view("\x1f\x8b", 2),
                                   std::string_view("BZh", 3), std::string_view("\xfd" "7zXZ", 5),
                                   std::string_view("7z\xbc\xaf", 4), std::string_view("Rar!", 4),
                                   std::string_view("\x28\xb5\x2f\xfd", 4)})
        if (head.substr(0, magic.size()) == magic) return true;
    return false;
}

uint32_t le(std::string_view s, size_t at, int bytes) {
    uint32_t v = 0;
    for (int i = bytes - 1; i >= 0; --i) v = (v << 8) | uint8_t(s[at + size_t(i)]);
    return v;
}

// libzip refuses an archive naming an entry twice ("File already exists"); this finds the name
// (from the central directory, bounds-checked) so the answer can say which.
std::string duplicateEntryName(std::string_view zip) {
    if (zip.size() < 22) return {};
    const size_t from = zip.size() > 65557 ? zip.size() - 65557 : 0;
    const size_t eocd = zip.rfind(std::string_view("PK\x05\x06", 4));
    if (eocd == std::string_view::npos || eocd < from || eocd + 22 > zip.size()) return {};
    size_t at = le(zip, eocd + 16, 4);
    const uint32_t count = le(zip, eocd + 10, 2);
    std::vector<std::string> names;
    for (uint32_t i = 0; i < count && at + 46 <= zip.size() && zip.substr(at, 4) == "PK\x01\x02"; ++i) {
        const size_t nameLength = le(zip, at + 28, 2), extra = le(zip, at + 30, 2), comment = le(zip, at + 32, 2);
        if (at + 46 + nameLength > zip.size()) break;
        const std::string name(zip.substr(at + 46, nameLength));
        if (std::find(names.begin(), names.end(), name) != names.end()) return name;
        names.push_back(name);
        at += 46 + nameLength + extra + comment;
    }
    return {};
}

struct ZipCloser {
    void operator()(zip_t* z) const { zip_discard(z); }
};
struct FileCloser {
    void operator()(zip_file_t* f) const { zip_fclose(f); }
};

}  // namespace

std::vector<UploadFile> readZip(std::string_view archive, const UnpackLimits& limits) {
    zip_error_t error;
    zip_error_init(&error);
    zip_source_t* source = zip_source_buffer_create(archive.data(), archive.size(), 0, &error);
    if (!source) invalid("cannot read the zip: " + std::string(zip_error_strerror(&error)));
    std::unique_ptr<zip_t, ZipCloser> zip(zip_open_from_source(source, ZIP_RDONLY | ZIP_CHECKCONS, &error));
    if (!zip) {
        zip_source_free(source);
        if (zip_error_code_zip(&error) == ZIP_ER_INCONS || zip_error_code_zip(&error) == ZIP_ER_EXISTS)
            if (const std::string name = duplicateEntryName(archive); !name.empty()) {
                zip_error_fini(&error);
                throw ApiError(422, ErrorCode::kInvalidPath,
                               "upload file name '" + name.substr(0, 200) + "' is given twice",
                               {{"path", name.substr(0, 200)}});
            }
        const std::string why = zip_error_strerror(&error);
        zip_error_fini(&error);
        invalid("not a valid zip archive: " + why);
    }
    zip_error_fini(&error);

    const zip_int64_t entries = zip_get_num_entries(zip.get(), 0);
    if (entries > limits.maxEntries)
        throw ApiError(413, ErrorCode::kTooManyFiles,
                       "the zip holds " + std::to_string(entries) + " entries; at most " +
                           std::to_string(limits.maxEntries) + " are accepted",
                       {{"limit", limits.maxEntries}});
    std::vector<UploadFile> files;
    size_t total = 0;
    for (zip_int64_t i = 0; i < entries; ++i) {
        zip_stat_t st;
        zip_stat_init(&st);
        if (zip_stat_index(zip.get(), zip_uint64_t(i), ZIP_FL_ENC_GUESS, &st) != 0 || !(st.valid & ZIP_STAT_NAME))
            invalid("entry " + std::to_string(i) + " cannot be read");
        const std::string name = st.name;
        if (!name.empty() && name.back() == '/') {
            checkUploadPath(name.substr(0, name.size() - 1));
            continue;  // a folder
        }
        checkUploadPath(name);
        zip_uint8_t opsys = 0;
        zip_uint32_t attributes = 0;
        if (zip_file_get_external_attributes(zip.get(), zip_uint64_t(i), 0, &opsys, &attributes) == 0 &&
            opsys == ZIP_OPSYS_UNIX && ((attributes >> 16) & S_IFMT) == S_IFLNK)
            throw ApiError(422, ErrorCode::kSymlink,
                           "zip entry '" + name + "' is a symbolic link; links are not accepted", {{"entry", name}});
        if ((st.valid & ZIP_STAT_ENCRYPTION_METHOD) && st.encryption_method != ZIP_EM_NONE)
            invalid("zip entry '" + name + "' is encrypted", name);
        if (looksLikeArchive(name, {}))
            throw ApiError(422, ErrorCode::kNestedArchive,
                           "zip entry '" + name + "' is an archive; archives inside are not opened", {{"entry", name}});

        std::unique_ptr<zip_file_t, FileCloser> file(zip_fopen_index(zip.get(), zip_uint64_t(i), 0));
        if (!file) invalid("zip entry '" + name + "' cannot be opened: " + zip_strerror(zip.get()), name);
        // The compressed size bounds the ratio; at least 1 KiB so tiny entries pass.
        const uint64_t compressed = (st.valid & ZIP_STAT_COMP_SIZE) ? st.comp_size : archive.size();
        const uint64_t ratioLimit = std::max<uint64_t>(compressed, 1024) * uint64_t(limits.maxCompressionRatio);
        std::string bytes;
        char buffer[64 * 1024];
        while (true) {
            const zip_int64_t n = zip_fread(file.get(), buffer, sizeof buffer);
            if (n < 0) invalid("zip entry '" + name + "' is corrupt: " + zip_file_strerror(file.get()), name);
            if (n == 0) break;
            bytes.append(buffer, size_t(n));
            total += size_t(n);
            if (total > limits.maxTotalBytes)
                throw ApiError(413, ErrorCode::kTooLarge,
                               "the zip inflates to more than " + std::to_string(limits.maxTotalBytes) +
                                   " bytes (stopped at entry '" + name + "')",
                               {{"entry", name}, {"limit", limits.maxTotalBytes}});
            if (bytes.size() > ratioLimit)
                throw ApiError(413, ErrorCode::kCompressionRatio, "zip entry '" + name + "' inflates to more than " +
                                                             std::to_string(limits.maxCompressionRatio) +
                                                             " times its compressed size",
                               {{"entry", name}, {"limit", limits.maxCompressionRatio}});
        }
        if (looksLikeArchive(name, bytes))
            throw ApiError(422, ErrorCode::kNestedArchive,
                           "zip entry '" + name + "' is an archive; archives inside are not opened", {{"entry", name}});
        addUploadFile(files, name, std::move(bytes), limits);
    }
    if (files.empty()) invalid("the zip holds no files");
    stripCommonTopFolder(files);
    return files;
}

}  // namespace pf::server
