# Shared by scripts/demo and scripts/test: configure and build one tree.
# Usage: [OCTOARM_TARGETS="a b"] octoarm_build BUILD_DIR [cmake options...]
# (OCTOARM_TARGETS: build only those targets; default all.)

octoarm_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# ccache hashes paths relative to the checkout, so clones share the cache.
export CCACHE_BASEDIR="$octoarm_root"

octoarm_build() {
  local dir="$1"
  shift
  local jobs
  jobs="$(nproc 2>/dev/null || echo 2)"
  cmake -S "$octoarm_root" -B "$octoarm_root/$dir" -G Ninja -DCMAKE_BUILD_TYPE=Release "$@" >/dev/null
  local targets=()
  for target in ${OCTOARM_TARGETS:-}; do targets+=(--target "$target"); done
  cmake --build "$octoarm_root/$dir" -j "$jobs" "${targets[@]}"
}
