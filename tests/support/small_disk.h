// A tmpfs at a folder, for tests of a full data directory (the store tests and the
// fault run): mounted for the object's life, filled and emptied by resizing it (only
// what it holds takes memory); mounted is false, and
// why says why, where this process may not mount one (not root, or a sandbox without
// CAP_SYS_ADMIN), and the caller skips what needs it.
#pragma once

#include <sys/mount.h>
#include <sys/statvfs.h>
#include <unistd.h>

#include <algorithm>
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
        m_size = "size=" + std::to_string(megabytes) + "m";
        if (::mount("tmpfs", dir.c_str(), "tmpfs", 0, m_size.c_str()) != 0) {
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

    // Full at once: the tmpfs is shrunk to what it holds now (remounted with that size),
    // so the next page any write needs is refused (ENOSPC); true when it is full.
    bool fill() {
        for (int attempt = 0; attempt < 50; ++attempt) {  // a write between reading and remounting
            struct statvfs v {};
            if (::statvfs(dir.c_str(), &v) != 0) return false;
            const unsigned long long used = (v.f_blocks - v.f_bfree) * v.f_frsize;
            const std::string size = "size=" + std::to_string(std::max<unsigned long long>(used, v.f_frsize));
            if (::mount("tmpfs", dir.c_str(), "tmpfs", MS_REMOUNT, size.c_str()) == 0 &&
                ::statvfs(dir.c_str(), &v) == 0 && v.f_bavail == 0)
                return true;
        }
        return false;
    }
    // Room again: the size it was mounted with.
    void makeRoom() { ::mount("tmpfs", dir.c_str(), "tmpfs", MS_REMOUNT, m_size.c_str()); }

    std::filesystem::path dir;
    bool mounted = false;
    std::string why;

private:
    std::string m_size;
};

}  // namespace pf::test
