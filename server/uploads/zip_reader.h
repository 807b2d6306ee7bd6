// The files of an uploaded zip (libzip), read as if the archive were hostile, which it
// may be. Every limit is checked on the bytes as they are inflated, never on the sizes
// the archive declares (those may lie):
//   413 too_large        the total inflated bytes pass UnpackLimits::maxTotalBytes
//   413 too_many_files   more entries than maxEntries
//   413 compression_ratio an entry inflates to more than maxCompressionRatio times its
//                         compressed size (a 42.zip-style bomb), checked as it inflates
//   422 invalid_path     the rules of upload_files.h ("..", absolute, backslash, drive
//                         letter, duplicates)
//   422 symlink          an entry that is a symbolic link
//   422 nested_archive   an entry that is itself an archive (zip, gzip, tar...): never opened
//   422 invalid_zip      not a zip, a corrupt or encrypted entry, or a CRC/size mismatch
// Folder entries ("textures/") are skipped.
#pragma once

#include <string_view>
#include <vector>

#include "uploads/upload_files.h"

namespace pf::server {

std::vector<UploadFile> readZip(std::string_view archive, const UnpackLimits& limits);

}  // namespace pf::server
