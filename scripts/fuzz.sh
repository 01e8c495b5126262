#!/usr/bin/env bash
# Fuzzes every parser of untrusted bytes with libFuzzer (clang, ASan + UBSan):
# the glTF/GLB reader, the OBJ reader, the Assimp reader, landmarks files, cook
# manifests and the runtime's cooked-file loader. Builds them in build-fuzz/,
# seeds each from the files the tests and the sample build wrote (build/; the
# Assimp reader from Debian's assimp-testmodels), runs each for SECONDS
# (default 30), and prints executions and crashes per target.
#   scripts/fuzz.sh [SECONDS]
# Exit status is non-zero when a target crashed, leaked, ran out of memory or
# took longer than the timeout (20 s) on one input; its input is kept in
# build-fuzz/crashes/TARGET/. Inputs slower than 10 s but within the timeout
# are listed as slow (libFuzzer's slow-unit-* files) without failing. The last line is
#   fuzz.sh: N targets, M crashed
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "${repo_root}"
seconds="${1:-30}"
jobs="${RIGCOOK_JOBS:-2}"
[[ "${seconds}" =~ ^[1-9][0-9]*$ ]] || { echo "fuzz.sh: error: SECONDS must be a positive integer" >&2; exit 2; }
command -v clang++ >/dev/null 2>&1 || { echo "fuzz.sh: error: clang++ is missing; run scripts/setup.sh" >&2; exit 1; }

echo "fuzz.sh: building the fuzz targets in build-fuzz/"
CC=clang CXX=clang++ cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DRIGCOOK_FUZZ=ON \
  -DRIGCOOK_BUILD_TESTS=OFF -DRIGCOOK_BUILD_BENCHMARKS=OFF -DRIGCOOK_BUILD_SAMPLE=OFF >/dev/null
cmake --build build-fuzz -j"${jobs}" --target rigcook_fuzzers >/dev/null

# Seeds: what the tests and the sample wrote (at most 200 per target), plus a
# few small hand-written documents.
seed_dir="build-fuzz/seeds"
rm -rf "${seed_dir}"
mkdir -p "${seed_dir}"/{fuzz_gltf_reader,fuzz_obj_reader,fuzz_assimp_reader,fuzz_landmarks,fuzz_manifest,fuzz_runtime_loader}
copy_seeds() {  # target, then find arguments
  local target="$1" count=0 file
  shift
  while IFS= read -r -d '' file; do
    [[ $(stat -c %s "${file}") -le 1048576 ]] || continue
    cp "${file}" "${seed_dir}/${target}/seed_${count}"
    count=$((count + 1))
    [[ ${count} -lt 200 ]] || break
  done < <(find build -path build/_deps -prune -o "$@" -print0 2>/dev/null | sort -z)
}
copy_seeds fuzz_gltf_reader -type f \( -name '*.glb' -o -name '*.gltf' \)
copy_seeds fuzz_runtime_loader -type f -name '*.glb'
copy_seeds fuzz_obj_reader -type f -name '*.obj'
copy_seeds fuzz_landmarks -type f -name '*.landmarks.json'
copy_seeds fuzz_manifest -type f -name 'manifest.json'
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' >"${seed_dir}/fuzz_obj_reader/triangle.obj"
# The Assimp reader: the collection's small model files, when it is installed.
count=0
while IFS= read -r -d '' file; do
  case "${file,,}" in
    *.fbx|*.dae|*.x|*.blend|*.3ds|*.b3d|*.ms3d|*.smd|*.md5mesh|*.ply|*.stl|*.off|*.ase|*.lwo|*.ac|*.ogex|*.obj) ;;
    *) continue ;;
  esac
  [[ $(stat -c %s "${file}") -le 262144 ]] || continue
  cp "${file}" "${seed_dir}/fuzz_assimp_reader/seed_${count}"
  count=$((count + 1))
  [[ ${count} -lt 200 ]] || break
done < <(find /usr/share/assimp/models -type f -print0 2>/dev/null | sort -z)
printf 'OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n' >"${seed_dir}/fuzz_assimp_reader/triangle.off"
printf '{"landmarks": [{"name": "a", "position": [0, 1, 2]}], "cuts": [["a", "a"]]}' >"${seed_dir}/fuzz_landmarks/small.json"
printf '{"reference": {"asset": "r.glb"}, "variants": [{"name": "v", "asset": "v.obj"}], "output_dir": "out", "options": {"draco": {"position_bits": 12}}}' \
  >"${seed_dir}/fuzz_manifest/small.json"

targets=(fuzz_gltf_reader fuzz_obj_reader fuzz_assimp_reader fuzz_landmarks fuzz_manifest fuzz_runtime_loader)
crashed=0
printf '%-22s %12s %10s %8s %6s\n' target executions "exec/s" crashes slow
for target in "${targets[@]}"; do
  corpus="build-fuzz/corpus/${target}"
  crashes="build-fuzz/crashes/${target}"
  mkdir -p "${corpus}" "${crashes}"
  log="build-fuzz/${target}.log"
  status=0
  "build-fuzz/fuzz/${target}" -max_total_time="${seconds}" -timeout=20 -rss_limit_mb=4096 -max_len=1048576 \
    -print_final_stats=1 -artifact_prefix="${crashes}/" "${corpus}" "${seed_dir}/${target}" >"${log}" 2>&1 || status=$?
  executions="$(sed -n 's/^stat::number_of_executed_units: *//p' "${log}" | tail -n 1)"
  per_second="$(sed -n 's/^stat::average_exec_per_sec: *//p' "${log}" | tail -n 1)"
  found="$(find "${crashes}" -type f ! -name 'slow-unit-*' | wc -l)"
  slow="$(find "${crashes}" -type f -name 'slow-unit-*' | wc -l)"
  printf '%-22s %12s %10s %8s %6s\n' "${target}" "${executions:-?}" "${per_second:-?}" "${found}" "${slow}"
  if [[ ${slow} -gt 0 ]]; then
    echo "fuzz.sh: ${target}: ${slow} input(s) took over 10 s (kept in ${crashes}/slow-unit-*):" >&2
    grep -A1 '^Slowest unit' "${log}" >&2 || true
  fi
  if [[ ${status} -ne 0 || ${found} -gt 0 ]]; then
    crashed=$((crashed + 1))
    echo "fuzz.sh: ${target} failed (exit status ${status}); the end of ${log}:" >&2
    tail -n 30 "${log}" >&2
  fi
done
echo "fuzz.sh: ${#targets[@]} targets, ${crashed} crashed"
[[ ${crashed} -eq 0 ]]
