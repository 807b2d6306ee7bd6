#include "uploads/upload_files.h"

#include <algorithm>
#include <span>

#include "common/sha256.h"
#include "handlers/api_error.h"

namespace pf::server {
namespace {

[[noreturn]] void refuse(const std::string& name, const std::string& why) {
    throw ApiError(422, ErrorCode::kInvalidPath, "upload file name '" + name.substr(0, 200) + "' " + why,
                   {{"path", name.substr(0, 200)}});
}

std::string sha256Of(const std::string& bytes) {
    return sha256Hex(std::span<const uint8_t>(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
}

}  // namespace

std::string checkUploadPath(const std::string& name) {
    if (name.empty()) refuse(name, "is empty");
    if (name.size() > 512) refuse(name, "is longer than 512 characters");
    for (unsigned char c : name)
        if (c < 0x20 || c == 0x7f) refuse(name, "contains a control character");
    if (name.find('\\') != std::string::npos) refuse(name, "contains a backslash");
    if (name[0] == '/') refuse(name, "is an absolute path");
    if (name.size() >= 2 && std::isalpha(static_cast<unsigned char>(name[0])) && name[1] == ':')
        refuse(name, "starts with a drive letter");
    size_t start = 0;
    while (start <= name.size()) {
        const size_t end = std::min(name.find('/', start), name.size());
        const std::string segment = name.substr(start, end - start);
        if (segment.empty()) refuse(name, "has an empty path segment");
        if (segment == "." || segment == "..") refuse(name, "has a '" + segment + "' segment");
        start = end + 1;
    }
    return name;
}

void addUploadFile(std::vector<UploadFile>& files, const std::string& name, std::string bytes,
                   const UnpackLimits& limits) {
    const std::string path = checkUploadPath(name);
    for (const auto& f : files)
        if (f.path == path) refuse(name, "is given twice");
    if (int(files.size()) + 1 > limits.maxEntries)
        throw ApiError(413, ErrorCode::kTooManyFiles,
                       "an upload may hold at most " + std::to_string(limits.maxEntries) + " files",
                       {{"limit", limits.maxEntries}});
    size_t total = bytes.size();
    for (const auto& f : files) total += f.bytes.size();
    if (total > limits.maxTotalBytes)
        throw ApiError(413, ErrorCode::kTooLarge,
                       "the upload's files may total at most " + std::to_string(limits.maxTotalBytes) + " bytes",
                       {{"limit", limits.maxTotalBytes}});
    files.push_back({path, std::move(bytes)});
}

void stripCommonTopFolder(std::vector<UploadFile>& files) {
    if (files.empty()) return;
    const size_t slash = files[0].path.find('/');
    if (slash == std::string::npos) return;
    const std::string top = files[0].path.substr(0, slash + 1);
    for (const auto& f : files)
        if (f.path.compare(0, top.size(), top) != 0) return;
    for (auto& f : files) f.path.erase(0, top.size());
}

std::string canonicalUploadHash(const std::vector<UploadFile>& files) {
    std::vector<std::string> lines;
    for (const auto& f : files) lines.push_back(f.path + " " + sha256Of(f.bytes) + "\n");
    std::sort(lines.begin(), lines.end());
    std::string all;
    for (const auto& l : lines) all += l;
    return sha256Of(all);
}

}  // namespace pf::server
