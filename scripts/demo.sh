#!/usr/bin/env bash
# The demo: sets up and builds rigcook (installing what is missing); the build
# generates the sample's procedural reference character and six body variants
# and cooks each variant (rigcook_cook: the reference's rig cloned onto it,
# Draco-compressed skinned GLB). The demo then checks the cooked variants with
# the Khronos glTF-Validator and in three.js, renders a preview picture of each
# (out/demo/previews), and renders the crowd headless (rigcook-crowd through
# EGL): PNG frames and a contact sheet in out/demo/crowd.
#   RIGCOOK_DEMO_COUNT   crowd instances (default 200)
#   RIGCOOK_DEMO_FRAMES  frames to render (default 8)
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "${repo_root}"

demo_dir="out/demo"
crowd_dir="${demo_dir}/crowd"
cooked_dir="build/sample_project/cooked"
crowd="build/bin/rigcook-crowd"
rigcook_cli="build/bin/rigcook"
count="${RIGCOOK_DEMO_COUNT:-200}"
frames="${RIGCOOK_DEMO_FRAMES:-8}"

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

run_step "setting up and building rigcook (the build cooks the sample's variants)" bash scripts/build.sh
for tool in "${rigcook_cli}" "${crowd}"; do
  [[ -x "${tool}" ]] || fail "the build finished but ${tool} is missing"
done
cooked=()
while IFS= read -r -d '' file; do cooked+=("${file}"); done < <(find "${cooked_dir}" -name '*.glb' -print0 | sort -z)
[[ ${#cooked[@]} -gt 0 ]] || fail "the build cooked nothing into ${cooked_dir}"

run_step "inspecting a cooked variant" "${rigcook_cli}" inspect "${cooked[0]}"
run_step "validating the ${#cooked[@]} cooked variants with the Khronos glTF-Validator" \
  node scripts/validate_gltf.mjs "${cooked[@]}"
run_step "loading and playing them in three.js (headless Chromium)" node scripts/check_threejs.mjs "${cooked[@]}"

preview_dir="${demo_dir}/previews"
rm -rf "${preview_dir}"
mkdir -p "${preview_dir}"
log "rendering a preview of each cooked variant (bind pose and skeleton, weight heat map, walk frames)"
for file in "${cooked[@]}"; do
  name="$(basename "${file}" .glb)"
  echo "+ ${rigcook_cli} preview ${file} --png ${preview_dir}/${name}.png"
  "${rigcook_cli}" preview "${file}" --png "${preview_dir}/${name}.png" || fail "rigcook preview ${file}"
done

rm -rf "${crowd_dir}"
run_step "rendering a crowd of ${count} headless, ${frames} frames" \
  "${crowd}" --headless --count "${count}" --frames "${frames}" --out "${crowd_dir}"
[[ -s "${crowd_dir}/contact_sheet.png" ]] || fail "rigcook-crowd did not write ${crowd_dir}/contact_sheet.png"

log "done"
for file in "${cooked[@]}"; do
  echo "  cooked variant: ${repo_root}/${file} (report: ${repo_root}/${file%.glb}.report.json)"
done
echo "  previews:       ${repo_root}/${preview_dir}/*.png"
echo "  crowd frames:   ${repo_root}/${crowd_dir}/frame_*.png"
echo "  contact sheet:  ${repo_root}/${crowd_dir}/contact_sheet.png"
