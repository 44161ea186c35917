#!/bin/sh
# Regenerate every meshes/*.msh from its .geo source with gmsh (make meshes).
# Running dropsheet never needs gmsh: the generated files are committed.
# Output is gmsh ASCII 2.2.  Also writes the 4.1-format test fixture
# tests/data/drop_coarse_v41.msh (same mesh as drop_coarse.msh).
set -eu
here=$(cd "$(dirname "$0")" && pwd)
cd "$here"
command -v gmsh >/dev/null 2>&1 || { echo "generate.sh: gmsh not found (sh scripts/install-deps.sh meshes)" >&2; exit 1; }

# mesh GEO NREF OUT [FORMAT]: mesh GEO, refine NREF times, write OUT
mesh() {
  tmp="$4.tmp.msh"
  gmsh "$1" -save -setnumber nref "$2" -format "$3" -o "$tmp" -v 2 >/dev/null
  mv "$tmp" "$4"
  echo "generate.sh: $4"
}

mesh drop.geo 0 msh22 drop_coarse.msh
mesh drop.geo 1 msh22 drop_fine.msh
mesh sheet.geo 0 msh22 sheet_coarse.msh
mesh sheet.geo 1 msh22 sheet_fine.msh
mesh sphere.geo 0 msh22 sphere_1.msh
mesh sphere.geo 1 msh22 sphere_2.msh
mesh sphere.geo 2 msh22 sphere_3.msh
mesh drop.geo 0 msh41 ../tests/data/drop_coarse_v41.msh

# graded GEO HCL OUT [LCI [RING]]: the sheet graded toward the contact line,
# spacing HCL in the band (sheet_graded.geo), at most LCI inside it (default
# the far spacing 0.2); g1 .. g4 halve HCL from 0.1 to 0.0125, g1i .. g4i
# also cap the sheet under the base at the fine droplet's spacing 0.1
graded() {
  tmp="$3.tmp.msh"
  gmsh "$1" -save -setnumber hcl "$2" -setnumber lci "${4:-0.2}" -setnumber ring "${5:-0}" \
    -format msh22 -o "$tmp" -v 2 >/dev/null
  mv "$tmp" "$3"
  echo "generate.sh: $3"
}
graded sheet_graded.geo 0.1 sheet_g1.msh
graded sheet_graded.geo 0.05 sheet_g2.msh
graded sheet_graded.geo 0.025 sheet_g3.msh
graded sheet_graded.geo 0.0125 sheet_g4.msh
graded sheet_graded.geo 0.1 sheet_g1i.msh 0.1
graded sheet_graded.geo 0.05 sheet_g2i.msh 0.1
graded sheet_graded.geo 0.025 sheet_g3i.msh 0.1
graded sheet_graded.geo 0.0125 sheet_g4i.msh 0.1
# r1 .. r4: g1i .. g4i with a chain of edges on the circle r = 1 (the
# droplet's initial contact line), for --contact-transfer ring
graded sheet_graded.geo 0.1 sheet_r1.msh 0.1 1
graded sheet_graded.geo 0.05 sheet_r2.msh 0.1 1
graded sheet_graded.geo 0.025 sheet_r3.msh 0.1 1
graded sheet_graded.geo 0.0125 sheet_r4.msh 0.1 1
# r1f .. r4f: the same at most 0.05 under the base (half the fine droplet's
# spacing, so that its base's transfer is quadratic); r2f is the fine
# droplet's default sheet for the ring
graded sheet_graded.geo 0.1 sheet_r1f.msh 0.05 1
graded sheet_graded.geo 0.05 sheet_r2f.msh 0.05 1
graded sheet_graded.geo 0.025 sheet_r3f.msh 0.05 1
graded sheet_graded.geo 0.0125 sheet_r4f.msh 0.05 1
# disc sheets for --sheet-shape disc (3D model; issue 21): sheet_disc.geo
# with the grading of g2i, one file per radius, meshes/sheet_disc_R<R>.msh
disc() {
  tmp="$2.tmp.msh"
  gmsh sheet_disc.geo -save -setnumber R "$1" -setnumber hcl 0.05 -setnumber lci 0.1 \
    -format msh22 -o "$tmp" -v 2 >/dev/null
  mv "$tmp" "$2"
  echo "generate.sh: $2"
}
disc 2 sheet_disc_R2.msh
