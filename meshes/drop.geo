// drop.geo -- the droplet of the paper at rest: a hemispherical cap of radius 1
// centred at the origin (z >= 0) closed by the flat disc z = 0 that wets the
// sheet.  Physical surface 1 = liquid-gas cap, 2 = wetted base; the contact
// line (the circle z = 0, r = 1) is one curve shared by both, so both carry
// the same vertices there.
//
// Orientation: every curve loop runs counter-clockwise seen from outside the
// droplet, so gmsh's triangles come out with outward normals on the cap and
// the base alike (the reader checks this; see src/msh_read.c).
//
// Size: 8 segments on each quarter arc (32 on the contact line) and interior
// size lc; lc = 0.202 gives the paper's coarse mesh, 306 vertices /
// 608 triangles (the paper's 307 counts gmsh's unused centre point too).
// nref uniform refinements split every triangle in four and put the new
// vertices on the sphere: nref = 1 gives the paper's fine mesh, 1218 / 2432.
//   gmsh drop.geo -save -setnumber nref 1 -format msh22 -o drop_fine.msh

DefineConstant[ lc = {0.202, Name "Parameters/interior size"},
                nseg = {8, Name "Parameters/segments per quarter arc"},
                nref = {0, Name "Parameters/refinements"} ];

Point(1) = {0, 0, 0, lc};   // sphere centre, only used to define the arcs
Point(2) = {1, 0, 0, lc};
Point(3) = {0, 1, 0, lc};
Point(4) = {-1, 0, 0, lc};
Point(5) = {0, -1, 0, lc};
Point(6) = {0, 0, 1, lc};   // apex

// contact line, counter-clockwise seen from +z
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Circle(3) = {4, 1, 5};
Circle(4) = {5, 1, 2};
// meridians from the contact line to the apex
Circle(5) = {2, 1, 6};
Circle(6) = {3, 1, 6};
Circle(7) = {4, 1, 6};
Circle(8) = {5, 1, 6};

// four quarter caps, each loop counter-clockwise seen from outside
Curve Loop(1) = {1, 6, -5};
Curve Loop(2) = {2, 7, -6};
Curve Loop(3) = {3, 8, -7};
Curve Loop(4) = {4, 5, -8};
For s In {1:4}
  Surface(s) = {s} In Sphere{1};
EndFor
// base: the contact line run clockwise seen from +z, i.e. counter-clockwise
// seen from below, so its normal is -z (outward)
Curve Loop(5) = {-4, -3, -2, -1};
Plane Surface(5) = {5};

Physical Surface("cap", 1) = {1:4};
Physical Surface("base", 2) = {5};

Transfinite Curve{1:8} = nseg + 1;
// a uniform interior size, independent of the point sizes
Mesh.CharacteristicLengthExtendFromBoundary = 0;
Mesh.CharacteristicLengthMax = lc;
Mesh.Algorithm = 6;   // frontal-Delaunay: near-equilateral triangles

Mesh 2;
If (nref > 0)
  For i In {1:nref}
    RefineMesh;
  EndFor
EndIf
