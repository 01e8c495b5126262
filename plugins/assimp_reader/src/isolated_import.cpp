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
#include <type_traits>

namespace rigcook::assimp {
namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
constexpr bool kSanitized = true;
#else
constexpr bool kSanitized = false;
#endif
#else
constexpr bool kSanitized = false;
#endif

constexpr uint32_t kMagic = 0x52434153;  // "SACR"

class Writer {
 public:
  template <typename T>
  void Pod(const T& value) {
    static_assert(std::is_trivially_copyable_v<T>);
    const auto* bytes = reinterpret_cast<const uint8_t*>(&value);
    out_.insert(out_.end(), bytes, bytes + sizeof(T));
  }
  void String(const std::string& text) {
    Pod(static_cast<uint64_t>(text.size()));
    out_.insert(out_.end(), text.begin(), text.end());
  }
  template <typename T>
  void Vector(const std::vector<T>& values) {
    static_assert(std::is_trivially_copyable_v<T>);
    Pod(static_cast<uint64_t>(values.size()));
    if (values.empty()) return;
    const auto* bytes = reinterpret_cast<const uint8_t*>(values.data());
    out_.insert(out_.end(), bytes, bytes + values.size() * sizeof(T));
  }
  std::vector<uint8_t>& bytes() { return out_; }

 private:
  std::vector<uint8_t> out_;
};

class Reader {
 public:
  explicit Reader(const std::vector<uint8_t>& bytes) : bytes_(bytes) {}
  template <typename T>
  bool Pod(T* value) {
    if (bytes_.size() - at_ < sizeof(T)) return false;
    std::memcpy(value, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return true;
  }
  bool Count(uint64_t* count, size_t element) {
    return Pod(count) && (element == 0 ? *count <= bytes_.size() : *count <= (bytes_.size() - at_) / element);
  }
  bool String(std::string* text) {
    uint64_t size = 0;
    if (!Count(&size, 1)) return false;
    text->assign(reinterpret_cast<const char*>(bytes_.data() + at_), size);
    at_ += size;
    return true;
  }
  template <typename T>
  bool Vector(std::vector<T>* values) {
    uint64_t count = 0;
    if (!Count(&count, sizeof(T))) return false;
    values->resize(count);
    if (count > 0) std::memcpy(values->data(), bytes_.data() + at_, count * sizeof(T));
    at_ += count * sizeof(T);
    return true;
  }
  bool done() const { return at_ == bytes_.size(); }

 private:
  const std::vector<uint8_t>& bytes_;
  size_t at_ = 0;
};

void EncodeScene(const Scene& scene, Writer* w) {
  w->Pod(static_cast<uint64_t>(scene.nodes.size()));
  for (const Node& n : scene.nodes) {
    w->String(n.name);
    w->Pod(n.parent);
    w->Pod(n.translation);
    w->Pod(n.rotation);
    w->Pod(n.scale);
    w->Pod(static_cast<uint8_t>(n.matrix.has_value()));
    w->Pod(n.matrix.value_or(kIdentityMatrix));
    w->Pod(n.mesh);
    w->Pod(n.skin);
  }
  w->Vector(scene.roots);
  w->Pod(static_cast<uint64_t>(scene.meshes.size()));
  for (const Mesh& m : scene.meshes) {
    w->String(m.name);
    w->Pod(static_cast<uint64_t>(m.primitives.size()));
    for (const Primitive& p : m.primitives) {
      w->Vector(p.positions);
      w->Vector(p.normals);
      w->Vector(p.texcoords);
      w->Vector(p.joints);
      w->Vector(p.weights);
      w->Vector(p.indices);
      w->Pod(p.material);
    }
  }
  w->Pod(static_cast<uint64_t>(scene.skins.size()));
  for (const Skin& s : scene.skins) {
    w->String(s.name);
    w->Vector(s.joints);
    w->Vector(s.inverse_bind_matrices);
    w->Pod(s.skeleton);
  }
  w->Pod(static_cast<uint64_t>(scene.animations.size()));
  for (const Animation& a : scene.animations) {
    w->String(a.name);
    w->Pod(static_cast<uint64_t>(a.channels.size()));
    for (const Channel& c : a.channels) {
      w->Pod(c.node);
      w->Pod(static_cast<uint8_t>(c.path));
      w->Pod(static_cast<uint8_t>(c.interpolation));
      w->Vector(c.times);
      w->Vector(c.values);
    }
  }
  w->Pod(static_cast<uint64_t>(scene.materials.size()));
  for (const Material& m : scene.materials) {
    w->String(m.name);
    w->String(m.json);
  }
  w->Pod(static_cast<uint64_t>(scene.textures.size()));
  for (const Texture& t : scene.textures) w->String(t.json);
  w->Pod(static_cast<uint64_t>(scene.samplers.size()));
  for (const Sampler& s : scene.samplers) w->String(s.json);
  w->Pod(static_cast<uint64_t>(scene.images.size()));
  for (const Image& i : scene.images) {
    w->String(i.name);
    w->String(i.mime_type);
    w->Vector(i.bytes);
  }
  w->String(scene.source.path);
  w->String(scene.source.format);
  w->Pod(scene.source.file_bytes);
  w->Pod(static_cast<uint8_t>(scene.source.draco_compressed));
}

// Each list's count must fit in what is left (every element is at least a
// byte), so a corrupted count cannot ask for memory the data does not hold.
bool DecodeScene(Reader* r, Scene* scene) {
  uint64_t count = 0;
  if (!r->Count(&count, 1)) return false;
  scene->nodes.resize(count);
  for (Node& n : scene->nodes) {
    uint8_t has_matrix = 0;
    Matrix4 matrix;
    if (!r->String(&n.name) || !r->Pod(&n.parent) || !r->Pod(&n.translation) || !r->Pod(&n.rotation) ||
        !r->Pod(&n.scale) || !r->Pod(&has_matrix) || !r->Pod(&matrix) || !r->Pod(&n.mesh) || !r->Pod(&n.skin)) {
      return false;
    }
    if (has_matrix) n.matrix = matrix;
  }
  if (!r->Vector(&scene->roots) || !r->Count(&count, 1)) return false;
  scene->meshes.resize(count);
  for (Mesh& m : scene->meshes) {
    if (!r->String(&m.name) || !r->Count(&count, 1)) return false;
    m.primitives.resize(count);
    for (Primitive& p : m.primitives) {
      if (!r->Vector(&p.positions) || !r->Vector(&p.normals) || !r->Vector(&p.texcoords) || !r->Vector(&p.joints) ||
          !r->Vector(&p.weights) || !r->Vector(&p.indices) || !r->Pod(&p.material)) {
        return false;
      }
    }
  }
  if (!r->Count(&count, 1)) return false;
  scene->skins.resize(count);
  for (Skin& s : scene->skins) {
    if (!r->String(&s.name) || !r->Vector(&s.joints) || !r->Vector(&s.inverse_bind_matrices) || !r->Pod(&s.skeleton)) {
      return false;
    }
  }
  if (!r->Count(&count, 1)) return false;
  scene->animations.resize(count);
  for (Animation& a : scene->animations) {
    if (!r->String(&a.name) || !r->Count(&count, 1)) return false;
    a.channels.resize(count);
    for (Channel& c : a.channels) {
      uint8_t path = 0, interpolation = 0;
      if (!r->Pod(&c.node) || !r->Pod(&path) || !r->Pod(&interpolation) || path > 2 || interpolation > 2 ||
          !r->Vector(&c.times) || !r->Vector(&c.values)) {
        return false;
      }
      c.path = static_cast<AnimationPath>(path);
      c.interpolation = static_cast<Interpolation>(interpolation);
    }
  }
  if (!r->Count(&count, 1)) return false;
  scene->materials.resize(count);
  for (Material& m : scene->materials) {
    if (!r->String(&m.name) || !r->String(&m.json)) return false;
  }
  if (!r->Count(&count, 1)) return false;
  scene->textures.resize(count);
  for (Texture& t : scene->textures) {
    if (!r->String(&t.json)) return false;
  }
  if (!r->Count(&count, 1)) return false;
  scene->samplers.resize(count);
  for (Sampler& s : scene->samplers) {
    if (!r->String(&s.json)) return false;
  }
  if (!r->Count(&count, 1)) return false;
  scene->images.resize(count);
  for (Image& i : scene->images) {
    if (!r->String(&i.name) || !r->String(&i.mime_type) || !r->Vector(&i.bytes)) return false;
  }
  uint8_t draco = 0;
  if (!r->String(&scene->source.path) || !r->String(&scene->source.format) || !r->Pod(&scene->source.file_bytes) ||
      !r->Pod(&draco)) {
    return false;
  }
  scene->source.draco_compressed = draco != 0;
  return true;
}

void Record(void* context, int32_t severity, const char* file, const char* object, const char* message) {
  static_cast<std::vector<Report>*>(context)->push_back(
      {severity, file ? file : "", object ? object : "", message ? message : ""});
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
  w.Pod(static_cast<uint64_t>(reports.size()));
  for (const Report& report : reports) {
    w.Pod(report.severity);
    w.String(report.file);
    w.String(report.object);
    w.String(report.message);
  }
  w.Pod(static_cast<uint8_t>(result.ok()));
  if (result.ok()) {
    EncodeScene(*result, &w);
  } else {
    w.Pod(static_cast<int32_t>(result.status().code()));
    w.String(result.status().message());
  }
  return std::move(w.bytes());
}

Status DecodeResult(const std::vector<uint8_t>& bytes, StatusOr<Scene>* result, std::vector<Report>* reports) {
  Reader r(bytes);
  uint32_t magic = 0;
  uint64_t count = 0;
  if (!r.Pod(&magic) || magic != kMagic || !r.Count(&count, 1)) return Status(StatusCode::kInternal, "bad import result");
  reports->resize(count);
  for (Report& report : *reports) {
    if (!r.Pod(&report.severity) || !r.String(&report.file) || !r.String(&report.object) || !r.String(&report.message)) {
      return Status(StatusCode::kInternal, "truncated import result");
    }
  }
  uint8_t ok = 0;
  if (!r.Pod(&ok)) return Status(StatusCode::kInternal, "truncated import result");
  if (ok) {
    Scene scene;
    if (!DecodeScene(&r, &scene) || !r.done()) return Status(StatusCode::kInternal, "truncated import result");
    *result = std::move(scene);
  } else {
    int32_t code = 0;
    std::string message;
    if (!r.Pod(&code) || !r.String(&message) || !r.done() || code <= 0 ||
        code > static_cast<int32_t>(StatusCode::kInternal)) {
      return Status(StatusCode::kInternal, "truncated import result");
    }
    *result = Status(static_cast<StatusCode>(code), message);
  }
  return Status::Ok();
}

int RunImportHelper(const std::function<StatusOr<Scene>(plugin::Host& host)>& import) {
  std::vector<Report> reports;
  rc_host recorder = {RIGCOOK_PLUGIN_ABI_VERSION, &reports, Record};
  plugin::Host recording(&recorder);
  StatusOr<Scene> result = Status(StatusCode::kInternal, "the import did not finish");
  try {
    result = import(recording);
  } catch (const std::bad_alloc&) {
    result = Status(StatusCode::kInvalidInput, "needs more memory than the import may use");
  } catch (const std::exception& error) {
    result = Status(StatusCode::kInvalidInput, std::string("the importer failed: ") + error.what());
  }
  const std::vector<uint8_t> bytes = EncodeResult(result, reports);
  const uint64_t size = bytes.size();
  const bool sent = WriteAll(STDOUT_FILENO, reinterpret_cast<const uint8_t*>(&size), sizeof(size)) &&
                    WriteAll(STDOUT_FILENO, bytes.data(), bytes.size());
  return sent ? 0 : 3;
}

StatusOr<Scene> ImportIsolated(const std::string& file, const IsolationLimits& limits,
                               const std::vector<std::string>& command, plugin::Host& host) {
  if (command.empty()) return Status(StatusCode::kInternal, file + ": no import helper");
  std::vector<char*> argv;
  for (const std::string& argument : command) argv.push_back(const_cast<char*>(argument.c_str()));
  argv.push_back(nullptr);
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
    ::execv(argv[0], argv.data());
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
    siginfo_t info = {};
    if (!ended && ::waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
        info.si_pid == child) {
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
  while (!ended) {
    siginfo_t info = {};
    if (::waitid(P_PID, static_cast<id_t>(child), &info, WEXITED | WNOHANG | WNOWAIT) == 0 && info.si_pid == child) {
      ended = true;
    } else if (std::chrono::steady_clock::now() > deadline) {
      break;
    } else {
      ::usleep(2000);
    }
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
