// sheet_graded.geo -- the elastic sheet [-2,2]^2 at z = 0 (physical surface
// 3, normal +z) as sheet.geo, but graded toward the droplet's contact line:
// spacing hcl in the annulus r0 <= r <= r1 around the origin, growing
// linearly with the distance d from the annulus, h = hcl + g d, up to the
// far spacing lc of the coarse sheet (sheet.geo).  The annulus holds the
// contact line of every protocol of SPEC: r ~ 1.0-1.05 for the clamped
// and tension scenes (theta_eq 60-120), up to ~1.1 under isotropic
// stretch e = 0.1 and 1.1-1.2 along x under uniaxial e = 0.15
// (docs/model.md section 8, "Graded sheets").
// generate.sh writes sheet_g1 .. sheet_g4 with hcl = 0.1, 0.05, 0.025,
// 0.0125 (the bending length sqrt(kb/T) is ~0.03 at d = 0.02):
//   gmsh sheet_graded.geo -save -setnumber hcl 0.025 -format msh22 -o sheet_g3.msh
// and sheet_g1i .. sheet_g4i, the same with the sheet under the whole base
// no coarser than the fine droplet (lci = 0.1; on g1 .. g4 the centre keeps
// the far spacing 0.2, docs/model.md section 8, "The sheet under the base"):
//   gmsh sheet_graded.geo -save -setnumber hcl 0.025 -setnumber lci 0.1 ...
// and sheet_r1 .. sheet_r4, g1i .. g4i with the ring at r = 1 embedded,
// and sheet_r1f .. sheet_r4f, the same with lci = 0.05:
//   ... -setnumber lci 0.1 -setnumber ring 1 ...

DefineConstant[ hcl = {0.05, Name "Parameters/spacing at the contact line"},
                r0 = {0.9, Name "Parameters/inner radius of the band"},
                r1 = {1.25, Name "Parameters/outer radius of the band"},
                g = {0.3, Name "Parameters/growth of the spacing per unit distance"},
                lc = {0.2, Name "Parameters/far spacing"},
                lci = {0.2, Name "Parameters/largest spacing inside the band"},
                nseg = {20, Name "Parameters/segments per side"},
                ring = {0, Name "Parameters/radius of the embedded ring (0: none)"} ];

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

// ring > 0: a circle of radius ring embedded in the sheet, so that a chain
// of sheet edges lies on it.  --contact-transfer ring moves that chain onto
// the droplet's contact line, where the sheet's kink is (docs/model.md
// section 8, "A sheet that carries the kink").  Its vertices come at the
// band's spacing hcl.
If (ring > 0)
  Point(10) = {0, 0, 0, hcl};
  Point(11) = {ring, 0, 0, hcl};
  Point(12) = {0, ring, 0, hcl};
  Point(13) = {-ring, 0, 0, hcl};
  Point(14) = {0, -ring, 0, hcl};
  Circle(5) = {11, 10, 12};
  Circle(6) = {12, 10, 13};
  Circle(7) = {13, 10, 14};
  Circle(8) = {14, 10, 11};
  Curve{5:8} In Surface{1};
EndIf

// distance from the annulus: max(r0 - r, r - r1, 0); inside the band (r <
// r0, under the droplet's base) the spacing is also capped at lci (the last
// term: lci for r < r0, larger than the others beyond)
Field[1] = MathEval;
Field[1].F = Sprintf("min(min(%g, %g + %g * max(0, max(%g - sqrt(x*x + y*y), sqrt(x*x + y*y) - %g))), %g + 10 * max(0, sqrt(x*x + y*y) - %g))",
                     lc, hcl, g, r0, r1, lci, r0);
Background Field = 1;
Mesh.CharacteristicLengthFromPoints = 0;
Mesh.CharacteristicLengthExtendFromBoundary = 0;
Mesh.CharacteristicLengthFromCurvature = 0;
Mesh.Algorithm = 6;

Mesh 2;
