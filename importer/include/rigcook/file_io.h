// rigcook/file_io.h: bounded, error-reporting file access shared by the host and
// the plugins.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "rigcook/status.h"

namespace rigcook {

inline constexpr uint64_t kDefaultMaxInputBytes = uint64_t{2} << 30;  // 2 GiB

// Reads a whole regular file. A missing file is NotFound, a directory or an
// unreadable file an IoError, and a file over max_bytes InvalidInput naming both
// sizes, checked before anything is allocated.
StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path,
                                             uint64_t max_bytes = kDefaultMaxInputBytes);

// Writes bytes to path, replacing it; reports short writes and close errors.
Status WriteFileBytes(const std::string& path, const void* data, size_t size);

// A name beside path for writing before a rename: unique across threads,
// processes and machines sharing a folder (host name, process id, counter).
std::string TemporaryPathBeside(const std::string& path);

// Writes through a temporary file beside path renamed over it, so path is
// either the whole new content or what it was; the temporary never stays.
Status WriteFileAtomically(const std::string& path, const void* data, size_t size);

// The folder a file lives in ("." for a bare name), and the lower-cased
// extension with its dot (".glb"), or "" when there is none.
std::string ParentFolder(const std::string& path);
std::string LowercaseExtension(const std::string& path);

// True when path, after resolving "." and symbolic links as far as they exist,
// lies inside folder.
bool IsInsideFolder(const std::string& path, const std::string& folder);

}  // namespace rigcook
