// A scene uploaded as several files (multipart parts or zip entries): each file's path
// relative to the scene folder and its bytes, with the rules every path must pass
// before anything is written. Refused with 422 (ApiError) naming the path: empty names,
// absolute paths, drive letters ("C:"), backslashes, "." or ".." segments, control
// characters, and a name given twice. Limits on how many files and how many bytes are
// 413. The files are held in memory (the request body already is) and written only to
// a private folder inside the data directory for the loader.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace pf::server {

struct UploadFile {
    std::string path;  // "textures/wood.png", checked by checkUploadPath
    std::string bytes;
};

struct UnpackLimits {
    size_t maxTotalBytes = 256u << 20;  // sum of every file's (uncompressed) size
    int maxEntries = 1000;
    int maxCompressionRatio = 200;      // zip entries only
};

// The path as it will be stored, or ApiError 422 "invalid_path" naming it.
std::string checkUploadPath(const std::string& name);

// Adds a file, checking its path, duplicates, the entry count and the total (413).
void addUploadFile(std::vector<UploadFile>& files, const std::string& name, std::string bytes,
                   const UnpackLimits& limits);

// Removes one folder that holds every file ("scene/a.gltf", "scene/a.bin" → "a.gltf",
// "a.bin"), as zips made by "compress this folder" have.
void stripCommonTopFolder(std::vector<UploadFile>& files);

// The sha256 of the sorted "path sha256" lines: equal for the same files in any order.
std::string canonicalUploadHash(const std::vector<UploadFile>& files);

}  // namespace pf::server
