#!/usr/bin/env bash
# The demo: builds rigcook (installing what is missing), generates a skinned,
# animated test character, cooks it into a Draco-compressed GLB, then clones a
# procedural reference character's rig onto static body variants, prints the
# summaries and checks every output with the Khronos glTF-Validator.
# Output: out/demo/.
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "${repo_root}"

demo_dir="out/demo"
source_character="${demo_dir}/character.gltf"
cooked_character="${demo_dir}/character.glb"
rigcook_cli="build/bin/rigcook"
make_character="build/bin/rigcook-make-character"
make_humanoids="build/bin/rigcook-make-humanoids"
humanoid_dir="${demo_dir}/humanoids"
variants=(heavy child long_arms)

log() { printf '\ndemo: %s\n' "$*"; }

fail() {
  printf '\ndemo: FAILED: %s\n' "$*" >&2
  exit 1
}

# Runs one step; on failure names the step, the command and its exit status.
run_step() {
  local description="$1"
  shift
  log "${description}"
  echo "+ $*"
  local status=0
  "$@" || status=$?
  if [[ ${status} -ne 0 ]]; then
    fail "${description} (exit status ${status}): $*"
  fi
}

require_file() {
  [[ -s "$1" ]] || fail "$2 did not write $1"
}

run_step "building rigcook" bash scripts/build.sh
for tool in "${rigcook_cli}" "${make_character}" "${make_humanoids}"; do
  [[ -x "${tool}" ]] || fail "the build finished but ${tool} is missing"
done

rm -rf "${demo_dir}"
mkdir -p "${demo_dir}"

run_step "generating a skinned, animated test character" \
  "${make_character}" "${source_character}"
require_file "${source_character}" "${make_character}"

run_step "cooking it into a Draco-compressed GLB" \
  "${rigcook_cli}" convert "${source_character}" "${cooked_character}"
require_file "${cooked_character}" "rigcook convert"

run_step "inspecting the cooked file" "${rigcook_cli}" inspect "${cooked_character}"

run_step "validating the cooked file with the Khronos glTF-Validator" \
  node scripts/validate_gltf.mjs "${cooked_character}"

run_step "generating a rigged reference humanoid and static body variants" \
  "${make_humanoids}" "${humanoid_dir}" --variants "$(IFS=,; echo "${variants[*]}")"
cloned=()
for variant in "${variants[@]}"; do
  output="${demo_dir}/${variant}.glb"
  run_step "cloning the reference's rig onto ${variant}" \
    "${rigcook_cli}" clone --reference "${humanoid_dir}/reference.gltf" \
    --target "${humanoid_dir}/${variant}.obj" --out "${output}" --report "${demo_dir}/${variant}.report.json"
  require_file "${output}" "rigcook clone"
  cloned+=("${output}")
done
run_step "inspecting a cloned character" "${rigcook_cli}" inspect "${cloned[0]}"
run_step "validating the cloned characters" node scripts/validate_gltf.mjs "${cloned[@]}"

log "done"
echo "  source character: ${repo_root}/${source_character}"
echo "  cooked character: ${repo_root}/${cooked_character}"
for output in "${cloned[@]}"; do
  echo "  cloned character: ${repo_root}/${output} (report: ${repo_root}/${output%.glb}.report.json)"
done
