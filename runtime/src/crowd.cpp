// WorkerPool and Crowd (crowd.h).
#include "rigcook/runtime/crowd.h"

#include <algorithm>
#include <chrono>
#include <cmath>

namespace rigcook::runtime {

WorkerPool::WorkerPool(int thread_count) {
  for (int t = 1; t < thread_count; ++t) workers_.emplace_back([this] { WorkerLoop(); });
}

WorkerPool::~WorkerPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  start_.notify_all();
  for (std::thread& worker : workers_) worker.join();
}

void WorkerPool::RunChunks() {
  for (;;) {
    const size_t begin = next_.fetch_add(grain_, std::memory_order_relaxed);
    if (begin >= count_) return;
    body_(context_, begin, std::min(count_, begin + grain_));
  }
}

void WorkerPool::WorkerLoop() {
  uint64_t seen = 0;
  for (;;) {
    {
      std::unique_lock<std::mutex> lock(mutex_);
      start_.wait(lock, [&] { return stopping_ || generation_ != seen; });
      if (stopping_) return;
      seen = generation_;
    }
    RunChunks();
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (--busy_ == 0) done_.notify_one();
    }
  }
}

void WorkerPool::ParallelFor(size_t count, size_t grain, Body body, void* context) {
  if (count == 0) return;
  grain = std::max<size_t>(grain, 1);
  if (workers_.empty() || count <= grain) {
    body(context, 0, count);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    body_ = body;
    context_ = context;
    count_ = count;
    grain_ = grain;
    next_.store(0, std::memory_order_relaxed);
    busy_ = static_cast<int>(workers_.size());
    ++generation_;
  }
  start_.notify_all();
  RunChunks();
  std::unique_lock<std::mutex> lock(mutex_);
  done_.wait(lock, [&] { return busy_ == 0; });
}

Crowd::Crowd(Span<const Character* const> characters, Span<const CrowdInstance> instances, SkinningPath path)
    : characters_(characters.begin(), characters.end()), instances_(instances.begin(), instances.end()), path_(path) {
  size_t joints = 0, tracks = 0;
  for (CrowdInstance& instance : instances_) {
    instance.character = std::clamp(instance.character, 0, std::max(0, static_cast<int>(characters_.size()) - 1));
    const Character& character = *characters_[static_cast<size_t>(instance.character)];
    instance.clip = std::clamp(instance.clip, 0, std::max(0, static_cast<int>(character.animations.size()) - 1));
    Slot slot;
    slot.joint_offset = joints;
    slot.track_offset = tracks;
    slot.vertex_offset = total_vertices_;
    slots_.push_back(slot);
    joints += static_cast<size_t>(character.skeleton.joint_count());
    if (!character.animations.empty()) tracks += character.animations[static_cast<size_t>(instance.clip)].tracks().size();
    total_vertices_ += character.mesh.vertices().size();
  }
  locals_.resize(joints);
  models_.resize(joints);
  palettes_.resize(joints);
  cursors_.assign(tracks, 0);
  skinned_.resize(total_vertices_);
}

Span<const SkinnedVertex> Crowd::skinned(int i) const {
  const size_t index = static_cast<size_t>(i);
  return Span<const SkinnedVertex>(skinned_.data() + slots_[index].vertex_offset, character_of(i).mesh.vertices().size());
}

Span<const Float4x4> Crowd::palette(int i) const {
  const size_t index = static_cast<size_t>(i);
  return Span<const Float4x4>(palettes_.data() + slots_[index].joint_offset,
                              static_cast<size_t>(character_of(i).skeleton.joint_count()));
}

bool Crowd::Animate(size_t i, float time_s) {
  const CrowdInstance& instance = instances_[i];
  const Character& character = *characters_[static_cast<size_t>(instance.character)];
  const Slot& slot = slots_[i];
  const size_t joints = static_cast<size_t>(character.skeleton.joint_count());
  const Span<Transform> locals(locals_.data() + slot.joint_offset, joints);
  const Span<Float4x4> models(models_.data() + slot.joint_offset, joints);
  if (character.animations.empty()) {
    std::copy(character.skeleton.rest_pose().begin(), character.skeleton.rest_pose().end(), locals.begin());
  } else {
    const Animation& clip = character.animations[static_cast<size_t>(instance.clip)];
    float t = instance.time_offset_s + instance.speed * time_s;
    const float duration = clip.duration_s();
    t = duration > 0 ? t - duration * std::floor(t / duration) : 0.0f;
    SamplingJob sampling;
    sampling.animation = &clip;
    sampling.rest_pose = character.skeleton.rest_pose();
    sampling.context.cursors = Span<uint32_t>(cursors_.data() + slot.track_offset, clip.tracks().size());
    sampling.time_s = t;
    sampling.output = locals;
    if (!sampling.Run()) return false;
  }
  LocalToModelJob local_to_model;
  local_to_model.skeleton = &character.skeleton;
  local_to_model.locals = locals;
  local_to_model.root = instance.placement;
  local_to_model.models = models;
  if (!local_to_model.Run()) return false;
  SkinningPaletteJob palette;
  palette.models = models;
  palette.inverse_bind_matrices = character.mesh.inverse_bind_matrices();
  palette.palette = Span<Float4x4>(palettes_.data() + slot.joint_offset, joints);
  return palette.Run();
}

bool Crowd::Skin(size_t i) {
  const Character& character = *characters_[static_cast<size_t>(instances_[i].character)];
  const Slot& slot = slots_[i];
  SkinningJob skinning;
  skinning.palette = Span<const Float4x4>(palettes_.data() + slot.joint_offset,
                                          static_cast<size_t>(character.skeleton.joint_count()));
  skinning.vertices = character.mesh.vertices();
  skinning.output = Span<SkinnedVertex>(skinned_.data() + slot.vertex_offset, character.mesh.vertices().size());
  skinning.path = path_;
  return skinning.Run();
}

bool Crowd::Update(float time_s, WorkerPool& pool) {
  using Clock = std::chrono::steady_clock;
  failed_.store(false, std::memory_order_relaxed);
  const auto start = Clock::now();
  auto animate = [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      if (!Animate(i, time_s)) failed_.store(true, std::memory_order_relaxed);
    }
  };
  pool.ParallelFor(instances_.size(), 16, animate);
  const auto animated = Clock::now();
  auto skin = [&](size_t begin, size_t end) {
    for (size_t i = begin; i < end; ++i) {
      if (!Skin(i)) failed_.store(true, std::memory_order_relaxed);
    }
  };
  pool.ParallelFor(instances_.size(), 4, skin);
  const auto skinned = Clock::now();
  animation_ms_ = std::chrono::duration<double, std::milli>(animated - start).count();
  skinning_ms_ = std::chrono::duration<double, std::milli>(skinned - animated).count();
  return !failed_.load(std::memory_order_relaxed);
}

}  // namespace rigcook::runtime
