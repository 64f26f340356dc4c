/* Each local operation on its own: validity (every tet positive), conformity (symmetric face
 * adjacency, closed consistently oriented boundary enclosing the same volume), tag and boundary
 * preservation (tag areas unchanged, boundary points on their planes / ridges / the cylinder wall). */
#include "adapt_testmesh.h"

static LmAdaptReport rep;

static PetscErrorCode am_open(LmVolume v, double h, LmAMesh *M)
{
  double *met;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(6 * (size_t)v->np, &met));
  for (LmInt i = 0; i < v->np; i++) LmMetricIsotropic(h, &met[6 * i]);
  PetscCall(LmAMeshCreate(v, met, cos(45.0 * PETSC_PI / 180), M));
  PetscCall(PetscFree(met));
  M->rep      = &rep;
  M->qfloor   = 0.1;
  M->lmax     = sqrt(2.0);
  M->lmin     = 1 / sqrt(2.0);
  M->lcollmax = 1.4;
  M->cos_bdy  = cos(10 * PETSC_PI / 180);
  M->interp   = LM_METRIC_INTERP_LOG;
  PetscFunctionReturn(0);
}

/* internal consistency of the working mesh: returns the number of problems */
static LmInt am_problems(LmAMesh *M)
{
  LmInt bad = 0;
  for (LmInt t = 0; t < M->nt; t++) {
    LmInt *c = &M->tet[8 * t];
    if (c[0] < 0) continue;
    if (!(LmAMeshOrient(M, c) > 0)) bad++;
    for (int f = 0; f < 4; f++) {
      LmInt nb = M->tet[8 * t + 4 + f];
      if (nb < 0) {
        if (M->ftag[4 * t + f] <= 0) bad++; /* boundary faces carry a tag */
        continue;
      }
      if (M->tet[LM_AA(nb)] != 4 * t + f || M->tet[8 * (nb >> 2)] < 0) {
        bad++;
        continue;
      }
      for (int j = 0; j < 3; j++) /* the neighbour holds the face's vertices, not the opposite one */
        if (LmALocal(&M->tet[8 * (nb >> 2)], c[LmAFace[f][j]]) < 0) bad++;
      if (LmALocal(&M->tet[8 * (nb >> 2)], c[f]) >= 0) bad++;
    }
  }
  for (LmInt v = 0; v < M->np; v++) {
    LmInt t = M->v2t[v];
    if (M->vflag[v] & LM_AV_DEAD) continue;
    if (t < 0 || M->tet[8 * t] < 0 || LmALocal(&M->tet[8 * t], v) < 0) bad++;
  }
  return bad;
}

/* export and check the closed boundary, tags and volume */
static PetscErrorCode am_export_check(LmAMesh *M, LmVolume in, const char *what, double vol, LmInt ntags, const LmInt *tags, const double *areas)
{
  LmVolume out;
  TmCheck  c;

  PetscFunctionBegin;
  PetscCall(LmAMeshExport(M, in, &out, NULL));
  PetscCall(tm_check(out, ntags, tags, &c));
  LM_EXPECT(c.nneg == 0 && c.nopen == 0 && c.nnonmanifold == 0 && c.ninconsistent == 0 && c.nbadtag == 0, "%s: %d negative, %d open, %d non-manifold, %d inconsistent, %d foreign tags", what, (int)c.nneg, (int)c.nopen, (int)c.nnonmanifold, (int)c.ninconsistent, (int)c.nbadtag);
  LM_EXPECT(fabs(c.volume - vol) < 1e-12, "%s: volume %.15g, expected %.15g", what, c.volume, vol);
  if (areas)
    for (LmInt k = 0; k < ntags; k++) LM_EXPECT(fabs(c.tagarea[k] - areas[k]) < 1e-12, "%s: tag %d area %.15g, expected %.15g", what, (int)tags[k], c.tagarea[k], areas[k]);
  PetscCall(LmVolumeDestroy(&out));
  PetscFunctionReturn(0);
}

/* a tet holding edge (a,b) */
static LmInt tet_with(LmAMesh *M, LmInt a, LmInt b)
{
  for (LmInt t = 0; t < M->nt; t++)
    if (M->tet[8 * t] >= 0 && LmALocal(&M->tet[8 * t], a) >= 0 && LmALocal(&M->tet[8 * t], b) >= 0) return t;
  return -1;
}

static LmInt find_point(LmAMesh *M, double x, double y, double z)
{
  for (LmInt v = 0; v < M->np; v++)
    if (fabs(M->xyz[3 * v] - x) + fabs(M->xyz[3 * v + 1] - y) + fabs(M->xyz[3 * v + 2] - z) < 1e-12) return v;
  return -1;
}

static PetscErrorCode test_split_collapse(void)
{
  LmVolume     v;
  LmAMesh      M;
  const LmInt  tags[6] = {11, 12, 13, 14, 15, 16};
  const double ones[6] = {1, 1, 1, 1, 1, 1};
  PetscBool    done;
  LmInt        a, b, t, nt0, m;
  /* (interior edge) (on face z=0) (on the ridge y=0,z=0) */
  const double ends[3][6] = {{0.5, 0.5, 0.5, 1, 1, 1}, {0.5, 0.5, 0, 1, 1, 0}, {0, 0, 0, 0.5, 0, 0}};
  const char  *names[3]   = {"interior edge", "face edge", "ridge edge"};

  PetscFunctionBegin;
  PetscCall(tm_cube(2, &v));
  PetscCall(am_open(v, 0.1, &M));
  LM_EXPECT(am_problems(&M) == 0, "fresh working mesh consistent");
  LM_EXPECT((M.vflag[find_point(&M, 0, 0, 0)] & LM_AV_CORNER) && (M.vflag[find_point(&M, 0.5, 0, 0)] & LM_AV_RIDGE) && (M.vflag[find_point(&M, 0.5, 0.5, 0)] & LM_AV_BDY) && !(M.vflag[find_point(&M, 0.5, 0.5, 0.5)] & LM_AV_BDY), "cube corners, ridges, faces, interior classified");
  for (int k = 0; k < 3; k++) {
    a = find_point(&M, ends[k][0], ends[k][1], ends[k][2]);
    b = find_point(&M, ends[k][3], ends[k][4], ends[k][5]);
    t = tet_with(&M, a, b);
    LM_EXPECT(a >= 0 && b >= 0 && t >= 0, "%s exists", names[k]);
    if (t < 0) continue;
    nt0 = M.nalive;
    M.curstamp++;
    PetscCall(LmAdaptSplitEdge(&M, t, a, b, &done));
    m = M.np - 1;
    LM_EXPECT(done && M.nalive > nt0, "split %s: done %d, %d -> %d tets", names[k], (int)done, (int)nt0, (int)M.nalive);
    LM_EXPECT(am_problems(&M) == 0, "split %s: working mesh consistent", names[k]);
    LM_EXPECT(fabs(M.xyz[3 * m] - 0.5 * (ends[k][0] + ends[k][3])) + fabs(M.xyz[3 * m + 1] - 0.5 * (ends[k][1] + ends[k][4])) + fabs(M.xyz[3 * m + 2] - 0.5 * (ends[k][2] + ends[k][5])) < 1e-15, "split %s: midpoint", names[k]);
    LM_EXPECT(k == 0 ? !(M.vflag[m] & LM_AV_BDY) : k == 1 ? (M.vflag[m] & LM_AV_BDY) && !(M.vflag[m] & LM_AV_RIDGE) && M.vtag[m] == 15 : (M.vflag[m] & LM_AV_RIDGE) != 0, "split %s: new vertex class %d tag %d", names[k], (int)M.vflag[m], (int)M.vtag[m]);
    PetscCall(am_export_check(&M, v, names[k], 1.0, 6, tags, ones));
    /* collapse the new vertex back onto a (which recreates the long edge: allow it) */
    M.lcollmax = 100;
    t = tet_with(&M, m, a);
    PetscCall(LmAdaptCollapseEdge(&M, t, m, a, &done));
    LM_EXPECT(done && M.nalive == nt0, "collapse after split of %s: done %d, %d tets (expected %d)", names[k], (int)done, (int)M.nalive, (int)nt0);
    LM_EXPECT(am_problems(&M) == 0, "collapse %s: working mesh consistent", names[k]);
    PetscCall(am_export_check(&M, v, names[k], 1.0, 6, tags, ones));
  }
  /* refusals: a corner never collapses; a ridge vertex does not leave its ridge; a face vertex does not leave its face */
  {
    LmInt c0 = find_point(&M, 0, 0, 0), r = find_point(&M, 0.5, 0, 0), f = find_point(&M, 0.5, 0.5, 0), in = find_point(&M, 0.5, 0.5, 0.5), nt1 = M.nalive;
    PetscCall(LmAdaptCollapseEdge(&M, tet_with(&M, c0, r), c0, r, &done));
    LM_EXPECT(!done, "a corner is not collapsed");
    PetscCall(LmAdaptCollapseEdge(&M, tet_with(&M, r, f), r, f, &done));
    LM_EXPECT(!done, "a ridge vertex is not collapsed onto a face vertex");
    PetscCall(LmAdaptCollapseEdge(&M, tet_with(&M, f, in), f, in, &done));
    LM_EXPECT(!done, "a face vertex is not collapsed into the interior");
    LM_EXPECT(M.nalive == nt1 && am_problems(&M) == 0, "refused collapses change nothing");
  }
  PetscCall(LmAMeshDestroy(&M));
  PetscCall(LmVolumeDestroy(&v));
  PetscFunctionReturn(0);
}

/* a bipyramid: ring of n points on the unit circle at z=0, apexes (0,0,+-hz); either the n tets around
   the axis edge (mode 0) or, for n == 3, the two tets across the ring triangle (mode 1) */
static PetscErrorCode bipyramid(int n, double hz, int mode, LmVolume *vout)
{
  LmVolume v;
  LmInt   *adj;

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(&v));
  for (int i = 0; i < n; i++) {
    double x[3] = {cos(2 * PETSC_PI * i / n), sin(2 * PETSC_PI * i / n), 0};
    PetscCall(LmVolumeAddPoint(v, x, NULL));
  }
  {
    double a[3] = {0, 0, -hz}, b[3] = {0, 0, hz};
    PetscCall(LmVolumeAddPoint(v, a, NULL)); /* n */
    PetscCall(LmVolumeAddPoint(v, b, NULL)); /* n+1 */
  }
  if (mode == 0)
    for (int i = 0; i < n; i++) {
      LmInt c[4] = {n, n + 1, i, (i + 1) % n};
      PetscCall(LmVolumeAddTet(v, c, 1, NULL));
    }
  else {
    LmInt c1[4] = {0, 1, 2, n + 1}, c2[4] = {0, 2, 1, n};
    PetscCall(LmVolumeAddTet(v, c1, 1, NULL));
    PetscCall(LmVolumeAddTet(v, c2, 1, NULL));
  }
  PetscCall(LmAdaptTetAdjacency(v, &adj));
  for (LmInt t = 0; t < v->ntet; t++)
    for (int f = 0; f < 4; f++)
      if (adj[4 * t + f] < 0) {
        LmInt c[3] = {v->tet[4 * t + LmAFace[f][0]], v->tet[4 * t + LmAFace[f][1]], v->tet[4 * t + LmAFace[f][2]]};
        PetscCall(LmVolumeAddBoundaryTri(v, c, 7, NULL));
      }
  PetscCall(PetscFree(adj));
  *vout = v;
  PetscFunctionReturn(0);
}

static double min_quality(LmAMesh *M)
{
  double q = 1e300;
  for (LmInt t = 0; t < M->nt; t++)
    if (M->tet[8 * t] >= 0) q = PetscMin(q, M->qual[t]);
  return q;
}

static double bipyramid_volume(int n, double hz) { return 2.0 * hz / 3.0 * 0.5 * n * sin(2 * PETSC_PI / n); }

static PetscErrorCode test_swaps(void)
{
  PetscBool   done;
  const LmInt tag7[1] = {7};

  PetscFunctionBegin;
  /* n-to-2n-4 edge removal: 5 tets around a long axis become 6 */
  for (int n = 3; n <= 6; n++) {
    LmVolume v;
    LmAMesh  M;
    double   q0, q1, vol = bipyramid_volume(n, 1.5);
    PetscCall(bipyramid(n, 1.5, 0, &v));
    PetscCall(am_open(v, 1.0, &M));
    q0 = min_quality(&M);
    PetscCall(LmAdaptSwapEdge(&M, 0, n, n + 1, 1.0, &done));
    q1 = min_quality(&M);
    LM_EXPECT(done && M.nalive == 2 * n - 4, "edge removal n=%d: done %d, %d tets (expected %d)", n, (int)done, (int)M.nalive, 2 * n - 4);
    LM_EXPECT(q1 > q0, "edge removal n=%d: worst quality %.3g -> %.3g", n, q0, q1);
    LM_EXPECT(am_problems(&M) == 0, "edge removal n=%d: consistent", n);
    PetscCall(am_export_check(&M, v, "edge removal", vol, 1, tag7, NULL));
    PetscCall(LmAMeshDestroy(&M));
    PetscCall(LmVolumeDestroy(&v));
  }
  /* 2-3 and 3-2 on the triangular bipyramid: whichever side is better wins, both ways */
  for (int k = 0; k < 2; k++) {
    double   hz = k ? 1.2 : 0.12, q2, q3;
    LmVolume v2, v3;
    LmAMesh  M2, M3;
    LmInt    n2, n3;
    PetscCall(bipyramid(3, hz, 1, &v2));
    PetscCall(bipyramid(3, hz, 0, &v3));
    PetscCall(am_open(v2, 1.0, &M2));
    PetscCall(am_open(v3, 1.0, &M3));
    q2 = min_quality(&M2), q3 = min_quality(&M3);
    PetscCall(LmAdaptSwapFace(&M2, 0, 3, &done)); /* face opposite vertex 3 (the apex) is the ring triangle */
    n2 = M2.nalive;
    LM_EXPECT(done == (q3 > q2 * 1.001), "2-3 swap (apex %.2g): done %d, qualities 2 tets %.3g, 3 tets %.3g", hz, (int)done, q2, q3);
    PetscCall(LmAdaptSwapEdge(&M3, 0, 3, 4, 1.0, &done));
    n3 = M3.nalive;
    LM_EXPECT(done == (q2 > q3 * 1.001), "3-2 swap (apex %.2g): done %d", hz, (int)done);
    LM_EXPECT(n2 == (q3 > q2 * 1.001 ? 3 : 2) && n3 == (q2 > q3 * 1.001 ? 2 : 3), "swaps give %d and %d tets", (int)n2, (int)n3);
    LM_EXPECT(am_problems(&M2) == 0 && am_problems(&M3) == 0, "2-3 / 3-2 consistent");
    PetscCall(am_export_check(&M2, v2, "2-3 swap", bipyramid_volume(3, hz), 1, tag7, NULL));
    PetscCall(am_export_check(&M3, v3, "3-2 swap", bipyramid_volume(3, hz), 1, tag7, NULL));
    PetscCall(LmAMeshDestroy(&M2));
    PetscCall(LmAMeshDestroy(&M3));
    PetscCall(LmVolumeDestroy(&v2));
    PetscCall(LmVolumeDestroy(&v3));
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode test_smooth(void)
{
  LmVolume     v;
  LmAMesh      M;
  const LmInt  tags[6] = {11, 12, 13, 14, 15, 16};
  const double ones[6] = {1, 1, 1, 1, 1, 1};
  PetscBool    done;
  LmInt        in, fz, n, *ball;
  double       q0 = 1e300, q1 = 1e300;

  PetscFunctionBegin;
  PetscCall(tm_cube(4, &v));
  PetscCall(am_open(v, 0.25, &M));
  in = find_point(&M, 0.5, 0.5, 0.5);
  fz = find_point(&M, 0.5, 0.5, 0);
  /* push an interior vertex and a face vertex off centre (within their balls) */
  M.xyz[3 * in] += 0.08, M.xyz[3 * in + 1] -= 0.06;
  M.xyz[3 * fz] += 0.09, M.xyz[3 * fz + 1] += 0.07;
  for (LmInt t = 0; t < M.nt; t++) M.qual[t] = LmAMeshTetQuality(&M, &M.tet[8 * t]);
  LM_EXPECT(am_problems(&M) == 0, "perturbed mesh valid");
  ball = M.ball2;
  for (int k = 0; k < 2; k++) {
    LmInt p = k ? fz : in;
    PetscCall(LmAMeshBall(&M, p, &n, ball));
    q0 = 1e300, q1 = 1e300;
    for (LmInt i = 0; i < n; i++) q0 = PetscMin(q0, M.qual[ball[i]]);
    PetscCall(LmAdaptSmoothVertex(&M, p, &done));
    for (LmInt i = 0; i < n; i++) q1 = PetscMin(q1, M.qual[ball[i]]);
    LM_EXPECT(done && q1 > q0, "smoothing the %s vertex: done %d, worst quality %.3g -> %.3g", k ? "face" : "interior", (int)done, q0, q1);
  }
  LM_EXPECT(M.xyz[3 * fz + 2] == 0.0, "the face vertex stays on z = 0 (z = %g)", M.xyz[3 * fz + 2]);
  LM_EXPECT(am_problems(&M) == 0, "smoothed mesh consistent");
  PetscCall(am_export_check(&M, v, "smooth", 1.0, 6, tags, ones));
  PetscCall(LmAMeshDestroy(&M));
  PetscCall(LmVolumeDestroy(&v));
  PetscFunctionReturn(0);
}

/* adapting a cylinder: wall points are projected onto the true wall, caps stay planar */
static PetscErrorCode test_cylinder(void)
{
  LmVolume          v, w;
  double           *met, *mo, h = 0.06, worst = 0, capoff = 0, wallarea = 0;
  LmAdapt           ad;
  LmAdaptReport     r;
  TmCheck           c;
  const LmInt       tags[3] = {1, 2, 3};

  PetscFunctionBegin;
  PetscCall(tm_cylinder(6, 6, &v));
  PetscCall(PetscMalloc1(6 * (size_t)v->np, &met));
  for (LmInt i = 0; i < v->np; i++) LmMetricIsotropic(h, &met[6 * i]);
  PetscCall(LmAdaptCreate(&ad));
  PetscCall(LmAdaptSetFromOptions(ad));
  PetscCall(LmAdaptSetProjection(ad, tm_cyl_project, NULL));
  PetscCall(LmAdaptApply(ad, v, met, &w, &mo));
  PetscCall(LmAdaptGetReport(ad, &r));
  PetscCall(LmAdaptReportPrint(&r));
  PetscCall(tm_check(w, 3, tags, &c));
  LM_EXPECT(c.nneg == 0 && c.nopen == 0 && c.nnonmanifold == 0 && c.ninconsistent == 0 && c.nbadtag == 0, "cylinder: %d negative, %d open, %d non-manifold, %d inconsistent, %d foreign", (int)c.nneg, (int)c.nopen, (int)c.nnonmanifold, (int)c.ninconsistent, (int)c.nbadtag);
  for (LmInt b = 0; b < w->nbtri; b++)
    for (int j = 0; j < 3; j++) {
      const double *x = &w->xyz[3 * w->btri[3 * b + j]];
      if (w->btri_tag[b] == 1) {
        double rr = sqrt(x[0] * x[0] + x[1] * x[1]);
        /* ridge points (on the rims) are on the wall too */
        worst = PetscMax(worst, fabs(rr - TM_R) / h);
      } else capoff = PetscMax(capoff, fabs(x[2] - (w->btri_tag[b] == 2 ? 0.0 : TM_L)));
    }
  wallarea = c.tagarea[0];
  LM_EXPECT(worst <= 1e-3, "cylinder: a wall point is %.3g h off the wall", worst);
  LM_EXPECT(capoff == 0.0, "cylinder: caps planar (off by %g)", capoff);
  LM_EXPECT(r.ntet_out > 4 * r.ntet_in && r.after.frac_unit > 0.85 && r.after.qmin > 0.1, "cylinder: %d -> %d tets, %.1f%% unit edges, worst quality %.3g", (int)r.ntet_in, (int)r.ntet_out, 100 * r.after.frac_unit, r.after.qmin);
  /* the discrete wall converges to the true one: its area is within 1% of 2 pi R L */
  LM_EXPECT(fabs(wallarea - 2 * PETSC_PI * TM_R * TM_L) < 0.01 * 2 * PETSC_PI * TM_R * TM_L, "cylinder: wall area %.5g vs %.5g", wallarea, 2 * PETSC_PI * TM_R * TM_L);
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmVolumeDestroy(&w));
  PetscCall(PetscFree(met));
  PetscCall(PetscFree(mo));
  PetscCall(LmAdaptDestroy(&ad));
  PetscFunctionReturn(0);
}

/* a prism layer under a tet core: adaptation keeps the prisms as they are and the interface conforming */
static PetscErrorCode test_prisms(void)
{
  const LmInt n = 4, nz = 5;
  const double z1 = 0.05;
  LmVolume v, w;
  LmInt   *adj, nint = 0, nmatch = 0, nloose = 0;
  double  *met, *mo;
  LmAdapt  ad;
  const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(&v));
#define PID(i, j, k) (((k) * (n + 1) + (j)) * (n + 1) + (i))
  for (LmInt k = 0; k <= nz; k++)
    for (LmInt j = 0; j <= n; j++)
      for (LmInt i = 0; i <= n; i++) {
        double x[3] = {(double)i / n, (double)j / n, k == 0 ? 0.0 : z1 + (1 - z1) * (k - 1) / (nz - 1)};
        PetscCall(LmVolumeAddPoint(v, x, NULL));
      }
  for (LmInt j = 0; j < n; j++)
    for (LmInt i = 0; i < n; i++) {
      LmInt p1[6] = {PID(i, j, 0), PID(i + 1, j, 0), PID(i + 1, j + 1, 0), PID(i, j, 1), PID(i + 1, j, 1), PID(i + 1, j + 1, 1)};
      LmInt p2[6] = {PID(i, j, 0), PID(i + 1, j + 1, 0), PID(i, j + 1, 0), PID(i, j, 1), PID(i + 1, j + 1, 1), PID(i, j + 1, 1)};
      LmInt b1[3] = {p1[0], p1[2], p1[1]}, b2[3] = {p2[0], p2[2], p2[1]};
      PetscCall(LmVolumeAddPrism(v, p1, LM_REGION_FLUID_LAYER, NULL));
      PetscCall(LmVolumeAddPrism(v, p2, LM_REGION_FLUID_LAYER, NULL));
      PetscCall(LmVolumeAddBoundaryTri(v, b1, 15, NULL));
      PetscCall(LmVolumeAddBoundaryTri(v, b2, 15, NULL));
    }
  for (LmInt k = 1; k < nz; k++)
    for (LmInt j = 0; j < n; j++)
      for (LmInt i = 0; i < n; i++)
        for (int p = 0; p < 6; p++) {
          LmInt o[3] = {i, j, k}, c[4];
          c[0] = PID(o[0], o[1], o[2]);
          for (int q = 0; q < 3; q++) {
            o[perm[p][q]]++;
            c[q + 1] = PID(o[0], o[1], o[2]);
          }
          if (LmOrient3d(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]) < 0) {
            LmInt t = c[2];
            c[2] = c[3], c[3] = t;
          }
          PetscCall(LmVolumeAddTet(v, c, LM_REGION_FLUID_CORE, NULL));
        }
#undef PID
  PetscCall(LmAdaptTetAdjacency(v, &adj));
  for (LmInt t = 0; t < v->ntet; t++)
    for (int f = 0; f < 4; f++) {
      LmInt c[3];
      double zs = 0;
      if (adj[4 * t + f] >= 0) continue;
      for (int j = 0; j < 3; j++) c[j] = v->tet[4 * t + LmAFace[f][j]], zs += fabs(v->xyz[3 * c[j] + 2] - z1);
      if (zs == 0) continue; /* the interface with the prisms */
      {
        double g[3] = {0, 0, 0};
        for (int j = 0; j < 3; j++)
          for (int k = 0; k < 3; k++) g[k] += v->xyz[3 * c[j] + k] / 3;
        PetscCall(LmVolumeAddBoundaryTri(v, c, tm_cube_tag(g), NULL));
      }
    }
  PetscCall(PetscFree(adj));
  PetscCall(PetscMalloc1(6 * (size_t)v->np, &met));
  for (LmInt i = 0; i < v->np; i++) LmMetricIsotropic(0.12, &met[6 * i]);
  PetscCall(LmAdaptCreate(&ad));
  PetscCall(LmAdaptApply(ad, v, met, &w, &mo));
  LM_EXPECT(w->ntet > 2 * v->ntet, "prism case: the core is refined (%d -> %d tets)", (int)v->ntet, (int)w->ntet);
  LM_EXPECT(w->nprism == v->nprism, "prisms kept: %d of %d", (int)w->nprism, (int)v->nprism);
  {
    double dmax = 0;
    for (LmInt p = 0; p < w->nprism && p < v->nprism; p++)
      for (int k = 0; k < 6; k++) dmax = PetscMax(dmax, LmDist3(&w->xyz[3 * w->prism[6 * p + k]], &v->xyz[3 * v->prism[6 * p + k]]));
    LM_EXPECT(dmax == 0, "prism vertices unmoved (max %g)", dmax);
  }
  /* every tet face without a tet neighbour is a boundary triangle or exactly a prism top */
  PetscCall(LmAdaptTetAdjacency(w, &adj));
  for (LmInt t = 0; t < w->ntet; t++)
    for (int f = 0; f < 4; f++) {
      LmInt c[3], found = 0;
      if (adj[4 * t + f] >= 0) continue;
      for (int j = 0; j < 3; j++) c[j] = w->tet[4 * t + LmAFace[f][j]];
      for (LmInt p = 0; p < w->nprism && !found; p++) {
        const LmInt *q = &w->prism[6 * p + 3];
        int m = 0;
        for (int j = 0; j < 3; j++) m += (c[j] == q[0]) + (c[j] == q[1]) + (c[j] == q[2]);
        if (m == 3) found = 1, nmatch++;
      }
      for (LmInt b = 0; b < w->nbtri && !found; b++) {
        const LmInt *q = &w->btri[3 * b];
        int m = 0;
        for (int j = 0; j < 3; j++) m += (c[j] == q[0]) + (c[j] == q[1]) + (c[j] == q[2]);
        if (m == 3) found = 1;
      }
      if (!found) nloose++;
      if (fabs(w->xyz[3 * c[0] + 2] - z1) + fabs(w->xyz[3 * c[1] + 2] - z1) + fabs(w->xyz[3 * c[2] + 2] - z1) == 0) nint++;
    }
  LM_EXPECT(nloose == 0, "%d tet boundary faces are neither boundary triangles nor prism tops", (int)nloose);
  LM_EXPECT(nmatch == w->nprism && nint == w->nprism, "the interface: %d tet faces on prism tops, %d on z = z1, %d prisms", (int)nmatch, (int)nint, (int)w->nprism);
  {
    LmMeshMetricStats st;
    PetscCall(LmMeshComputeMetricStats(w, mo, &st));
    LM_EXPECT(st.ninverted == 0, "prism case: %d inverted tets", (int)st.ninverted);
  }
  PetscCall(PetscFree(adj));
  PetscCall(PetscFree(met));
  PetscCall(PetscFree(mo));
  PetscCall(LmAdaptDestroy(&ad));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmVolumeDestroy(&w));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LM_TEST_BEGIN(argc, argv);
  LM_TRY(test_split_collapse());
  LM_TRY(test_swaps());
  LM_TRY(test_smooth());
  LM_TRY(test_cylinder());
  LM_TRY(test_prisms());
  LM_TEST_END();
}
