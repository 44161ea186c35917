// sphere.geo -- the unit sphere centred at the origin (free drop, and
// convergence tests of the geometry and of the boundary integrals).
// Physical surface 1 (all cap).  Eight octant patches, every curve loop
// counter-clockwise seen from outside, so the normals point outward.
//
// nref = 0, 1, 2 give sphere_1, sphere_2, sphere_3: 100 / 196, 394 / 784 and
// 1570 / 3136 vertices / triangles; each refinement halves the edge length
// and puts the new vertices on the sphere, so the levels are nested.
//   gmsh sphere.geo -save -setnumber nref 2 -format msh22 -o sphere_3.msh

DefineConstant[ lc = {0.45, Name "Parameters/interior size"},
                nseg = {4, Name "Parameters/segments per quarter arc"},
                nref = {0, Name "Parameters/refinements"} ];

Point(1) = {0, 0, 0, lc};
Point(2) = {1, 0, 0, lc};
Point(3) = {0, 1, 0, lc};
Point(4) = {-1, 0, 0, lc};
Point(5) = {0, -1, 0, lc};
Point(6) = {0, 0, 1, lc};
Point(7) = {0, 0, -1, lc};
// equator, counter-clockwise seen from +z
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Circle(3) = {4, 1, 5};
Circle(4) = {5, 1, 2};
// meridians to the north and to the south pole
Circle(5) = {2, 1, 6};
Circle(6) = {3, 1, 6};
Circle(7) = {4, 1, 6};
Circle(8) = {5, 1, 6};
Circle(9) = {2, 1, 7};
Circle(10) = {3, 1, 7};
Circle(11) = {4, 1, 7};
Circle(12) = {5, 1, 7};

Curve Loop(1) = {1, 6, -5};
Curve Loop(2) = {2, 7, -6};
Curve Loop(3) = {3, 8, -7};
Curve Loop(4) = {4, 5, -8};
Curve Loop(5) = {-1, 9, -10};
Curve Loop(6) = {-2, 10, -11};
Curve Loop(7) = {-3, 11, -12};
Curve Loop(8) = {-4, 12, -9};
For s In {1:8}
  Surface(s) = {s} In Sphere{1};
EndFor
Physical Surface("cap", 1) = {1:8};

Transfinite Curve{1:12} = nseg + 1;
Mesh.CharacteristicLengthExtendFromBoundary = 0;
Mesh.CharacteristicLengthMax = lc;
Mesh.Algorithm = 6;

Mesh 2;
If (nref > 0)
  For i In {1:nref}
    RefineMesh;
  EndFor
EndIf
