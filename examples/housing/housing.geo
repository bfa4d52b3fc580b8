// Single-stage gearbox housing for the paper 001 study (herringbone 31/102,
// m_n 4.5 mm, beta 28.2 deg: pinion reference diameter 158 mm, gear 521 mm,
// centre distance ~340 mm). Units: mm.
//
// Frame (the gearbox frame of herringbone's bearing forces): x along the centre
// line from the pinion axis (x = 0) to the gear axis (x = cd), y perpendicular
// to it in the transverse plane (up), z along the shaft axes.
//
// Box with walls and a top cover in one piece, a base flange with six bolt
// holes, two pairs of bearing bosses on the end walls z = 0 and z = W, and
// vertical ribs under each boss. Physical groups:
//   surfaces  pinion_a, pinion_b, gear_a, gear_b   the four bearing bores
//                                                  (_a at z = 0, _b at z = W)
//             bolt_holes                           the six bolt-hole surfaces
//   volume    housing
//
// Mesh: gmsh -3 -order 2 -format msh41 -setnumber lc 40 housing.geo -o housing.msh
// (lc is the largest element size in mm — the .geo sets Mesh.CharacteristicLengthMax
// from it, which overrides -clmax; -setnumber cd/W/... change the design).

SetFactory("OpenCASCADE");

DefineConstant[ cd = 340 ];     // centre distance
DefineConstant[ t = 12 ];       // wall thickness
DefineConstant[ W = 300 ];      // inner+walls width along the axes
DefineConstant[ H = 640 ];      // height
DefineConstant[ xl = -200 ];    // box x extent
DefineConstant[ xr = 600 ];
DefineConstant[ rp = 40 ];      // pinion bore radius
DefineConstant[ rg = 60 ];      // gear bore radius
DefineConstant[ bp = 70 ];      // pinion boss outer radius
DefineConstant[ bg = 95 ];      // gear boss outer radius
DefineConstant[ hb = 40 ];      // boss projection outside the wall
DefineConstant[ tf = 20 ];      // flange thickness
DefineConstant[ rb = 11 ];      // bolt hole radius
DefineConstant[ lc = 40 ];      // largest element size (-setnumber lc 25 refines)

yb = -H / 2;                   // box bottom (the axes are at y = 0)

Box(1) = {xl, yb, 0, xr - xl, H, W};
Box(2) = {xl + t, yb + t, t, xr - xl - 2 * t, H - 2 * t, W - 2 * t};
BooleanDifference{ Volume{1}; Delete; }{ Volume{2}; Delete; }

// base flange, wider than the box in x and z
Box(3) = {xl - 40, yb - tf, -60, xr - xl + 80, tf, W + 120};

// bearing bosses on both end walls
Cylinder(4) = {0, 0, -hb, 0, 0, hb + t, bp};
Cylinder(5) = {0, 0, W - t, 0, 0, hb + t, bp};
Cylinder(6) = {cd, 0, -hb, 0, 0, hb + t, bg};
Cylinder(7) = {cd, 0, W - t, 0, 0, hb + t, bg};

// ribs under the bosses, outside the end walls, down to the flange
Box(8) = {-t / 2, yb, -hb, t, -bp * 0.7 - yb, hb};
Box(9) = {-t / 2, yb, W, t, -bp * 0.7 - yb, hb};
Box(10) = {cd - t / 2, yb, -hb, t, -bg * 0.7 - yb, hb};
Box(11) = {cd - t / 2, yb, W, t, -bg * 0.7 - yb, hb};
// ribs on the long side walls (y = const is the flange; these stiffen x walls)
Box(12) = {xl - hb, yb, W / 2 - t / 2, hb, H * 0.6, t};
Box(13) = {xr, yb, W / 2 - t / 2, hb, H * 0.6, t};

BooleanUnion{ Volume{1}; Delete; }{ Volume{3:13}; Delete; }

// bores and bolt holes
Cylinder(20) = {0, 0, -hb - 1, 0, 0, W + 2 * hb + 2, rp};
Cylinder(21) = {cd, 0, -hb - 1, 0, 0, W + 2 * hb + 2, rg};
bx[] = {xl - 20, (xl + xr) / 2, xr + 20};
bz[] = {-35, W + 35};
n = 22;
For i In {0:2}
  For j In {0:1}
    Cylinder(n) = {bx[i], yb - tf - 1, bz[j], 0, tf + 2, 0, rb};
    n += 1;
  EndFor
EndFor
BooleanDifference{ Volume{1}; Delete; }{ Volume{20:n-1}; Delete; }

eps = 1;
pa[] = Surface In BoundingBox{-rp - eps, -rp - eps, -hb - eps, rp + eps, rp + eps, t + eps};
pb[] = Surface In BoundingBox{-rp - eps, -rp - eps, W - t - eps, rp + eps, rp + eps, W + hb + eps};
ga[] = Surface In BoundingBox{cd - rg - eps, -rg - eps, -hb - eps, cd + rg + eps, rg + eps, t + eps};
gb[] = Surface In BoundingBox{cd - rg - eps, -rg - eps, W - t - eps, cd + rg + eps, rg + eps, W + hb + eps};
bolts[] = {};
For i In {0:2}
  For j In {0:1}
    bolts[] += Surface In BoundingBox{bx[i] - rb - eps, yb - tf - eps, bz[j] - rb - eps, bx[i] + rb + eps, yb + eps, bz[j] + rb + eps};
  EndFor
EndFor

Physical Surface("pinion_a") = {pa[]};
Physical Surface("pinion_b") = {pb[]};
Physical Surface("gear_a") = {ga[]};
Physical Surface("gear_b") = {gb[]};
Physical Surface("bolt_holes") = {bolts[]};
Physical Volume("housing") = {1};

Mesh.CharacteristicLengthMax = lc;
Mesh.ElementOrder = 2;
Mesh.HighOrderOptimize = 0;
Mesh.SecondOrderLinear = 1;   // straight-edged tet10: the same geometry in every solver
Mesh.MshFileVersion = 4.1;
