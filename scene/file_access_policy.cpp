#include "scene/file_access_policy.h"

#include <algorithm>
#include <cctype>
#include <fstream>
#include <system_error>

#include "common/error.h"
#include "scene/tiny_gltf_config.h"

namespace pf {
namespace fs = std::filesystem;
namespace {

constexpr size_t kMaxQuotedUri = 100;

// URIs can be megabytes (data:), so messages quote only their start.
std::string quote(const std::string& uri) {
    std::string shown =
        uri.size() > kMaxQuotedUri ? uri.substr(0, kMaxQuotedUri) + "..." : uri;
    for (char& c : shown) {
        if (static_cast<unsigned char>(c) < 0x20) c = '?';
    }
    return "'" + shown + "'";
}

[[noreturn]] void refuse(const std::string& uri, const std::string& why) {
    throw SceneError("FileAccessPolicy::resolveUri(): URI " + quote(uri) +
                     " refused: " + why);
}

// RFC 3986 scheme: ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":"
std::string schemeOf(const std::string& s) {
    if (s.empty() || !std::isalpha(static_cast<unsigned char>(s[0]))) return {};
    for (size_t i = 1; i < s.size(); ++i) {
        unsigned char c = static_cast<unsigned char>(s[i]);
        if (c == ':') return s.substr(0, i);
        if (!std::isalnum(c) && c != '+' && c != '-' && c != '.') return {};
    }
    return {};
}

std::string lower(std::string s) {
    std::transform(s.begin(), s.end(), s.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    return s;
}

bool hasDotDotComponent(const std::string& path) {
    size_t start = 0;
    while (start <= path.size()) {
        size_t end = path.find_first_of("/\\", start);
        if (end == std::string::npos) end = path.size();
        if (path.compare(start, end - start, "..") == 0 && end - start == 2) return true;
        start = end + 1;
    }
    return false;
}

// Checks the URI's text, before and after percent-decoding; returns the decoded path.
std::string checkRelativePath(const std::string& uri) {
    const std::string scheme = schemeOf(uri);
    if (!scheme.empty()) {
        refuse(uri, "scheme '" + scheme +
                        ":' is not allowed (only relative paths inside " +
                        "the scene's folder and data: URIs)");
    }
    const std::string decoded = decodeUriLikeTinygltf(uri);
    if (decoded.empty()) refuse(uri, "empty path");
    if (decoded.find('\0') != std::string::npos) refuse(uri, "it contains a NUL byte");
    if (decoded.find('%') != std::string::npos)
        refuse(uri, "it is percent-encoded twice");
    if (!schemeOf(decoded).empty())
        refuse(uri,
               "it spells a scheme ('" + schemeOf(decoded) + ":') in percent escapes");
    if (decoded[0] == '/' || decoded[0] == '\\')
        refuse(uri, "absolute paths are not allowed");
    if (hasDotDotComponent(decoded))
        refuse(uri, "'..' is not allowed (the file must be inside the scene's folder)");
    return decoded;
}

}  // namespace

std::string decodeUriLikeTinygltf(const std::string& uri) {
    auto fromHex = [](unsigned char c) -> unsigned char {
        if (c >= '0' && c <= '9') return c - '0';
        if (c >= 'a' && c <= 'f') return c - 'a' + 10;
        if (c >= 'A' && c <= 'F') return c - 'A' + 10;
        return 0;
    };
    std::string out;
    out.reserve(uri.size());
    for (size_t i = 0; i < uri.size(); ++i) {
        if (uri[i] == '+') {
            out += ' ';
        } else if (uri[i] == '%' && uri.size() > i + 2) {
            out += static_cast<char>((fromHex(uri[i + 1]) << 4) | fromHex(uri[i + 2]));
            i += 2;
        } else {
            out += uri[i];
        }
    }
    return out;
}

FileAccessPolicy::FileAccessPolicy(const fs::path& baseDir, size_t maxFileBytes)
    : m_maxFileBytes(maxFileBytes) {
    if (baseDir.empty()) return;
    std::error_code ec;
    m_base = fs::weakly_canonical(fs::absolute(baseDir, ec), ec);
    if (ec || !fs::is_directory(m_base, ec)) {
        throw SceneError("FileAccessPolicy::FileAccessPolicy(): scene folder '" +
                         baseDir.string() + "' is not a readable directory");
    }
}

bool FileAccessPolicy::isInsideBase(const fs::path& canonical) const {
    auto [baseEnd, pathIt] =
        std::mismatch(m_base.begin(), m_base.end(), canonical.begin(), canonical.end());
    // A base of "/a/" iterates as "/", "a", "": the empty last element matches nothing.
    if (baseEnd != m_base.end() && !baseEnd->empty()) return false;
    return pathIt != canonical.end();  // strictly below the base, not the base itself
}

fs::path FileAccessPolicy::resolveUri(const std::string& uri) const {
    if (lower(uri.substr(0, 5)) == "data:") {
        if (tinygltf::IsDataURI(uri)) return {};
        refuse(uri,
               "unsupported data: URI (tinygltf decodes only base64 of "
               "application/octet-stream, application/gltf-buffer, image/png, "
               "image/jpeg, image/bmp, image/gif, text/plain)");
    }
    const std::string decoded = checkRelativePath(uri);
    if (m_base.empty()) {
        refuse(uri,
               "the scene was given without a folder, so it may not reference "
               "external files (embed them as data: URIs or use .glb)");
    }
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(m_base / fs::path(decoded), ec);
    if (ec) refuse(uri, "its path cannot be resolved (" + ec.message() + ")");
    if (!isInsideBase(canonical)) {
        refuse(uri, "it resolves to '" + canonical.string() +
                        "', outside the scene's folder (through a symlink?)");
    }
    if (fs::exists(canonical, ec) && !fs::is_regular_file(canonical, ec))
        refuse(uri, "it is not a regular file");
    return canonical;
}

fs::path FileAccessPolicy::allowedPath(const std::string& path) const {
    if (m_base.empty() || path.empty() || path.find('\0') != std::string::npos) return {};
    fs::path p(path);
    if (!p.is_absolute()) return {};  // tinygltf's "./" fallback: the process's folder
    std::error_code ec;
    fs::path canonical = fs::weakly_canonical(p, ec);
    if (ec || !isInsideBase(canonical) || !fs::is_regular_file(canonical, ec)) return {};
    return canonical;
}

bool FileAccessPolicy::readAllowedFile(const std::string& path,
                                       std::vector<unsigned char>* out,
                                       std::string* error) const {
    auto fail = [&](const std::string& why) {
        if (error) *error += why;
        return false;
    };
    fs::path allowed = allowedPath(path);
    if (allowed.empty())
        return fail("access to '" + path + "' refused by the file policy");
    std::error_code ec;
    const auto size = fs::file_size(allowed, ec);
    if (ec) return fail("cannot stat '" + path + "'");
    if (size > m_maxFileBytes) {
        return fail("'" + path + "' has " + std::to_string(size) +
                    " bytes, over the limit of " + std::to_string(m_maxFileBytes));
    }
    std::ifstream in(allowed, std::ios::binary);
    out->resize(size);
    if (!in || !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size)))
        return fail("cannot read '" + path + "'");
    return true;
}

void FileAccessPolicy::install(tinygltf::TinyGLTF& gltf) const {
    tinygltf::FsCallbacks callbacks{};
    callbacks.FileExists = [](const std::string& path, void* self) {
        return !static_cast<const FileAccessPolicy*>(self)->allowedPath(path).empty();
    };
    // Identity: a URI is a path, never something to expand.
    callbacks.ExpandFilePath = [](const std::string& path, void*) { return path; };
    callbacks.ReadWholeFile = [](std::vector<unsigned char>* out, std::string* error,
                                 const std::string& path, void* self) {
        return static_cast<const FileAccessPolicy*>(self)->readAllowedFile(path, out,
                                                                           error);
    };
    callbacks.WriteWholeFile = [](std::string* error, const std::string&,
                                  const std::vector<unsigned char>&, void*) {
        if (error) *error += "the scene loader never writes files";
        return false;
    };
    callbacks.user_data = const_cast<FileAccessPolicy*>(this);
    gltf.SetFsCallbacks(callbacks);
}

}  // namespace pf
