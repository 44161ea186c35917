// sheet.geo -- the elastic sheet of the paper: the square [-2,2]^2 at z = 0,
// physical surface 3.  The loop runs counter-clockwise seen from +z, so the
// triangles do too (normal +z).
//
// Size: 20 segments per side and interior size lc = 0.2 give 514 vertices /
// 946 triangles (the paper: 513 / 944; gmsh's frontal mesher does not hit the
// paper's count for any nearby lc).  nref = 1 splits every triangle in four:
// 1973 / 3784 (paper 1969 / 3776).
//   gmsh sheet.geo -save -setnumber nref 1 -format msh22 -o sheet_fine.msh

DefineConstant[ lc = {0.2, Name "Parameters/interior size"},
                nseg = {20, Name "Parameters/segments per side"},
                nref = {0, Name "Parameters/refinements"} ];

Point(1) = {-2, -2, 0, lc};
Point(2) = {2, -2, 0, lc};
Point(3) = {2, 2, 0, lc};
Point(4) = {-2, 2, 0, lc};
Line(1) = {1, 2};
Line(2) = {2, 3};
Line(3) = {3, 4};
Line(4) = {4, 1};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("sheet", 3) = {1};

Transfinite Curve{1:4} = nseg + 1;
Mesh.CharacteristicLengthExtendFromBoundary = 0;
Mesh.CharacteristicLengthMax = lc;
Mesh.Algorithm = 6;

Mesh 2;
If (nref > 0)
  For i In {1:nref}
    RefineMesh;
  EndFor
EndIf
