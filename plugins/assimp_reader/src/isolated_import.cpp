#include "isolated_import.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <optional>
#include <type_traits>

#include "rigcook/sanitizers.h"

namespace rigcook::assimp {
namespace {

#ifdef RIGCOOK_SANITIZED
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif

constexpr uint32_t kMagic = 0x52434153;  // "SACR"

// Writer and Reader share one interface, so that one walk over the fields
// (TransferScene, TransferReports) both writes a result and reads it back:
// Pod and Vector of trivially copyable values, String, Optional, Enum, Flag and
// List (a count, then each item). Reader's return false on any truncated or
// oversized input; a list's count must fit in what is left (every item is at
// least a byte), so a corrupted count cannot ask for memory the data does not
// hold.
class Writer {
 public:
  template <typename T>
  bool Pod(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* bytes = reinterpret_cast<const uint8_t*>(&value);
    out_.insert(out_.end(), bytes, bytes + sizeof(T));
    return true;
  }
  bool String(const std::string& text) {
    Pod(static_cast<uint64_t>(text.size()));
    out_.insert(out_.end(), text.begin(), text.end());
    return true;
  }
  template <typename T>
  bool Vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    Pod(static_cast<uint64_t>(values.size()));
    if (values.empty()) return true;
    const auto* bytes = reinterpret_cast<const uint8_t*>(values.data());
    out_.insert(out_.end(), bytes, bytes + values.size() * sizeof(T));
    return true;
  }
  template <typename T>
  bool Optional(const std::optional<T>& value) {
    return Pod(static_cast<uint8_t>(value.has_value())) && Pod(value.value_or(T{}));
  }
  template <typename E>
  bool Enum(const E& value, uint8_t) {
    return Pod(static_cast<uint8_t>(value));
  }
  bool Flag(const bool& value) { return Pod(static_cast<uint8_t>(value)); }
  template <typename T, typename Each>
  bool List(const std::vector<T>& items, Each&& each) {
    Pod(static_cast<uint64_t>(items.size()));
    for (const T& item : items) each(item);
    return true;
  }
  std::vector<uint8_t>& bytes() { return out_; }

 private:
  std::vector<uint8_t> out_;
};

class Reader {
 public:
  explicit Reader(const std::vector<uint8_t>& bytes) : bytes_(bytes) {}
  template <typename T>
  bool Pod(T& value) {
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(&value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool String(std::string& text) {
    uint64_t size = 0;
    if (!Count(&size, 1)) return false;
    text.assign(reinterpret_cast<const char*>(bytes_.data() + at_), size);
    at_ += size;
    return true;
  }
  template <typename T>
  bool Vector(std::vector<T>& values) {
    uint64_t count = 0;
    if (!Count(&count, sizeof(T))) return false;
    values.resize(count);
    if (count > 0) std::memcpy(values.data(), bytes_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
    return true;
  }
  template <typename T>
  bool Optional(std::optional<T>& value) {
    uint8_t has = 0;
    T stored{};
    if (!Pod(has) || !Pod(stored)) return false;
    if (has) value = stored;
    return true;
  }
  template <typename E>
  bool Enum(E& value, uint8_t largest) {
    uint8_t stored = 0;
    if (!Pod(stored) || stored > largest) return false;
    value = static_cast<E>(stored);
    return true;
  }
  bool Flag(bool& value) {
    uint8_t stored = 0;
    if (!Pod(stored)) return false;
    value = stored != 0;
    return true;
  }
  template <typename T, typename Each>
  bool List(std::vector<T>& items, Each&& each) {
    uint64_t count = 0;
    if (!Count(&count, 1)) return false;
    items.resize(count);
    for (T& item : items) {
      if (!each(item)) return false;
    }
    return true;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  bool Count(uint64_t* count, size_t element) { return Pod(*count) && *count <= (bytes_.size() - at_) / element; }

  const std::vector<uint8_t>& bytes_;
  size_t at_ = 0;
};

// Every field of the scene, for Writer (SceneT = const Scene) and Reader.
template <typename Archive, typename SceneT>
bool TransferScene(Archive& a, SceneT& scene) {
  return a.List(scene.nodes,
                [&](auto& n) {
                  return a.String(n.name) && a.Pod(n.parent) && a.Pod(n.translation) && a.Pod(n.rotation) &&
                         a.Pod(n.scale) && a.Optional(n.matrix) && a.Pod(n.mesh) && a.Pod(n.skin);
                }) &&
         a.Vector(scene.roots) &&
         a.List(scene.meshes,
                [&](auto& m) {
                  return a.String(m.name) && a.List(m.primitives, [&](auto& p) {
                           return a.Vector(p.positions) && a.Vector(p.normals) && a.Vector(p.texcoords) &&
                                  a.Vector(p.joints) && a.Vector(p.weights) && a.Vector(p.indices) && a.Pod(p.material);
                         });
                }) &&
         a.List(scene.skins,
                [&](auto& s) {
                  return a.String(s.name) && a.Vector(s.joints) && a.Vector(s.inverse_bind_matrices) && a.Pod(s.skeleton);
                }) &&
         a.List(scene.animations,
                [&](auto& animation) {
                  return a.String(animation.name) && a.List(animation.channels, [&](auto& c) {
                           return a.Pod(c.node) && a.Enum(c.path, 2) && a.Enum(c.interpolation, 2) && a.Vector(c.times) &&
                                  a.Vector(c.values);
                         });
                }) &&
         a.List(scene.materials, [&](auto& m) { return a.String(m.name) && a.String(m.json); }) &&
         a.List(scene.textures, [&](auto& t) { return a.String(t.json); }) &&
         a.List(scene.samplers, [&](auto& s) { return a.String(s.json); }) &&
         a.List(scene.images,
                [&](auto& i) { return a.String(i.name) && a.String(i.mime_type) && a.Vector(i.bytes); }) &&
         a.String(scene.source.path) && a.String(scene.source.format) && a.Pod(scene.source.file_bytes) &&
         a.Flag(scene.source.draco_compressed);
}

template <typename Archive, typename ReportsT>
bool TransferReports(Archive& a, ReportsT& reports) {
  return a.List(reports, [&](auto& r) {
    return a.Pod(r.severity) && a.String(r.file) && a.String(r.object) && a.String(r.message);
  });
}

// Whether the child has exited, without reaping it.
bool HasExited(pid_t child) {
  siginfo_t info = {};
  return ::waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == child;
}

bool WriteAll(int fd, const uint8_t* data, size_t size) {
  while (size > 0) {
    const ssize_t written = ::write(fd, data, size);
    if (written < 0 && errno == EINTR) continue;
    if (written <= 0) return false;
    data += written;
    size -= static_cast<size_t>(written);
  }
  return true;
}

}  // namespace

std::vector<uint8_t> EncodeResult(const StatusOr<Scene>& result, const std::vector<Report>& reports) {
  Writer w;
  w.Pod(kMagic);
  TransferReports(w, reports);
  w.Pod(static_cast<uint8_t>(result.ok()));
  if (result.ok()) {
    TransferScene(w, *result);
  } else {
    w.Pod(static_cast<int32_t>(result.status().code()));
    w.String(result.status().message());
  }
  return std::move(w.bytes());
}

Status DecodeResult(const std::vector<uint8_t>& bytes, StatusOr<Scene>* result, std::vector<Report>* reports) {
  Reader r(bytes);
  uint32_t magic = 0;
  if (!r.Pod(magic) || magic != kMagic) return Status(StatusCode::kInternal, "bad import result");
  uint8_t ok = 0;
  if (!TransferReports(r, *reports) || !r.Pod(ok)) return Status(StatusCode::kInternal, "truncated import result");
  if (ok) {
    Scene scene;
    if (!TransferScene(r, scene) || !r.done()) return Status(StatusCode::kInternal, "truncated import result");
    *result = std::move(scene);
  } else {
    int32_t code = 0;
    std::string message;
    if (!r.Pod(code) || !r.String(message) || !r.done() || code <= 0 ||
        code > static_cast<int32_t>(StatusCode::kInternal)) {
      return Status(StatusCode::kInternal, "truncated import result");
    }
    *result = Status(static_cast<StatusCode>(code), message);
  }
  return Status::Ok();
}

int RunImportHelper(const std::function<StatusOr<Scene>(plugin::Host& host)>& import) {
  plugin::ReportLog log;
  StatusOr<Scene> result = Status(StatusCode::kInternal, "the import did not finish");
  try {
    result = import(log.host());
  } catch (const std::bad_alloc&) {
    result = Status(StatusCode::kInvalidInput, "needs more memory than the import may use");
  } catch (const std::exception& error) {
    result = Status(StatusCode::kInvalidInput, std::string("the importer failed: ") + error.what());
  }
  const std::vector<uint8_t> bytes = EncodeResult(result, log.reports());
  const uint64_t size = bytes.size();
  const bool sent = WriteAll(STDOUT_FILENO, reinterpret_cast<const uint8_t*>(&size), sizeof(size)) &&
                    WriteAll(STDOUT_FILENO, bytes.data(), bytes.size());
  return sent ? 0 : 3;
}

std::vector<std::string> HelperEnvironment(const char* const* parent) {
  static constexpr char kName[] = "GLIBC_TUNABLES=";
  static constexpr char kHugePages[] = "glibc.malloc.hugetlb=1";
  std::vector<std::string> environment;
  bool tuned = false;
  for (const char* const* entry = parent; entry != nullptr && *entry != nullptr; ++entry) {
    std::string variable = *entry;
    if (variable.rfind(kName, 0) == 0) {
      tuned = true;
      const std::string value = variable.substr(sizeof(kName) - 1);
      if (value.find("glibc.malloc.hugetlb=") == std::string::npos) {
        variable += value.empty() ? kHugePages : std::string(":") + kHugePages;
      }
    }
    environment.push_back(std::move(variable));
  }
  if (!tuned) environment.push_back(std::string(kName) + kHugePages);
  return environment;
}

StatusOr<Scene> ImportIsolated(const std::string& file, const IsolationLimits& limits,
                               const std::vector<std::string>& command, plugin::Host& host) {
  if (command.empty()) return Status(StatusCode::kInternal, file + ": no import helper");
  std::vector<char*> argv;
  for (const std::string& argument : command) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
  const std::vector<std::string> environment = HelperEnvironment(environ);
  std::vector<char*> envp;
  for (const std::string& variable : environment) envp.push_back(const_cast<char*>(variable.c_str()));
  envp.push_back(nullptr);
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return Status(StatusCode::kIoError, file + ": cannot make a pipe: " + std::strerror(errno));
  const rlimit data = {limits.max_data_bytes, limits.max_data_bytes};
  const pid_t child = ::fork();
  if (child < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return Status(StatusCode::kIoError, file + ": cannot start the import process: " + std::strerror(errno));
  }
  if (child == 0) {
    // Only async-signal-safe calls between fork and exec. A process group of
    // its own, so that whatever it starts is stopped with it.
    ::setpgid(0, 0);
    if (!kSanitized) ::setrlimit(RLIMIT_DATA, &data);
    ::signal(SIGALRM, SIG_DFL);
    ::alarm(limits.max_seconds);  // survives exec
    if (::dup2(fds[1], STDOUT_FILENO) < 0) ::_exit(126);
    ::execve(argv[0], argv.data(), envp.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  // Read until the helper closes its output; once it has ended (or the time
  // is up), whatever is left of its process group is stopped, so that a
  // process it started cannot hold the pipe open.
  std::vector<uint8_t> received;
  uint8_t buffer[65536];
  int status = 0;
  bool ended = false;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(limits.max_seconds + 5);
  for (;;) {
    pollfd ready = {fds[0], POLLIN, 0};
    const int polled = ::poll(&ready, 1, 100);
    if (polled > 0) {
      const ssize_t got = ::read(fds[0], buffer, sizeof(buffer));
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) break;
      received.insert(received.end(), buffer, buffer + got);
      continue;
    }
    if (polled < 0 && errno != EINTR) break;
    if (!ended && HasExited(child)) {
      ended = true;  // not reaped yet: its group id stays ours to signal
      ::kill(-child, SIGKILL);
    }
    if (std::chrono::steady_clock::now() > deadline) {
      ::kill(-child, SIGKILL);
      break;
    }
  }
  ::close(fds[0]);
  // Its output is closed: it is exiting, or it closed its output and runs on
  // (then it is stopped at the deadline).
  while (!ended && std::chrono::steady_clock::now() <= deadline) {
    ended = HasExited(child);
    if (!ended) ::usleep(2000);
  }
  ::kill(-child, SIGKILL);  // the group's stragglers (the helper itself, past the deadline)
  while (::waitpid(child, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFSIGNALED(status)) {
    const int signal = WTERMSIG(status);
    if (signal == SIGALRM) {
      return InvalidInput(file, "", "the importer took over " + std::to_string(limits.max_seconds) + " s; stopped");
    }
    return InvalidInput(file, "", std::string("the importer crashed on it (signal ") + std::to_string(signal) + ", " +
                                      strsignal(signal) + ")");
  }
  uint64_t size = 0;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 127) {
    return Status(StatusCode::kNotFound, file + ": cannot run the import helper " + command[0]);
  }
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0 || received.size() < sizeof(size)) {
    return InvalidInput(file, "", "the importer stopped on it without a result (it may have run out of memory)");
  }
  std::memcpy(&size, received.data(), sizeof(size));
  if (size != received.size() - sizeof(size)) return Status(StatusCode::kInternal, file + ": a truncated import result");
  received.erase(received.begin(), received.begin() + sizeof(size));
  StatusOr<Scene> result = Status(StatusCode::kInternal, "");
  std::vector<Report> reports;
  const Status decoded = DecodeResult(received, &result, &reports);
  if (!decoded.ok()) return Status(StatusCode::kInternal, file + ": " + decoded.message());
  if (!result.ok() && result.status().message().rfind(file, 0) != 0) {
    result = Status(result.status().code(), file + ": " + result.status().message());
  }
  for (const Report& report : reports) {
    if (report.severity == RC_SEVERITY_INFO) host.Info(report.file, report.object, report.message);
    else host.Warn(report.file, report.object, report.message);
  }
  return result;
}

}  // namespace rigcook::assimp
