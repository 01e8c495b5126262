#!/usr/bin/env bash
# Converts every model file of Debian's assimp-testmodels collection (each
# file whose extension a reader plugin claims) with `rigcook convert`, and
# checks the contract for inputs nobody here prepared: each file either
# converts (exit 0, the output written) or is refused (exit 1, exactly one
# "rigcook: error:" line, no output left); never a crash, a hang (120 s) or
# anything in between. Outputs go to OUT_DIR (default
# build/test-output/assimp_collection) for test.sh to validate and play.
# Prints a table by folder (files, converted, refused) and the refusals'
# reasons by count.
#   scripts/check_collection.sh [OUT_DIR]   (RIGCOOK_CLI: another build's rigcook, e.g. an
#   AddressSanitizer build's build-asan/bin/rigcook)
# Exit status 1 when any file broke the contract; 0 (with a note) when the
# collection is not installed. The last line is
#   check_collection.sh: N files: C converted, R refused, F broke the contract
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
cd "${repo_root}"
models="${RIGCOOK_COLLECTION:-/usr/share/assimp/models}"
out_dir="${1:-build/test-output/assimp_collection}"
cli="${RIGCOOK_CLI:-build/bin/rigcook}"  # another build's, e.g. build-asan/bin/rigcook
jobs="${RIGCOOK_JOBS:-2}"

if [[ ! -d "${models}" ]]; then
  echo "check_collection.sh: ${models} is absent (Debian's assimp-testmodels; scripts/setup.sh installs it); skipping"
  exit 0
fi
[[ -x "${cli}" ]] || { echo "check_collection.sh: error: ${cli} is missing; run scripts/build.sh" >&2; exit 1; }

# The extensions the reader plugins claim, lower case.
mapfile -t extensions < <("${cli}" plugins | awk '$3 ~ /reader/ { for (i = 4; i <= NF; ++i) if ($i ~ /^\./) print $i }')
rm -rf "${out_dir}"
mkdir -p "${out_dir}"
list="$(mktemp)"
results="$(mktemp)"
trap 'rm -f "${list}" "${results}"' EXIT
while IFS= read -r -d '' file; do
  name="${file##*/}"
  lower="$(tr '[:upper:]' '[:lower:]' <<<"${name}")"
  for extension in "${extensions[@]}"; do
    if [[ "${lower}" == *"${extension}" ]]; then
      printf '%s\0' "${file#"${models}"/}" >>"${list}"
      break
    fi
  done
done < <(find "${models}" -type f -print0 | sort -z)

convert_one() {  # relative path; prints: status TAB folder TAB file TAB reason
  local file="$1" output status=0 errors lines
  output="${out_dir}/$(tr '/ ' '__' <<<"${file}").glb"
  errors="$(timeout 120 "${cli}" -q convert "${models}/${file}" "${output}" 2>&1 >/dev/null)" || status=$?
  lines="$(grep -c '^rigcook: error: ' <<<"${errors}" || true)"
  local folder="${file%%/*}" verdict reason=""
  if [[ ${status} -eq 0 && -f "${output}" ]]; then
    verdict="converted"
  elif [[ ${status} -eq 1 && ${lines} -eq 1 && ! -e "${output}" ]]; then
    verdict="refused"
    reason="$(grep '^rigcook: error: ' <<<"${errors}" | sed -e 's/^rigcook: error: //' -e "s|${models}/[^:]*: ||" \
      -e 's/Assimp cannot read it: //' | cut -c1-80)"
  else
    verdict="broken"
    reason="exit status ${status}, ${lines} error lines, output $([[ -e "${output}" ]] && echo left || echo absent)"
  fi
  printf '%s\t%s\t%s\t%s\n' "${verdict}" "${folder}" "${file}" "${reason}"
}
export -f convert_one
export models out_dir cli
xargs -0 -P "${jobs}" -I{} bash -c 'convert_one "$@"' _ {} <"${list}" | sort -t$'\t' -k3 >"${results}"

printf '%-14s %6s %10s %8s\n' folder files converted refused
awk -F'\t' '{ n[$2]++; if ($1 == "converted") c[$2]++; if ($1 == "refused") r[$2]++ }
  END { for (f in n) printf "%-14s %6d %10d %8d\n", f, n[f], c[f], r[f] }' "${results}" | sort
echo "refusals by reason:"
awk -F'\t' '$1 == "refused" { print $4 }' "${results}" | sort | uniq -c | sort -rn | sed 's/^/  /'
broken="$(awk -F'\t' '$1 == "broken"' "${results}")"
if [[ -n "${broken}" ]]; then
  echo "check_collection.sh: files that broke the contract:" >&2
  awk -F'\t' '{ printf "  %s: %s\n", $3, $4 }' <<<"${broken}" >&2
fi
total="$(wc -l <"${results}")"
converted="$(grep -c '^converted' "${results}" || true)"
refused="$(grep -c '^refused' "${results}" || true)"
broke="$(grep -c '^broken' "${results}" || true)"
echo "check_collection.sh: ${total} files: ${converted} converted, ${refused} refused, ${broke} broke the contract"
[[ ${broke} -eq 0 ]]
