#!/usr/bin/env bash
# Builds (scripts/build.sh), runs every test with ctest, then validates every
# .glb and .gltf file the tests wrote under build/test-output (with the
# outputs of converting every model of Debian's assimp-testmodels,
# scripts/check_collection.sh) with the Khronos
# glTF-Validator (scripts/validate_gltf.mjs) and loads and plays every skinned
# .glb in three.js in headless Chromium (scripts/check_threejs.mjs). Folders
# named "scratch" hold deliberately broken files and are not checked. Last, a
# short fuzz run of every parser (scripts/fuzz.sh, RIGCOOK_FUZZ_SECONDS per
# target, default 15; 0 skips it).
#
# Exit status is non-zero when the build fails, a test fails, a written file
# has validator errors or does not play in three.js, or the tests wrote no .glb
# at all. The last line is
#   test.sh: N passed, M failed[, K skipped]
# counting ctest's tests plus one per validated file, one per skinned .glb
# played in three.js and one per fuzz target that found nothing (and one
# failure each for a failed build or a missing .glb).
#   RIGCOOK_JOBS  parallel build and test jobs (default 2)
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "${repo_root}"

build_dir="build"
test_output_dir="${build_dir}/test-output"
junit_report="${repo_root}/${build_dir}/ctest-junit.xml"
ctest_log="${repo_root}/${build_dir}/ctest.log"
jobs="${RIGCOOK_JOBS:-2}"

passed=0
failed=0
skipped=0

finish() {
  local summary="test.sh: ${passed} passed, ${failed} failed"
  if [[ ${skipped} -gt 0 ]]; then
    summary+=", ${skipped} skipped"
  fi
  echo "${summary}"
  if [[ ${failed} -gt 0 ]]; then
    exit 1
  fi
  exit 0
}

# Prints the integer value of attribute $1 on the <testsuite> element of $2.
junit_count() {
  sed -n "/<testsuite/,/>/ s/.*[[:space:]]$1=\"\([0-9][0-9]*\)\".*/\1/p" "$2" | head -n 1 || true
}

run_build() {
  if ! bash scripts/build.sh; then
    echo "test.sh: error: the build failed; no test was run" >&2
    failed=$((failed + 1))
    finish
  fi
}

run_ctest() {
  rm -rf "${test_output_dir}" "${junit_report}"
  mkdir -p "${test_output_dir}"

  local ctest_status=0
  ctest --test-dir "${build_dir}" --output-on-failure --no-tests=error -j"${jobs}" \
    --output-junit "${junit_report}" 2>&1 | tee "${ctest_log}" || ctest_status=$?

  if [[ -f "${junit_report}" ]]; then
    local total failures disabled not_run
    total="$(junit_count tests "${junit_report}")"
    failures="$(junit_count failures "${junit_report}")"
    disabled="$(junit_count disabled "${junit_report}")"
    not_run="$(junit_count skipped "${junit_report}")"
    skipped=$(( ${not_run:-0} + ${disabled:-0} ))
    failed=$(( failed + ${failures:-0} ))
    passed=$(( passed + ${total:-0} - ${failures:-0} - skipped ))
  else
    local summary_line
    summary_line="$(grep -E '[0-9]+ tests failed out of [0-9]+' "${ctest_log}" | tail -n 1 || true)"
    if [[ "${summary_line}" =~ ([0-9]+)\ tests\ failed\ out\ of\ ([0-9]+) ]]; then
      failed=$(( failed + BASH_REMATCH[1] ))
      passed=$(( passed + BASH_REMATCH[2] - BASH_REMATCH[1] ))
    fi
  fi

  if [[ ${ctest_status} -ne 0 ]]; then
    echo "test.sh: error: ctest failed (exit status ${ctest_status})" >&2
    # A ctest failure that no count shows (a crash, no tests found) still fails.
    if [[ ${failed} -eq 0 ]]; then
      failed=1
    fi
  fi
}

validate_written_files() {
  local files=()
  local file
  while IFS= read -r -d '' file; do
    files+=("${file}")
  done < <(find "${test_output_dir}" -type d -name scratch -prune -o \
             -type f \( -name '*.glb' -o -name '*.gltf' \) -print0 | sort -z)

  local glb_count=0
  for file in "${files[@]}"; do
    if [[ "${file}" == *.glb ]]; then
      glb_count=$((glb_count + 1))
    fi
  done
  if [[ ${glb_count} -eq 0 ]]; then
    echo "test.sh: error: the tests wrote no .glb under ${test_output_dir};" \
      "they are expected to write their outputs there for validation" >&2
    failed=$((failed + 1))
  fi
  if [[ ${#files[@]} -eq 0 ]]; then
    return
  fi

  echo "test.sh: validating ${#files[@]} glTF files written by the tests"
  local validator_output validator_status=0
  validator_output="$(node scripts/validate_gltf.mjs "${files[@]}")" || validator_status=$?
  if [[ -n "${validator_output}" ]]; then
    printf '%s\n' "${validator_output}"
  fi

  local valid_files
  valid_files="$(grep -cE '^[^ ].*: 0 errors, [0-9]+ warnings, [0-9]+ infos, [0-9]+ hints$' \
    <<<"${validator_output}" || true)"
  passed=$(( passed + valid_files ))
  failed=$(( failed + ${#files[@]} - valid_files ))
  if [[ ${validator_status} -ne 0 ]]; then
    echo "test.sh: error: glTF validation failed (exit status ${validator_status})" >&2
    if [[ ${valid_files} -eq ${#files[@]} ]]; then
      failed=$((failed + 1))
    fi
  fi
}

# Every skinned .glb the tests cooked, in three.js (the output contract's
# outside client). Static files (convert's outputs) have no clip to play.
play_cooked_files_in_threejs() {
  local files=() file
  while IFS= read -r -d '' file; do
    if grep -q '"skins"' <(head -c 65536 "${file}" | tr -d '\000'); then
      files+=("${file}")
    fi
  done < <(find "${test_output_dir}" -type d -name scratch -prune -o -type f -name '*.glb' -print0 | sort -z)
  if [[ ${#files[@]} -eq 0 ]]; then
    echo "test.sh: error: the tests cooked no skinned .glb to play in three.js" >&2
    failed=$((failed + 1))
    return
  fi
  echo "test.sh: playing ${#files[@]} skinned .glb files in three.js"
  local output status=0
  output="$(node scripts/check_threejs.mjs "${files[@]}")" || status=$?
  printf '%s\n' "${output}"
  local played
  played="$(grep -c ': three.js: loads and plays: ' <<<"${output}" || true)"
  passed=$(( passed + played ))
  failed=$(( failed + ${#files[@]} - played ))
  if [[ ${status} -ne 0 && ${played} -eq ${#files[@]} ]]; then
    echo "test.sh: error: the three.js check failed (exit status ${status})" >&2
    failed=$((failed + 1))
  fi
}

# Every model of Debian's assimp-testmodels through `rigcook convert`: each
# converts or is refused with one error line, never a crash or a hang. The
# outputs land in the test output, so the next steps validate and play them.
convert_the_collection() {
  local status=0
  bash scripts/check_collection.sh "${test_output_dir}/assimp_collection" || status=$?
  if [[ ${status} -eq 0 ]]; then
    passed=$((passed + 1))
  else
    echo "test.sh: error: a file of the collection broke the convert contract (exit status ${status})" >&2
    failed=$((failed + 1))
  fi
}

run_fuzzers() {
  local seconds="${RIGCOOK_FUZZ_SECONDS:-15}"
  if [[ "${seconds}" == "0" ]]; then
    echo "test.sh: fuzzing skipped (RIGCOOK_FUZZ_SECONDS=0)"
    return
  fi
  echo "test.sh: fuzzing every parser for ${seconds} s each"
  local output status=0
  output="$(bash scripts/fuzz.sh "${seconds}" 2>&1)" || status=$?
  printf '%s\n' "${output}"
  local clean
  clean="$(grep -cE '^fuzz_[a-z_]+ +[0-9]+ +[0-9]+ +0 +[0-9]+$' <<<"${output}" || true)"
  passed=$(( passed + clean ))
  if [[ ${status} -ne 0 ]]; then
    echo "test.sh: error: fuzzing found a crash or could not run (exit status ${status})" >&2
    failed=$(( failed + 1 ))
  fi
}

[[ "${jobs}" =~ ^[1-9][0-9]*$ ]] || {
  echo "test.sh: error: RIGCOOK_JOBS must be a positive integer, got '${jobs}'" >&2
  exit 2
}
run_build
run_ctest
convert_the_collection
validate_written_files
play_cooked_files_in_threejs
run_fuzzers
finish
