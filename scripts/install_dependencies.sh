#!/usr/bin/env bash
# Installs every Debian package anatomesh needs to build, test and run.
# Idempotent: packages already present are skipped, so a second call takes seconds.
set -euo pipefail

packages=(
  build-essential cmake ninja-build ccache pkg-config git
  libinsighttoolkit5-dev libgdcm-tools
  libvtk9-dev
  libcgal-dev libgmp-dev libmpfr-dev
  libtet1.5-dev tetgen
  libeigen3-dev libyaml-cpp-dev libtbb-dev nlohmann-json3-dev libcli11-dev
  libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  zlib1g-dev
  # Independent readers the volume tests open our outputs with: OpenFOAM's checkMesh (polyMesh),
  # gmsh (.msh), meshio (.vtu, .mesh).  Measured: 15 s, 67 MB for openfoam + python3-meshio.
  openfoam gmsh python3-meshio
)

missing=()
for package in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$package" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$package")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install_dependencies: all ${#packages[@]} packages present"
  exit 0
fi

echo "install_dependencies: installing ${#missing[@]} packages: ${missing[*]}"
sudo_prefix=""
if [ "$(id -u)" -ne 0 ]; then sudo_prefix="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$sudo_prefix apt-get update -q
$sudo_prefix apt-get install -y -q --no-install-recommends "${missing[@]}"
