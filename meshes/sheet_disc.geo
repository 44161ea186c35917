// sheet_disc.geo -- the elastic sheet as a disc of radius R at z = 0
// (physical surface 3, normal +z), graded toward the contact line exactly
// as sheet_graded.geo (spacing hcl in the annulus r0 <= r <= r1, growing
// by g per unit distance up to lc, at most lci under the base).  The 3D
// model's disc for --sheet-shape disc (issue 21): the same scene as the
// axisymmetric model's, clamped (or stretched) at r = R.  generate.sh
// writes sheet_disc_R2.msh (R = 2, hcl = 0.05, lci = 0.1: the disc of the
// default sheet_g2i):
//   gmsh sheet_disc.geo -save -setnumber R 2 -setnumber hcl 0.05 -setnumber lci 0.1 ...

DefineConstant[ R = {2, Name "Parameters/radius"},
                hcl = {0.05, Name "Parameters/spacing at the contact line"},
                r0 = {0.9, Name "Parameters/inner radius of the band"},
                r1 = {1.25, Name "Parameters/outer radius of the band"},
                g = {0.3, Name "Parameters/growth of the spacing per unit distance"},
                lc = {0.2, Name "Parameters/far spacing"},
                lci = {0.2, Name "Parameters/largest spacing inside the band"} ];

Point(1) = {0, 0, 0, lc};
Point(2) = {R, 0, 0, lc};
Point(3) = {0, R, 0, lc};
Point(4) = {-R, 0, 0, lc};
Point(5) = {0, -R, 0, lc};
Circle(1) = {2, 1, 3};
Circle(2) = {3, 1, 4};
Circle(3) = {4, 1, 5};
Circle(4) = {5, 1, 2};
Curve Loop(1) = {1, 2, 3, 4};
Plane Surface(1) = {1};
Physical Surface("sheet", 3) = {1};

Field[1] = MathEval;
Field[1].F = Sprintf("min(min(%g, %g + %g * max(0, max(%g - sqrt(x*x + y*y), sqrt(x*x + y*y) - %g))), %g + 10 * max(0, sqrt(x*x + y*y) - %g))",
                     lc, hcl, g, r0, r1, lci, r0);
Background Field = 1;
Mesh.CharacteristicLengthFromPoints = 0;
Mesh.CharacteristicLengthExtendFromBoundary = 0;
Mesh.CharacteristicLengthFromCurvature = 0;
Mesh.Algorithm = 6;

Mesh 2;
