#!/usr/bin/env bash
# The computational-mesh table on surfaces that no setting was tuned on: twelve organs of the frog
# label map (../shared/data/volumes/vtkdata_frog), each its own surface (the label's largest
# component, smoothed with the defaults), through the chain the pipeline runs (geometric mesh at
# the default 30° normal cone, geometric metric at ε/2 with corner proximity, remesh at ε), at
# ε = 0.1% and 0.5% of the bounding-box diagonal, isotropic and anisotropic: 48 rows.
#
# usage: bench/frog_organs.sh [BUILD_DIRECTORY] [LABEL...]
#   BUILD_DIRECTORY defaults to build; the labels to 2 3 4 5 6 7 8 9 11 12 13 15.
# SIMPLIFY_NORMAL_ANGLE and SIMPLIFY_MIN_QUALITY in the environment reach remesh_table (the geometric
# mesh's θ and quality floor).
# Prints the remesh_table rows per setting, then one summary line per setting: rows whose worst
# triangle is below issue 5's 0.3, rows under 95% unit edges, the lowest worst triangle.
set -euo pipefail
repository_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build_directory="${1:-build}"
shift || true
[[ "$build_directory" = /* ]] || build_directory="$repository_root/$build_directory"
table="$build_directory/bench/remesh_table"
volume="$repository_root/../shared/data/volumes/vtkdata_frog/frogtissue.mhd"
if [[ ! -x "$table" ]]; then
  echo "frog_organs.sh: $table is missing; build the target remesh_table first" >&2
  exit 1
fi
if [[ ! -f "$volume" ]]; then
  echo "frog_organs.sh: the frog label map $volume is missing" >&2
  exit 1
fi
labels=("$@")
[[ ${#labels[@]} -gt 0 ]] || labels=(2 3 4 5 6 7 8 9 11 12 13 15)
inputs=()
for label in "${labels[@]}"; do inputs+=("$volume#$label"); done

for anisotropic in 0 1; do
  for relative in 0.001 0.005; do
    echo "## anisotropic=$anisotropic epsilon=$relative"
    rows=$(ANISOTROPIC=$anisotropic CORNER_PROXIMITY=1 METRIC_FACTOR=0.5 "$table" "$relative" "${inputs[@]}" 2>/dev/null)
    echo "$rows"
    # The rows' fields split at '|': 9 is Q min, 11 the unit edges.
    echo "$rows" | awk -F'|' -v setting="anisotropic=$anisotropic epsilon=$relative" '
      $2 ~ /#/ && $3 ~ /failed/ { failed++; next }
      $2 ~ /#/ { rows++; q = $9 + 0; unit = $11 + 0;
                 if (q < 0.3) below++; if (unit < 95.0) short++; if (worst == "" || q < worst) worst = q }
      END { printf "summary %s: %d rows, %d failed, %d with a triangle below 0.3, %d under 95%% unit edges, worst triangle %.3f\n",
                   setting, rows, failed, below, short, worst }'
  done
done
