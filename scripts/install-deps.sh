#!/bin/sh
# Install the Debian packages dropsheet needs, if any are missing.
# Usage: scripts/install-deps.sh [build|bench|meshes|fuzz|figures|all]
#   build   compiler, OpenMP-built OpenBLAS, LAPACKE, SuiteSparse CHOLMOD (make, make run, make test)
#   bench   + hyperfine, gnuplot (make bench, make figures)
#   meshes  + gmsh (make meshes; running never needs gmsh)
#   figures + python3-matplotlib, python3-numpy (make fig1 ... fig9, make figures)
set -eu
what=${1:-build}
pkgs="gcc make libopenblas-openmp-dev liblapacke-dev libsuitesparse-dev"
case "$what" in
  build) ;;
  bench) pkgs="$pkgs hyperfine gnuplot-nox" ;;
  meshes) pkgs="$pkgs gmsh" ;;
  fuzz) pkgs="$pkgs clang libclang-rt-14-dev" ;;
  figures) pkgs="$pkgs python3-matplotlib python3-numpy" ;;
  all) pkgs="$pkgs hyperfine gnuplot-nox gmsh python3-matplotlib python3-numpy" ;;
  *) echo "install-deps: unknown set '$what' (build|bench|meshes|fuzz|figures|all)" >&2; exit 2 ;;
esac
missing=""
for p in $pkgs; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed' || missing="$missing $p"
done
[ -z "$missing" ] && exit 0
if [ "$(id -u)" != 0 ]; then
  echo "install-deps: missing Debian packages:$missing (run as root or install them)" >&2
  exit 1
fi
echo "install-deps: installing$missing"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
# gmsh pulls in a GUI stack through its recommends; the mesher alone is enough.
apt-get install -y -qq --no-install-recommends $missing
