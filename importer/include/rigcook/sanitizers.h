// rigcook/sanitizers.h: whether this translation unit is built with a
// sanitizer, as GCC and Clang each say it. RIGCOOK_ASAN: AddressSanitizer;
// RIGCOOK_SANITIZED: that, ThreadSanitizer or MemorySanitizer (whose runtimes
// refuse RTLD_DEEPBIND and whose shadow memory a data limit would break).
#pragma once

#if defined(__SANITIZE_ADDRESS__)
#define RIGCOOK_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define RIGCOOK_ASAN 1
#endif
#endif

#if defined(RIGCOOK_ASAN) || defined(__SANITIZE_THREAD__)
#define RIGCOOK_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(thread_sanitizer) || __has_feature(memory_sanitizer)
#define RIGCOOK_SANITIZED 1
#endif
#endif
