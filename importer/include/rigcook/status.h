// rigcook/status.h: error values for the importer layer.
//
// Importer code returns a Status or a StatusOr<T> instead of throwing. A message
// names the file, the object inside it and what is wrong, so that the CLI can print
// it as one line: "cesium_man.gltf: accessor 12: byte range 0..4096 exceeds buffer
// view 3 (2048 bytes)".
//
//   StatusOr<Scene> scene = ReadScene(path);
//   if (!scene.ok()) return scene.status();
//   RIGCOOK_ASSIGN_OR_RETURN(Scene scene, ReadScene(path));   // the same, shorter
#pragma once

#include <string>
#include <utility>
#include <variant>

namespace rigcook {

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // the caller asked for something malformed (a usage error)
  kInvalidInput,     // an input file's content is malformed or unsupported
  kNotFound,         // a file, plugin or named object does not exist
  kIoError,          // reading or writing failed at the operating-system level
  kUnsupported,      // a well-formed request that this build cannot serve
  kInternal,         // a bug: an invariant of rigcook itself did not hold
};

const char* StatusCodeName(StatusCode code);

class [[nodiscard]] Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message) : code_(code), message_(std::move(message)) {}

  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

  // Returns a copy whose message is prefixed with `context` and ": ".
  Status WithContext(const std::string& context) const;

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// "file: object: what". Empty parts are left out.
std::string FormatMessage(const std::string& file, const std::string& object,
                          const std::string& what);

inline Status InvalidInput(const std::string& file, const std::string& object,
                           const std::string& what) {
  return Status(StatusCode::kInvalidInput, FormatMessage(file, object, what));
}
inline Status IoError(const std::string& file, const std::string& what) {
  return Status(StatusCode::kIoError, FormatMessage(file, "", what));
}
inline Status NotFound(const std::string& file, const std::string& what) {
  return Status(StatusCode::kNotFound, FormatMessage(file, "", what));
}
inline Status Unsupported(const std::string& file, const std::string& object,
                          const std::string& what) {
  return Status(StatusCode::kUnsupported, FormatMessage(file, object, what));
}
inline Status InvalidArgument(const std::string& what) {
  return Status(StatusCode::kInvalidArgument, what);
}
inline Status Internal(const std::string& what) { return Status(StatusCode::kInternal, what); }

// Either a value or the reason there is none. Holding an ok Status is a bug and
// is turned into an internal error.
template <typename T>
class [[nodiscard]] StatusOr {
 public:
  StatusOr(const T& value) : storage_(value) {}
  StatusOr(T&& value) : storage_(std::move(value)) {}
  StatusOr(Status status) : storage_(std::move(status)) {
    if (std::get<Status>(storage_).ok()) {
      storage_ = Internal("StatusOr constructed from an ok Status without a value");
    }
  }

  bool ok() const { return std::holds_alternative<T>(storage_); }
  Status status() const { return ok() ? Status::Ok() : std::get<Status>(storage_); }

  const T& value() const& { return std::get<T>(storage_); }
  T& value() & { return std::get<T>(storage_); }
  T&& value() && { return std::get<T>(std::move(storage_)); }
  const T& operator*() const& { return value(); }
  T& operator*() & { return value(); }
  const T* operator->() const { return &value(); }
  T* operator->() { return &value(); }

 private:
  std::variant<Status, T> storage_;
};

}  // namespace rigcook

#define RIGCOOK_STATUS_CONCAT_INNER(a, b) a##b
#define RIGCOOK_STATUS_CONCAT(a, b) RIGCOOK_STATUS_CONCAT_INNER(a, b)

#define RIGCOOK_RETURN_IF_ERROR(expression)             \
  do {                                                  \
    ::rigcook::Status rigcook_status_ = (expression);   \
    if (!rigcook_status_.ok()) return rigcook_status_;  \
  } while (false)

#define RIGCOOK_ASSIGN_OR_RETURN_IMPL(holder, lhs, expression) \
  auto holder = (expression);                                  \
  if (!holder.ok()) return holder.status();                    \
  lhs = std::move(holder).value()

#define RIGCOOK_ASSIGN_OR_RETURN(lhs, expression) \
  RIGCOOK_ASSIGN_OR_RETURN_IMPL(RIGCOOK_STATUS_CONCAT(rigcook_statusor_, __LINE__), lhs, expression)
