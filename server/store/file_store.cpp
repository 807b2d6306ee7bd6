#include "store/file_store.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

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
    std::error_code ec;
    if (!std::filesystem::create_directory(dir, ec))
        throw StoreError("FileStore::newUnpackDir(): cannot make " + dir.string() + ": " +
                             (ec ? ec.message() : std::string("it exists")),
                         0, ec.value());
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

namespace {

// A failed step of writeAtomic: the temporary file is removed (the target is untouched)
// and the error names the file and carries errno, so a full or read-only disk is told
// apart from a bug (StoreError::unwritable).
[[noreturn]] void writeFailed(const std::string& step, const std::filesystem::path& path,
                              const std::filesystem::path& tmp, int error) {
    std::error_code ec;
    if (!tmp.empty()) std::filesystem::remove(tmp, ec);
    throw StoreError("FileStore::writeAtomic(): " + step + " " + path.string() + ": " + std::strerror(error), 0, error);
}

}  // namespace

void FileStore::writeAtomic(const std::filesystem::path& path, std::string_view bytes) const {
    std::error_code ec;
    std::filesystem::create_directories(path.parent_path(), ec);
    if (ec) writeFailed("cannot make the folder of", path, {}, ec.value());
    const std::filesystem::path tmp = path.string() + "." + newId("tmp", 8);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) writeFailed("cannot create a temporary file for", path, {}, errno);
    size_t done = 0;
    while (done < bytes.size()) {
        const ssize_t n = ::write(fd, bytes.data() + done, bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int error = n < 0 ? errno : ENOSPC;  // a write of nothing: no room
            ::close(fd);
            writeFailed("cannot write", path, tmp, error);
        }
        done += size_t(n);
    }
    // A failed fsync or close means the bytes may not be on disk (delayed allocation
    // on a full disk reports here): the file must not replace the last good one.
    if (::fsync(fd) != 0) {
        const int error = errno;
        ::close(fd);
        writeFailed("cannot flush", path, tmp, error);
    }
    if (::close(fd) != 0) writeFailed("cannot close", path, tmp, errno);
    if (::rename(tmp.c_str(), path.c_str()) != 0) writeFailed("cannot rename into place", path, tmp, errno);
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
