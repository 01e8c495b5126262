// read_obj.h: reads a Wavefront OBJ file into the scene model.
//
// Geometry only: v, vt, vn, f and usemtl lines. The result is one node and one
// mesh, both named after the file stem, with one triangle primitive per usemtl
// name in order of first use (faces before any usemtl form a primitive of their
// own, with no material) and one Material per name, whose JSON is just
// {"name": ...}. Positions are kept as stored.
//
// Safe on untrusted files: the file is read into memory once (at most option
// "max_input_bytes", default 2 GiB) and parsed from there, and no other file is
// ever opened (mtllib lines are ignored). Every index is range-checked and every
// number checked finite before it is used.
//
//   rigcook::plugin::Host host(rc_host_pointer);   // a null pointer drops reports
//   rigcook::StatusOr<rigcook::Scene> scene = rigcook::obj::ReadObj("crate.obj", {}, host);
//   if (!scene.ok()) std::cerr << scene.status().message() << "\n";
//
// Per primitive:
// - Polygons are fan-triangulated from their first corner; triangles with a
//   repeated vertex or no area, and faces of fewer than 3 corners, are dropped
//   (one warning gives the count).
// - Each distinct (v, vt, vn) triple becomes one vertex, in order of first
//   occurrence, so the same file always gives the same arrays. A vt or vn the
//   primitive does not keep is left out of the triple.
// - TEXCOORD_0 is kept when every corner has a vt, stored as (u, 1 - v) because
//   OBJ's V axis points up and glTF's down.
// - Normals come from vn, normalized, when every corner has a non-zero one;
//   otherwise they are computed, area-weighted, and one warning says so.
// - Vertices no triangle uses are not emitted (one warning gives the count).
//
// Errors (the message names the file and the object; faces, vertices, normals
// and texture coordinates are numbered from 1 in file order, as OBJ numbers them):
// NotFound / IoError for a missing or unreadable file; InvalidInput for a file
// over the size limit, an index out of range or 0, a non-finite number, or no
// non-degenerate face; InvalidArgument for a malformed max_input_bytes.
#pragma once

#include <string>

#include "rigcook/plugin_sdk.h"
#include "rigcook/scene.h"
#include "rigcook/status.h"

namespace rigcook::obj {

StatusOr<Scene> ReadObj(const std::string& path, const plugin::Options& options,
                        plugin::Host& host);

}  // namespace rigcook::obj
