# Shared by demo.sh and test.sh: install what is missing, then configure and build (Release-grade, ccache).
set -euo pipefail
repository_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_directory="${ANATOMESH_BUILD_DIR:-$repository_root/build}"

bash "$repository_root/scripts/install_dependencies.sh"

export CCACHE_DIR="${CCACHE_DIR:-$HOME/.cache/ccache}"
# Paths relative to the clone, so that a second clone of the project reuses the cache.
export CCACHE_BASEDIR="${CCACHE_BASEDIR:-$repository_root}"
generator=()
if command -v ninja >/dev/null 2>&1; then generator=(-G Ninja); fi
if [ ! -f "$build_directory/CMakeCache.txt" ]; then
  cmake -S "$repository_root" -B "$build_directory" "${generator[@]}" -DCMAKE_BUILD_TYPE=RelWithDebInfo
fi
# Two jobs: CGAL translation units take ~2 GB each.
build_jobs="${ANATOMESH_BUILD_JOBS:-2}"
