#!/usr/bin/env bash
# Installs what building, testing and the demo need on Debian 12: the Debian
# packages below (chromium runs three.js, the outside client cooked files are
# checked with), and three pinned npm packages in tools/: the Khronos glTF
# validator, three.js (also served by the landmark editor) and puppeteer-core
# (the editor's browser test drives Chromium with it).
# Idempotent: when everything is present it only checks, in about a second.
#   --bench   also the other encoders the size benchmark (rigcook_bench_size)
#             compares with: Debian's draco tools, and gltfpack and
#             gltf-transform from npm into tools/encoders
set -euo pipefail

repo_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"

apt_packages=(
  build-essential cmake pkg-config git nodejs npm
  libtinygltf-dev libdraco-dev libeigen3-dev libopenmesh-dev nlohmann-json3-dev
  libstb-dev libtinyobjloader-dev libcli11-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  libnanoflann-dev libtbb-dev libmeshoptimizer-dev libembree-dev libssl-dev
  libglfw3-dev libepoxy-dev libpng-dev libegl-dev libgl-dev libegl-mesa0 libgl1-mesa-dri
  chromium clang libclang-rt-14-dev
  libassimp-dev assimp-testmodels libcpp-httplib-dev
)

validator_package="gltf-validator"
validator_version="2.0.0-dev.3.10"
validator_prefix="${repo_root}/tools/gltf-validator"
threejs_version="0.171.0"
threejs_prefix="${repo_root}/tools/threejs"

log() { printf 'setup: %s\n' "$*"; }
die() { printf 'setup: error: %s\n' "$*" >&2; exit 1; }

# Runs a command as root: directly when we are root, through sudo otherwise.
as_root() {
  if [[ "$(id -u)" -eq 0 ]]; then
    "$@"
  elif command -v sudo >/dev/null 2>&1; then
    sudo "$@"
  else
    die "need root to run '$*' (not root, and sudo is not installed)"
  fi
}

# A package counts as present when dpkg has it installed. Node.js and npm also
# count as present when their commands are on PATH: a Node.js build from outside
# Debian ships npm inside its nodejs package and conflicts with Debian's npm.
package_present() {
  local package="$1"
  case "${package}" in
    nodejs) command -v node >/dev/null 2>&1 && return 0 ;;
    npm) command -v npm >/dev/null 2>&1 && return 0 ;;
  esac
  [[ "$(dpkg-query -W -f='${Status}' "${package}" 2>/dev/null || true)" == "install ok installed" ]]
}

# True when apt knows an installable version of the package.
package_available() {
  local candidate
  candidate="$(apt-cache policy "$1" 2>/dev/null | awk '/Candidate:/ { print $2 }')"
  [[ -n "${candidate}" && "${candidate}" != "(none)" ]]
}

install_apt_packages() {
  local missing=() package
  for package in "${apt_packages[@]}"; do
    package_present "${package}" || missing+=("${package}")
  done
  if [[ ${#missing[@]} -eq 0 ]]; then
    log "all dependencies present"
    return
  fi

  log "installing ${#missing[@]} apt packages: ${missing[*]}"
  as_root apt-get update
  local installable=()
  for package in "${missing[@]}"; do
    if package_available "${package}"; then
      installable+=("${package}")
    else
      log "warning: apt has no package named ${package}; skipping it"
    fi
  done
  if [[ ${#installable[@]} -gt 0 ]]; then
    as_root env DEBIAN_FRONTEND=noninteractive \
      apt-get install -y --no-install-recommends "${installable[@]}"
  fi
}

# The version of npm package $2 installed under prefix $1, or nothing.
installed_npm_version() {
  local manifest="$1/node_modules/$2/package.json"
  [[ -f "${manifest}" ]] || return 0
  node -e 'process.stdout.write(String(require(process.argv[1]).version))' "${manifest}" 2>/dev/null || true
}

# Installs npm package $2 at version $3 under prefix $1 unless it is there.
install_npm_package() {
  local prefix="$1" package="$2" version="$3"
  command -v node >/dev/null 2>&1 || die "node is not on PATH after installing nodejs"
  command -v npm >/dev/null 2>&1 || die "npm is not on PATH after installing npm"
  if [[ "$(installed_npm_version "${prefix}" "${package}")" == "${version}" ]]; then
    log "${package}@${version} present in ${prefix#"${repo_root}/"}"
    return
  fi
  log "installing ${package}@${version} into ${prefix#"${repo_root}/"}"
  mkdir -p "${prefix}"
  npm install --prefix "${prefix}" --no-audit --no-fund "${package}@${version}"
  [[ "$(installed_npm_version "${prefix}" "${package}")" == "${version}" ]] ||
    die "npm finished but ${package}@${version} is not in ${prefix}/node_modules"
}

with_bench_tools=0
for argument in "$@"; do
  case "${argument}" in
    --bench) with_bench_tools=1 ;;
    *) printf 'usage: %s [--bench]\n' "$0" >&2; exit 2 ;;
  esac
done
if [[ ${with_bench_tools} -eq 1 ]]; then apt_packages+=(draco); fi

install_apt_packages
install_npm_package "${validator_prefix}" "${validator_package}" "${validator_version}"
install_npm_package "${threejs_prefix}" three "${threejs_version}"
# The landmark editor's browser test drives Chromium through puppeteer-core.
install_npm_package "${repo_root}/tools/editor-test" puppeteer-core 24.10.0
if [[ ${with_bench_tools} -eq 1 ]]; then
  install_npm_package "${repo_root}/tools/encoders" gltfpack 1.3.0
  install_npm_package "${repo_root}/tools/encoders" @gltf-transform/cli 4.5.1
fi
