#!/usr/bin/env bash
# Command 1 of the README: install, build, and run the built-in bifurcation-aneurysm phantom end to
# end (label map -> surface -> smoothing -> geometric mesh -> computational mesh -> tetrahedra),
# writing anatomesh_output/ and report.json.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cmake --build "$build_directory" --target anatomesh -j "$build_jobs"
cd "$repository_root"
"$build_directory/pipeline/anatomesh" run "$@"
