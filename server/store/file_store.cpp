#include "store/file_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <fstream>
#include <sstream>

#include "store/database.h"
#include "store/ids.h"

namespace pf::server {

FileStore::FileStore(std::filesystem::path root) : m_root(std::move(root)) {
    std::filesystem::create_directories(m_root / "scenes");
    std::filesystem::create_directories(m_root / "jobs");
    std::error_code ec;
    for (const auto& entry : std::filesystem::directory_iterator(m_root / "scenes", ec))
        if (entry.path().filename().string().rfind(".unpack-", 0) == 0) std::filesystem::remove_all(entry.path(), ec);
}

std::filesystem::path FileStore::newUnpackDir() const {
    const std::filesystem::path dir = m_root / "scenes" / (".unpack-" + newId("", 16));
    if (!std::filesystem::create_directory(dir)) throw StoreError("FileStore::newUnpackDir(): " + dir.string() + " exists");
    return dir;
}

std::filesystem::path FileStore::sceneFile(const std::string& sceneId, const std::string& format) const {
    if (!isSceneId(sceneId) || (format != "glb" && format != "gltf"))
        throw StoreError("FileStore::sceneFile(): refused id '" + sceneId.substr(0, 80) + "'");
    return m_root / "scenes" / (sceneId + "." + format);
}

std::filesystem::path FileStore::jobFile(const std::string& jobId, std::string_view name) const {
    if (!isJobId(jobId)) throw StoreError("FileStore::jobFile(): refused id '" + jobId.substr(0, 80) + "'");
    if (name != kPreview && name != kCheckpoint && name != kResultExr && name != kResultPng)
        throw StoreError("FileStore::jobFile(): unknown file " + std::string(name));
    return m_root / "jobs" / jobId / std::string(name);
}

void FileStore::writeAtomic(const std::filesystem::path& path, std::string_view bytes) const {
    std::filesystem::create_directories(path.parent_path());
    const std::filesystem::path tmp = path.string() + "." + newId("tmp", 8);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw StoreError("FileStore::writeAtomic(): cannot create " + tmp.string());
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n <= 0) {
            ::close(fd);
            std::filesystem::remove(tmp);
            throw StoreError("FileStore::writeAtomic(): write failed for " + path.string());
        }
        done += size_t(n);
    }
    ::fsync(fd);
    ::close(fd);
    std::filesystem::rename(tmp, path);
}

std::optional<std::string> FileStore::read(const std::filesystem::path& path) const {
    std::ifstream in(path, std::ios::binary);
    if (!in) return std::nullopt;
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void FileStore::removeJob(const std::string& jobId) const {
    if (!isJobId(jobId)) return;
    std::error_code ec;
    std::filesystem::remove_all(m_root / "jobs" / jobId, ec);
}

}  // namespace pf::server
