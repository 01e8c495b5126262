// A loop over [0, count) split into contiguous ranges run on the machine's
// cores (the calling thread takes the first). Each index is visited once and
// the bodies write disjoint outputs, so results do not depend on the split:
// the same inputs give the same bytes on any machine. Threads are started per
// call, so it pays only for loops of a few milliseconds and more (min_chunk
// indices a thread at least). ParallelInvoke runs two independent tasks side
// by side the same way.
#pragma once

#include <algorithm>
#include <cstdint>
#include <thread>
#include <vector>

namespace rigcook::clone {

template <typename Body>
void ParallelFor(int64_t count, int64_t min_chunk, const Body& body) {
  const int64_t hardware = std::max<int64_t>(1, static_cast<int64_t>(std::thread::hardware_concurrency()));
  const int64_t threads = std::clamp<int64_t>(count / std::max<int64_t>(1, min_chunk), 1, hardware);
  if (threads <= 1) {
    body(int64_t{0}, count);
    return;
  }
  std::vector<std::thread> workers;
  workers.reserve(static_cast<size_t>(threads - 1));
  for (int64_t t = 1; t < threads; ++t) {
    workers.emplace_back([&body, t, threads, count] { body(count * t / threads, count * (t + 1) / threads); });
  }
  body(0, count / threads);
  for (std::thread& worker : workers) worker.join();
}

// Runs first on the calling thread and second on another (one after the
// other on a single core). The two must not write the same data.
template <typename First, typename Second>
void ParallelInvoke(const First& first, const Second& second) {
  if (std::thread::hardware_concurrency() <= 1) {
    first();
    second();
    return;
  }
  std::thread worker([&second] { second(); });
  first();
  worker.join();
}

}  // namespace rigcook::clone
