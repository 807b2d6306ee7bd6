// A tmpfs of a few megabytes at a folder, for tests of a full data directory (the
// store tests and the fault run): mounted for the object's life; mounted is false, and
// why says why, where this process may not mount one (not root, or a sandbox without
// CAP_SYS_ADMIN), and the caller skips what needs it.
#pragma once

#include <fcntl.h>
#include <sys/mount.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <string>

namespace pf::test {

struct SmallDisk {
    SmallDisk(std::filesystem::path at, int megabytes) : dir(std::move(at)) {
        std::filesystem::create_directories(dir);
        if (geteuid() != 0) {
            why = "needs root (this runs as uid " + std::to_string(geteuid()) + ")";
            return;
        }
        const std::string size = "size=" + std::to_string(megabytes) + "m";
        if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, size.c_str()) != 0) {
            why = std::string("failed: ") + std::strerror(errno);
            return;
        }
        mounted = true;
    }
    ~SmallDisk() {
        if (mounted) ::umount2(dir.c_str(), MNT_DETACH);
    }
    SmallDisk(const SmallDisk&) = delete;
    SmallDisk& operator=(const SmallDisk&) = delete;

    // Writes a filler file until the disk refuses even one byte; true when it did.
    bool fill() {
        const int fd = ::open((dir / "filler").c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
        if (fd < 0) return false;
        const std::string chunk(1 << 16, 'x');
        for (size_t size : {size_t(1) << 16, size_t(4096), size_t(1)})
            while (::write(fd, chunk.data(), size) == ssize_t(size)) {}
        const bool full = errno == ENOSPC;
        ::close(fd);
        return full;
    }
    void makeRoom() {
        std::error_code ec;
        std::filesystem::remove(dir / "filler", ec);
    }

    std::filesystem::path dir;
    bool mounted = false;
    std::string why;
};

}  // namespace pf::test
