#include "rigcook/file_io.h"

#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <memory>

#include <sys/stat.h>
#include <unistd.h>

#include <atomic>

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

std::string TemporaryPathBeside(const std::string& path) {
  static std::atomic<unsigned> counter{0};
  static const std::string host = [] {
    char name[256] = {0};
    return gethostname(name, sizeof(name) - 1) == 0 ? std::string(name) : std::string("host");
  }();
  return path + ".tmp-" + host + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter++);
}

Status WriteFileAtomically(const std::string& path, const void* data, size_t size) {
  const std::string temporary = TemporaryPathBeside(path);
  Status written = WriteFileBytes(temporary, data, size);
  if (written.ok() && std::rename(temporary.c_str(), path.c_str()) != 0) {
    written = IoError(path, std::string("cannot rename into place: ") + std::strerror(errno));
  }
  if (!written.ok()) std::remove(temporary.c_str());
  return written;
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

bool IsInsideFolder(const std::string& path, const std::string& folder) {
  std::error_code error;
  const std::filesystem::path root = std::filesystem::weakly_canonical(folder, error);
  if (error) return false;
  const std::filesystem::path target = std::filesystem::weakly_canonical(path, error);
  if (error) return false;
  auto root_it = root.begin();
  auto target_it = target.begin();
  for (; root_it != root.end(); ++root_it, ++target_it) {
    if (root_it->empty()) break;  // a trailing separator
    if (target_it == target.end() || *root_it != *target_it) return false;
  }
  return true;
}

}  // namespace rigcook
