# Shared by scripts/demo and scripts/test: configure and build one tree.
# Usage: [OCTOARM_TARGETS="a b"] octoarm_build BUILD_DIR [cmake options...]
# (OCTOARM_TARGETS: build only those targets; default all.)

octoarm_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
# ccache hashes paths relative to the checkout, so clones share the cache.
export CCACHE_BASEDIR="$octoarm_root"

# The release tree that scripts/demo and scripts/test share. Its targets are
# compiled in batches of their sources (CMake's unity build): the headers
# every file includes (CLI11, nlohmann/json, Eigen, OpenCV) take 2-6 s to
# parse, so a fresh clone parses them a few times per library instead of
# once per file. The sanitizer tree compiles file by file, which keeps every
# source compiling on its own.
octoarm_release_tree=(build -DCMAKE_UNITY_BUILD=ON)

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
