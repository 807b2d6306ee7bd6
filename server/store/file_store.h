// The files beside the database in the data directory:
//   scenes/<sha256>.glb|.gltf    uploaded scenes, by content hash
//   scenes/.unpack-<random>/     a .gltf upload's files while the loader checks them
//                                (removed after; leftovers of a killed server at start)
//   jobs/<job id>/preview.png    latest preview from the worker
//   jobs/<job id>/checkpoint.bin the latest accumulation checkpoint
//   jobs/<job id>/result.exr|png the result
// Every write goes to a temporary file in the same folder, is flushed, and is renamed
// into place, so a reader (or a restarted server) never sees half a file. Paths are
// built only from ids that passed the validators in ids.h, never from raw request text.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

namespace pf::server {

class FileStore {
public:
    explicit FileStore(std::filesystem::path root);

    const std::filesystem::path& root() const { return m_root; }
    std::filesystem::path sceneFile(const std::string& sceneId, const std::string& format) const;
    // name is one of the fixed file names above (kPreview, kCheckpoint, ...).
    std::filesystem::path jobFile(const std::string& jobId, std::string_view name) const;

    void writeAtomic(const std::filesystem::path& path, std::string_view bytes) const;
    std::optional<std::string> read(const std::filesystem::path& path) const;
    void removeJob(const std::string& jobId) const;
    // A new empty private folder for unpacking one upload; the caller removes it.
    std::filesystem::path newUnpackDir() const;

    static constexpr std::string_view kPreview = "preview.png";
    static constexpr std::string_view kCheckpoint = "checkpoint.bin";
    static constexpr std::string_view kResultExr = "result.exr";
    static constexpr std::string_view kResultPng = "result.png";

private:
    std::filesystem::path m_root;
};

}  // namespace pf::server
