#!/usr/bin/env bash
# Command 2 of the README: install, build everything, run the whole test suite with ctest.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
cmake --build "$build_directory" -j "$build_jobs"
cd "$build_directory"
ctest --output-on-failure -j 2 --timeout 900 "$@"
