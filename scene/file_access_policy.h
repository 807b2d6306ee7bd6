// Which files a glTF may make the loader read. A scene names its buffers and images by
// URI; an uploaded scene is untrusted, so a URI may only name a regular file inside the
// scene's own folder: after lexical normalisation and symlink resolution
// (weakly_canonical) the path must stay under the canonical base folder. Refused, with
// a SceneError naming the URI: absolute paths, "..", any scheme but data: (file:,
// http:, a Windows drive letter), the same spelled with percent escapes, paths escaping
// through a symlink, and with an empty base folder every external URI.
//
// Two layers: resolveUri() checks each URI as written, before tinygltf runs, so the
// message names it; the FsCallbacks installed into tinygltf check each path again
// (they see tinygltf's own percent-decoding and its "./" fallback) and refuse silently.
// The callbacks also enforce the size limit, and no callback expands a path (tinygltf's
// historical default ran wordexp, i.e. shell expansion, on URIs).
//
// Residual risk, accepted: a folder inside the base that is swapped for a symlink
// between the check and the read. Uploads are unpacked by the server, not by users.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace tinygltf {
class TinyGLTF;
}

namespace pf {

class FileAccessPolicy {
public:
    // baseDir empty: no external file may be read.
    FileAccessPolicy(const std::filesystem::path& baseDir, size_t maxFileBytes);

    // The file a URI names, checked; an empty path for a data: URI tinygltf decodes.
    // The file need not exist (a missing file is the caller's business).
    std::filesystem::path resolveUri(const std::string& uri) const;

    // Installs the callbacks; this object must outlive every load through gltf.
    void install(tinygltf::TinyGLTF& gltf) const;

    // The base folder as tinygltf's base_dir argument ("" when none).
    std::string baseDirForTinygltf() const { return m_base.string(); }

    // Reads a file this policy allows, within the size limit; false and *error if not.
    bool readAllowedFile(const std::string& path, std::vector<unsigned char>* out,
                         std::string* error) const;

private:
    std::filesystem::path allowedPath(const std::string& path) const;  // empty: refused
    bool isInsideBase(const std::filesystem::path& canonical) const;

    std::filesystem::path m_base;  // canonical, or empty
    size_t m_maxFileBytes;
};

// Percent-decoding exactly as tinygltf 2.7.0 applies it to URIs ('+' is a space too),
// so that the policy checks the very name tinygltf will open.
std::string decodeUriLikeTinygltf(const std::string& uri);

}  // namespace pf
