// rigcook/runtime/runtime.h: everything the runtime offers, in one include.
//
// The runtime plays files rigcook cooked: it loads them (character.h), poses
// them with jobs (jobs.h), skins them on the CPU (skinning_job.h) or hands the
// palette to a GPU skinning shader, and runs many at once (crowd.h). It links
// Draco and nothing of the cooker.
//
// One character, one clip, the whole chain, buffers allocated once:
//
//   #include "rigcook/runtime/runtime.h"
//   namespace rt = rigcook::runtime;
//
//   rt::Character hero;
//   const rt::LoadResult loaded = rt::LoadCharacterFile("cooked/heavy.glb", &hero);
//   if (!loaded.ok()) { std::fprintf(stderr, "%s\n", loaded.message.c_str()); return 1; }
//   const size_t joints = hero.skeleton.joint_count();
//   const rt::Animation& walk = hero.animations[0];
//   std::vector<rt::Transform> locals(joints);
//   std::vector<rt::Float4x4> models(joints), palette(joints);
//   std::vector<uint32_t> cursors(walk.tracks().size());
//   std::vector<rt::SkinnedVertex> skinned(hero.mesh.vertices().size());
//
//   for (float t = 0; t < walk.duration_s(); t += 1.0f / 60) {  // every frame: no allocation
//     rt::SamplingJob sampling{&walk, hero.skeleton.rest_pose(), {cursors}, t, locals};
//     rt::LocalToModelJob to_model;
//     to_model.skeleton = &hero.skeleton;
//     to_model.locals = locals;
//     to_model.models = models;
//     rt::SkinningPaletteJob palette_job{models, hero.mesh.inverse_bind_matrices(), palette};
//     rt::SkinningJob skinning{palette, hero.mesh.vertices(), skinned, rt::SkinningPath::kAuto};
//     if (!sampling.Run() || !to_model.Run() || !palette_job.Run() || !skinning.Run()) return 1;
//     // Upload `skinned` (16 bytes a vertex: position, GL_INT_2_10_10_10_REV normal) and draw
//     // hero.mesh.indices(); or upload `palette` and skin in a vertex shader instead.
//   }
#pragma once

#include "rigcook/runtime/character.h"
#include "rigcook/runtime/crowd.h"
#include "rigcook/runtime/jobs.h"
#include "rigcook/runtime/math.h"
#include "rigcook/runtime/skinning_job.h"
#include "rigcook/runtime/span.h"
