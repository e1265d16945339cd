#!/bin/sh
# Installs the Debian 12 packages vkinterp needs to build, test and benchmark.
#
# On a developer's machine it installs only what is missing: when everything is present it only
# checks, in well under a second, and the packages keep the versions of the day they were
# installed. Under CI=true (or VKINTERP_SETUP_CURRENT=1) it does what a fresh machine does:
# reads today's package lists and brings every listed package to the version a fresh machine
# would get (installing or upgrading it), fails if one is still behind, and prints the versions
# of the Vulkan stack and the CPU (lavapipe allocates differently by CPU vendor). So a new point
# release of Mesa, the loader or the layers reaches CI before it reaches users.
set -eu

packages="build-essential cmake ninja-build pkg-config git
  libvulkan-dev mesa-vulkan-drivers vulkan-validationlayers vulkan-tools
  glslang-tools spirv-tools libglm-dev
  nlohmann-json3-dev libcli11-dev libfmt-dev libpng-dev libfreetype-dev fonts-dejavu-core
  libgtest-dev libgmock-dev libbenchmark-dev libboost-math-dev imagemagick
  clang-format clang libclang-rt-14-dev llvm
  python3-numpy python3-scipy python3-dev pybind11-dev python3-pytest python3-dask python3-distributed
  nodejs"

# From the npm registry, for the tests, at fixed versions, into $VKINTERP_NPM_DIR: colorjs.io,
# the CSS Color 4 editors' library (tests/css/colorjs_agreement.py), and the Khronos
# glTF-Validator (tests/mesh/mesh_outputs.py).
colorjs_version=0.7.1
gltf_validator_version=2.0.0-dev.3.10
npm_dir="${VKINTERP_NPM_DIR:-${XDG_CACHE_HOME:-$HOME/.cache}/vkinterp/npm}"

# npm: Debian packages it apart from nodejs (a nodejs from elsewhere may carry its own).
# The npm packages: installed unless those versions are there.
npm_packages_present() {
  grep -qs "\"version\": \"$colorjs_version\"" "$npm_dir/node_modules/colorjs.io/package.json" &&
    grep -qs "\"version\": \"$gltf_validator_version\"" "$npm_dir/node_modules/gltf-validator/package.json"
}
install_npm_packages() {
  if ! command -v npm >/dev/null 2>&1; then
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends npm
  fi
  if ! npm_packages_present; then
    echo "setup: installing colorjs.io $colorjs_version and gltf-validator $gltf_validator_version from the npm registry into $npm_dir"
    mkdir -p "$npm_dir"
    npm install --prefix "$npm_dir" --no-audit --no-fund --loglevel=error "colorjs.io@$colorjs_version" \
      "gltf-validator@$gltf_validator_version"
  fi
}

# The packages whose versions decide what the GPU tests see, printed under CI.
vulkan_stack="mesa-vulkan-drivers libvulkan1 libvulkan-dev vulkan-validationlayers glslang-tools
  spirv-tools libllvm15 clang-14 libclang-rt-14-dev"

current=0
if [ "${CI:-}" = true ] || [ "${VKINTERP_SETUP_CURRENT:-0}" = 1 ]; then current=1; fi

if [ "$(id -u)" -eq 0 ]; then sudo=""; else sudo="sudo"; fi

# The installed version of a package (the first, where it is installed for several architectures;
# a held package counts as installed), or nothing.
installed_version() {
  dpkg-query -W -f='${Status} ${Version}\n' "$1" 2>/dev/null | sed -n 's/^\(install\|hold\) ok installed //p' | head -n 1
}
candidate_version() { LC_ALL=C apt-cache policy "$1" | sed -n 's/^ *Candidate: //p'; }

if [ "$current" -eq 0 ]; then
  # One query for all: a package that is not installed prints no "installed" line.
  # shellcheck disable=SC2086
  present=$(dpkg-query -W -f='${Package} ${Status}\n' $packages 2>/dev/null | sed -n 's/ \(install\|hold\) ok installed$//p')
  missing=""
  for p in $packages; do
    if ! printf '%s\n' "$present" | grep -qx "$p"; then missing="$missing $p"; fi
  done
  if [ -z "$missing" ] && command -v npm >/dev/null 2>&1 && npm_packages_present; then
    echo "setup: all packages present"
    exit 0
  fi
  if [ -n "$missing" ]; then
    echo "setup: installing$missing"
    $sudo apt-get update -q
    # shellcheck disable=SC2086
    $sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends $missing
  fi
  install_npm_packages
  exit 0
fi

echo "setup: bringing every package to today's version (CI=${CI:-}, VKINTERP_SETUP_CURRENT=${VKINTERP_SETUP_CURRENT:-0})"
# Lists that could not be read would be compared against as if they were today's.
$sudo apt-get update -q --error-on=any
# Installing a package that is present upgrades it to the candidate, as a fresh machine gets it;
# the Vulkan stack's own libraries (LLVM for lavapipe) too, which a new Mesa may not require.
# shellcheck disable=SC2086
$sudo env DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends \
  -o Dpkg::Options::=--force-confold $packages $vulkan_stack

install_npm_packages

behind=""
for p in $packages $vulkan_stack; do
  have=$(installed_version "$p")
  want=$(candidate_version "$p")
  if [ "$have" != "$want" ]; then behind="$behind $p (installed ${have:-none}, candidate ${want:-none})"; fi
done

echo "setup: the Vulkan stack:"
for p in $vulkan_stack; do
  printf '  %-26s %s\n' "$p" "$(installed_version "$p" || true)"
done
echo "setup: cpu: $(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n 1) ($(nproc) cores)"

if [ -n "$behind" ]; then
  echo "setup: packages not at the version a fresh machine gets (held or pinned?):$behind" >&2
  exit 1
fi
