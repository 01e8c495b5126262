#include "rigcook/file_io.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include <sys/stat.h>

namespace rigcook {
namespace {

struct FileCloser {
  void operator()(FILE* file) const {
    if (file) std::fclose(file);
  }
};
using FilePointer = std::unique_ptr<FILE, FileCloser>;

}  // namespace

StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path, uint64_t max_bytes) {
  struct stat info {};
  if (::stat(path.c_str(), &info) != 0) {
    if (errno == ENOENT || errno == ENOTDIR) return NotFound(path, "no such file");
    return IoError(path, std::string("cannot read: ") + std::strerror(errno));
  }
  if (!S_ISREG(info.st_mode)) return IoError(path, "is not a regular file");
  const uint64_t size = static_cast<uint64_t>(info.st_size);
  if (size > max_bytes) {
    return InvalidInput(path, "", "file is " + std::to_string(size) + " bytes, over the limit of " +
                                      std::to_string(max_bytes) + " bytes");
  }
  FilePointer file(std::fopen(path.c_str(), "rb"));
  if (!file) return IoError(path, std::string("cannot open: ") + std::strerror(errno));
  std::vector<uint8_t> bytes(size);
  if (size > 0 && std::fread(bytes.data(), 1, size, file.get()) != size) {
    return IoError(path, "short read (the file changed while being read?)");
  }
  return bytes;
}

Status WriteFileBytes(const std::string& path, const void* data, size_t size) {
  FilePointer file(std::fopen(path.c_str(), "wb"));
  if (!file) return IoError(path, std::string("cannot create: ") + std::strerror(errno));
  if (size > 0 && std::fwrite(data, 1, size, file.get()) != size) {
    return IoError(path, std::string("write failed: ") + std::strerror(errno));
  }
  if (std::fflush(file.get()) != 0) {
    return IoError(path, std::string("write failed: ") + std::strerror(errno));
  }
  FILE* raw = file.release();
  if (std::fclose(raw) != 0) return IoError(path, std::string("close failed: ") + std::strerror(errno));
  return Status::Ok();
}

std::string ParentFolder(const std::string& path) {
  std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? std::string(".") : parent.string();
}

std::string LowercaseExtension(const std::string& path) {
  std::string extension = std::filesystem::path(path).extension().string();
  for (char& c : extension) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return extension;
}

}  // namespace rigcook
