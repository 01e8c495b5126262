// rigcook/runtime/crowd.h: many characters animated and skinned at once.
//
// A Crowd holds N instances, each drawing one of a few loaded characters with
// its own clip, time offset, speed and placement, and every buffer they need,
// allocated once in the constructor. Update() runs the job chain for every
// instance across a WorkerPool's threads and allocates nothing:
//
//   rigcook::runtime::WorkerPool pool(2);
//   rigcook::runtime::Crowd crowd(characters, instances);
//   for (;;) {
//     crowd.Update(time_s, pool);
//     for (int i = 0; i < crowd.instance_count(); ++i) Upload(crowd.skinned(i));
//   }
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include "rigcook/runtime/character.h"
#include "rigcook/runtime/jobs.h"
#include "rigcook/runtime/skinning_job.h"

namespace rigcook::runtime {

// Worker threads that run one parallel loop at a time; the calling thread
// works too. ParallelFor hands out chunks of `grain` items through an atomic
// counter (no allocation, no queue) and returns when all are done.
class WorkerPool {
 public:
  using Body = void (*)(void* context, size_t begin, size_t end);

  explicit WorkerPool(int thread_count);  // threads in all, the caller included; at least 1
  ~WorkerPool();
  WorkerPool(const WorkerPool&) = delete;
  WorkerPool& operator=(const WorkerPool&) = delete;

  int thread_count() const { return static_cast<int>(workers_.size()) + 1; }
  void ParallelFor(size_t count, size_t grain, Body body, void* context);

  // Convenience for a callable: f(begin, end).
  template <typename F>
  void ParallelFor(size_t count, size_t grain, F& f) {
    ParallelFor(count, grain, [](void* context, size_t begin, size_t end) { (*static_cast<F*>(context))(begin, end); },
                &f);
  }

 private:
  void WorkerLoop();
  void RunChunks();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  uint64_t generation_ = 0;
  int busy_ = 0;
  bool stopping_ = false;
  // The loop being run.
  Body body_ = nullptr;
  void* context_ = nullptr;
  size_t count_ = 0, grain_ = 1;
  std::atomic<size_t> next_{0};
};

struct CrowdInstance {
  int character = 0;          // index into the characters given to the Crowd
  int clip = 0;               // index into that character's animations
  float time_offset_s = 0;    // phase
  float speed = 1;            // playback rate
  Float4x4 placement;         // where the character stands (its root's parent)
};

class Crowd {
 public:
  // Characters must outlive the crowd. Instances naming a character or clip
  // that does not exist are clamped to valid ones.
  Crowd(Span<const Character* const> characters, Span<const CrowdInstance> instances,
        SkinningPath path = SkinningPath::kAuto);

  int instance_count() const { return static_cast<int>(instances_.size()); }
  const CrowdInstance& instance(int i) const { return instances_[static_cast<size_t>(i)]; }
  const Character& character_of(int i) const { return *characters_[static_cast<size_t>(instances_[static_cast<size_t>(i)].character)]; }

  // Poses every instance at its own clip time (offset + speed * time_s,
  // looped) and skins it. Returns false if a job failed to validate.
  bool Update(float time_s, WorkerPool& pool);

  Span<const SkinnedVertex> skinned(int i) const;
  Span<const Float4x4> palette(int i) const;
  size_t total_vertices() const { return total_vertices_; }

  // Wall time of the last Update's two phases.
  double animation_ms() const { return animation_ms_; }  // sampling, local-to-model, palette
  double skinning_ms() const { return skinning_ms_; }

 private:
  struct Slot {
    size_t joint_offset = 0, track_offset = 0, vertex_offset = 0;
  };
  bool Animate(size_t i, float time_s);
  bool Skin(size_t i);

  std::vector<const Character*> characters_;
  std::vector<CrowdInstance> instances_;
  std::vector<Slot> slots_;
  SkinningPath path_;
  std::vector<Transform> locals_;
  std::vector<Float4x4> models_, palettes_;
  std::vector<uint32_t> cursors_;
  std::vector<SkinnedVertex> skinned_;
  size_t total_vertices_ = 0;
  double animation_ms_ = 0, skinning_ms_ = 0;
  std::atomic<bool> failed_{false};
};

}  // namespace rigcook::runtime
