/* Repair: each operation on synthetic meshes (duplicate points, degenerate / duplicate / flipped triangles,
 * non-manifold edges and vertices, small pieces, holes, open ends, a torus), then bad input. */
#include "lmrepair.h"
#include "lmtest.h"
#include <math.h>

/* octahedron, outward */
static PetscErrorCode octahedron(LmSurface *s, double shift)
{
  const double p[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const LmInt  t[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(s));
  for (int i = 0; i < 6; i++) {
    double x[3] = {p[i][0] + shift, p[i][1], p[i][2]};
    PetscCall(LmSurfaceAddPoint(*s, x, NULL));
  }
  for (int i = 0; i < 8; i++) PetscCall(LmSurfaceAddTriangle(*s, t[i][0], t[i][1], t[i][2], 0, NULL));
  PetscFunctionReturn(0);
}

/* append a tube along z, radius r0 at z=0 to r1 at z=len, nu around, nv along; open ends; outward */
static PetscErrorCode tube(LmSurface s, LmInt nu, LmInt nv, double r0, double r1, double len, double x0)
{
  LmInt off = s->np;

  PetscFunctionBegin;
  for (LmInt j = 0; j <= nv; j++)
    for (LmInt i = 0; i < nu; i++) {
      double r = r0 + (r1 - r0) * j / nv, a = 2 * PETSC_PI * i / nu, x[3] = {x0 + r * cos(a), r * sin(a), len * j / nv};
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
    }
  for (LmInt j = 0; j < nv; j++)
    for (LmInt i = 0; i < nu; i++) {
      LmInt a = off + j * nu + i, b = off + j * nu + (i + 1) % nu, c = a + nu, d = b + nu;
      PetscCall(LmSurfaceAddTriangle(s, a, b, d, 0, NULL));
      PetscCall(LmSurfaceAddTriangle(s, a, d, c, 0, NULL));
    }
  PetscFunctionReturn(0);
}

static PetscErrorCode torus(LmSurface s, LmInt nu, LmInt nv, double R, double r)
{
  PetscFunctionBegin;
  for (LmInt j = 0; j < nv; j++)
    for (LmInt i = 0; i < nu; i++) {
      double u = 2 * PETSC_PI * i / nu, v = 2 * PETSC_PI * j / nv, x[3] = {(R + r * cos(v)) * cos(u), (R + r * cos(v)) * sin(u), r * sin(v)};
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
    }
  for (LmInt j = 0; j < nv; j++)
    for (LmInt i = 0; i < nu; i++) {
      LmInt a = j * nu + i, b = j * nu + (i + 1) % nu, c = ((j + 1) % nv) * nu + i, d = ((j + 1) % nv) * nu + (i + 1) % nu;
      PetscCall(LmSurfaceAddTriangle(s, a, b, d, 0, NULL));
      PetscCall(LmSurfaceAddTriangle(s, a, d, c, 0, NULL));
    }
  PetscFunctionReturn(0);
}

/* triangle soup: 3 fresh points per triangle, perturbed by eps */
static PetscErrorCode soup(LmSurface s, double eps)
{
  LmSurface c;

  PetscFunctionBegin;
  PetscCall(LmSurfaceDuplicate(s, &c));
  s->np = 0;
  PetscCall(LmSurfaceReserve(s, 3 * c->ntri, c->ntri));
  for (LmInt t = 0; t < c->ntri; t++)
    for (int i = 0; i < 3; i++) {
      double x[3];
      for (int d = 0; d < 3; d++) x[d] = c->xyz[3 * (size_t)c->tri[3 * t + i] + d] + eps * sin(7.0 * t + 3 * i + d);
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
      s->tri[3 * t + i] = 3 * t + i;
    }
  PetscCall(LmSurfaceInvalidate(s));
  PetscCall(LmSurfaceDestroy(&c));
  PetscFunctionReturn(0);
}

/* closed, manifold, consistently outward; no two used points at the same place */
static PetscBool closed_outward(LmSurface s, LmSurfaceTopology *t)
{
  if (LmSurfaceComputeTopology(s, t)) return PETSC_FALSE;
  return t->nboundary_edges == 0 && t->nnonmanifold_edges == 0 && t->ninconsistent_edges == 0 && t->volume > 0;
}

static PetscBool coincident_points(LmSurface s)
{
  LmSurface c;
  LmInt     n = 0;
  if (LmSurfaceDuplicate(s, &c)) return PETSC_TRUE;
  if (LmRepairWeld(c, 0, &n)) n = 1;
  LmSurfaceDestroy(&c);
  return n > 0;
}

int main(int argc, char **argv)
{
  LmSurface         s = NULL;
  LmSurfaceTopology t;
  LmRepair          r = NULL;
  LmInt             a, b, c, d;

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(LmRepairCreate(&r));
  /* weld: a triangle soup with 1e-9 noise comes back as the 6-point octahedron */
  LM_TRY(octahedron(&s, 0));
  LM_TRY(soup(s, 1e-9));
  LM_TRY(LmRepairWeld(s, 1e-7 * 2 * sqrt(2.0), &a));
  LM_EXPECT(s->np == 6 && a == 18, "weld: %d points left, %d merged (expected 6, 18)", (int)s->np, (int)a);
  LM_EXPECT(closed_outward(s, &t), "welded octahedron closed and outward");
  LM_TRY(LmSurfaceDestroy(&s));
  /* weld tolerance is respected: points 1e-3 apart stay apart at tol 1e-4 */
  LM_TRY(octahedron(&s, 0));
  LM_TRY(soup(s, 1e-3));
  LM_TRY(LmRepairWeld(s, 1e-5, &a));
  LM_EXPECT(a == 0 && s->np == 24, "weld below the noise merges nothing: %d merged", (int)a);
  LM_TRY(LmSurfaceDestroy(&s));
  /* degenerate: repeated-vertex triangle + an exactly collinear "cap" triangle on a split edge + a duplicate */
  LM_TRY(octahedron(&s, 0));
  {
    double m[3] = {0.5, 0.5, 0};
    LmInt  im;
    LM_TRY(LmSurfaceAddPoint(s, m, &im));
    s->tri[0] = 0; s->tri[1] = im; s->tri[2] = 4;            /* (0,2,4) -> (0,m,4) */
    LM_TRY(LmSurfaceAddTriangle(s, im, 2, 4, 0, NULL));      /* (m,2,4) */
    LM_TRY(LmSurfaceAddTriangle(s, 0, 2, im, 0, NULL));      /* collinear (0,2,m) closes the crack */
    LM_TRY(LmSurfaceAddTriangle(s, 1, 1, 3, 0, NULL));       /* repeated vertex */
    LM_TRY(LmSurfaceAddTriangle(s, 4, 1, 2, 0, NULL));       /* duplicate of (2,1,4), reversed */
    LM_TRY(LmSurfaceComputeTopology(s, &t));
    LM_EXPECT(t.nnonmanifold_edges > 0, "the duplicate makes non-manifold edges before repair");
    LM_TRY(LmRepairRemoveDegenerate(s, &a, &b, &c, &d));
    LM_EXPECT(a == 1 && b == 1 && c == 0 && d == 1, "degenerate: repeated %d, flipped %d, dropped %d, duplicate %d", (int)a, (int)b, (int)c, (int)d);
    LM_EXPECT(s->ntri == 10 && closed_outward(s, &t), "after the flip: %d triangles, %d boundary edges", (int)s->ntri, (int)t.nboundary_edges);
  }
  LM_TRY(LmSurfaceDestroy(&s));
  /* a closed surface with one small hole: filled, not capped */
  LM_TRY(octahedron(&s, 0));
  s->ntri--;
  LM_TRY(LmRepairApply(r, s));
  LM_EXPECT(r->report.nholes == 1 && r->report.ncaps == 0 && closed_outward(s, &t), "octahedron with a hole: %d holes, %d caps", (int)r->report.nholes, (int)r->report.ncaps);
  LM_TRY(LmSurfaceDestroy(&s));
  /* orientation: three flipped faces and the whole surface inside out */
  LM_TRY(octahedron(&s, 0));
  for (LmInt k = 0; k < s->ntri; k++) {
    LmInt tmp = s->tri[3 * k + 1];
    if (k == 1 || k == 4 || k == 6) continue;
    s->tri[3 * k + 1] = s->tri[3 * k + 2];
    s->tri[3 * k + 2] = tmp;
  }
  LM_TRY(LmRepairOrient(s, &a, &b, &c));
  LM_EXPECT(closed_outward(s, &t) && c == 0 && fabs(t.volume - 4.0 / 3) < 1e-12, "orient: volume %g, %d inconsistent", t.volume, (int)t.ninconsistent_edges);
  LM_EXPECT(a == 5, "orient: %d triangles flipped (expected 5)", (int)a);
  LM_TRY(LmSurfaceDestroy(&s));
  /* orientation of an open tube uses the virtual caps */
  LM_TRY(LmSurfaceCreate(&s));
  LM_TRY(tube(s, 16, 8, 1, 1, 4, 0));
  for (LmInt k = 0; k < s->ntri; k++) {
    LmInt tmp = s->tri[3 * k + 1];
    s->tri[3 * k + 1] = s->tri[3 * k + 2];
    s->tri[3 * k + 2] = tmp;
  }
  LM_TRY(LmRepairOrient(s, &a, &b, &c));
  LM_EXPECT(b == 1 && a == s->ntri, "inside-out open tube turned outward: %d flipped, %d components", (int)a, (int)b);
  LM_TRY(LmSurfaceDestroy(&s));
  /* non-manifold: two octahedra sharing an edge (4 triangles on it) and a third touching at a vertex */
  LM_TRY(octahedron(&s, 0));
  {
    LmSurface o2;
    LM_TRY(octahedron(&o2, 0));
    /* rotate o2 by 90 degrees about the x axis around point 0 moved to share edge (0,4)?  simpler: mirror
       o2 to x in [1,3] so it shares point (1,0,0), then glue a second copy sharing edge 0-4 */
    LmInt off = s->np;
    for (LmInt i = 0; i < o2->np; i++) {
      double x[3] = {2 - o2->xyz[3 * i], o2->xyz[3 * i + 1], o2->xyz[3 * i + 2]};
      LM_TRY(LmSurfaceAddPoint(s, x, NULL));
    }
    for (LmInt k = 0; k < o2->ntri; k++) /* mirrored: reverse */
      LM_TRY(LmSurfaceAddTriangle(s, off + o2->tri[3 * k], off + o2->tri[3 * k + 2], off + o2->tri[3 * k + 1], 0, NULL));
    /* a fin: two triangles on edge (0,4) of the first octahedron making a thin closed wedge with it */
    double q[3] = {1.5, 0, 1.5};
    LmInt  iq;
    LM_TRY(LmSurfaceAddPoint(s, q, &iq));
    LM_TRY(LmSurfaceAddTriangle(s, 0, iq, 4, 0, NULL));
    LM_TRY(LmSurfaceDestroy(&o2));
    LM_TRY(LmRepairWeld(s, 1e-9, &a)); /* the touching point becomes one point: a non-manifold vertex */
    LM_TRY(LmSurfaceComputeTopology(s, &t));
    LM_EXPECT(a == 1 && t.nnonmanifold_edges == 1, "glued: %d welded, %d non-manifold edges", (int)a, (int)t.nnonmanifold_edges);
    LM_TRY(LmRepairSplitNonManifold(s, &a, &b));
    LM_TRY(LmSurfaceComputeTopology(s, &t));
    LM_EXPECT(a == 1 && b >= 1 && t.nnonmanifold_edges == 0, "split: %d edges cut, %d points added, %d non-manifold left", (int)a, (int)b, (int)t.nnonmanifold_edges);
    LM_EXPECT(!coincident_points(s), "split copies are moved apart");
  }
  LM_TRY(LmSurfaceDestroy(&s));
  /* the whole pipeline on that: closed, 2 octahedra kept, fin's tiny piece handled */
  LM_TRY(octahedron(&s, 0));
  {
    LmSurface o2;
    LM_TRY(octahedron(&o2, 2.0));
    LmInt off = s->np;
    for (LmInt i = 0; i < o2->np; i++) LM_TRY(LmSurfaceAddPoint(s, &o2->xyz[3 * i], NULL));
    for (LmInt k = 0; k < o2->ntri; k++) LM_TRY(LmSurfaceAddTriangle(s, off + o2->tri[3 * k], off + o2->tri[3 * k + 1], off + o2->tri[3 * k + 2], 0, NULL));
    LM_TRY(LmSurfaceDestroy(&o2));
    /* a tiny far-away tetrahedron: a small component */
    double tp[4][3] = {{10, 10, 10}, {10.01, 10, 10}, {10, 10.01, 10}, {10, 10, 10.01}};
    off = s->np;
    for (int i = 0; i < 4; i++) LM_TRY(LmSurfaceAddPoint(s, tp[i], NULL));
    LM_TRY(LmSurfaceAddTriangle(s, off, off + 2, off + 1, 0, NULL));
    LM_TRY(LmSurfaceAddTriangle(s, off, off + 1, off + 3, 0, NULL));
    LM_TRY(LmSurfaceAddTriangle(s, off, off + 3, off + 2, 0, NULL));
    LM_TRY(LmSurfaceAddTriangle(s, off + 1, off + 2, off + 3, 0, NULL));
    LM_TRY(LmRepairApply(r, s));
    LM_EXPECT(r->report.nwelded == 1 && r->report.nsplit_vertices == 1 && r->report.ncomponents_removed == 1, "pipeline: welded %d, split %d, removed %d components", (int)r->report.nwelded, (int)r->report.nsplit_vertices, (int)r->report.ncomponents_removed);
    LM_EXPECT(closed_outward(s, &t) && t.ncomponents == 2 && !coincident_points(s), "pipeline output closed with 2 components: %d", (int)t.ncomponents);
  }
  LM_TRY(LmSurfaceDestroy(&s));
  /* holes and open ends: a tapered tube (r 1 -> 0.6) with a small hole in its wall */
  LM_TRY(LmSurfaceCreate(&s));
  LM_TRY(tube(s, 48, 60, 1, 0.6, 8, 0));
  { /* drop two adjacent wall triangles in the middle (the last two take their places): a hole of 4 edges */
    LmInt k0 = 2 * (30 * 48 + 5);
    for (int i = 0; i < 6; i++) s->tri[3 * k0 + i] = s->tri[3 * (s->ntri - 2) + i];
    s->ntri -= 2;
    LM_TRY(LmSurfaceInvalidate(s));
  }
  {
    LmSurface o;
    LM_TRY(LmSurfaceDuplicate(s, &o));
    LM_TRY(LmRepairApply(r, s));
    LM_EXPECT(r->report.nholes == 1 && r->report.ncaps == 2, "tube: %d holes, %d caps", (int)r->report.nholes, (int)r->report.ncaps);
    LM_EXPECT(closed_outward(s, &t) && t.genus == 0, "capped tube closed, genus %d", (int)t.genus);
    if (r->report.ncaps == 2) {
      LM_EXPECT(r->report.caps[0].tag == LM_TAG_INLET && r->report.caps[0].center[2] < 1e-9 && fabs(r->report.caps[0].area - PETSC_PI) < 0.05 * PETSC_PI, "inlet is the larger end: z %g area %g", r->report.caps[0].center[2], r->report.caps[0].area);
      LM_EXPECT(r->report.caps[1].tag == LM_TAG_OUTLET0 + 1 && fabs(r->report.caps[1].normal[2] - 1) < 1e-6, "outlet_1 at the far end, normal +z (%g)", r->report.caps[1].normal[2]);
      LM_EXPECT(r->report.caps[0].ntri > 32, "cap refined with interior points: %d triangles", (int)r->report.caps[0].ntri);
      LM_EXPECT(!strcmp(LmTagTableName(&s->tags, LM_TAG_INLET), "inlet") && !strcmp(LmTagTableName(&s->tags, LM_TAG_OUTLET0 + 1), "outlet_1") && !strcmp(LmTagTableName(&s->tags, LM_TAG_WALL), "wall"), "tag names");
    }
    /* inlet point at the small end; and -repair_cap 0 */
    r->opt.inlet_point_set = PETSC_TRUE;
    r->opt.inlet_point[0] = r->opt.inlet_point[1] = 0;
    r->opt.inlet_point[2] = 9;
    LM_TRY(LmSurfaceDestroy(&s));
    LM_TRY(LmSurfaceDuplicate(o, &s));
    LM_TRY(LmRepairApply(r, s));
    LM_EXPECT(r->report.ncaps == 2 && r->report.caps[0].center[2] > 7.9, "inlet point selects the small end");
    r->opt.inlet_point_set = PETSC_FALSE;
    r->opt.cap             = PETSC_FALSE;
    LM_TRY(LmSurfaceDestroy(&s));
    LM_TRY(LmSurfaceDuplicate(o, &s));
    LM_TRY(LmRepairApply(r, s));
    LM_TRY(LmSurfaceComputeTopology(s, &t));
    LM_EXPECT(t.nboundary_loops == 2 && r->report.nholes == 1 && r->report.ncaps == 0, "-repair_cap 0: %d loops left open", (int)t.nboundary_loops);
    r->opt.cap = PETSC_TRUE;
    LM_TRY(LmSurfaceDestroy(&o));
  }
  LM_TRY(LmSurfaceDestroy(&s));
  /* genus and handles: a thin torus (meridian 2 pi 0.3 = 1.88) */
  LM_TRY(LmSurfaceCreate(&s));
  LM_TRY(torus(s, 60, 12, 3, 0.3));
  LM_TRY(LmRepairApply(r, s));
  LM_EXPECT(r->report.genus_out == 1 && r->report.nhandles == 0, "torus: genus %d", (int)r->report.genus_out);
  r->opt.max_handle = 1.5; /* shorter than the meridian: kept */
  LM_TRY(LmRepairApply(r, s));
  LM_EXPECT(r->report.genus_out == 1 && r->report.nhandles == 0, "torus with L=1.5: genus %d, %d handles", (int)r->report.genus_out, (int)r->report.nhandles);
  r->opt.max_handle = 3;
  LM_TRY(LmRepairApply(r, s));
  LM_EXPECT(r->report.genus_in == 1 && r->report.genus_out == 0 && r->report.nhandles == 1, "torus with L=3: genus %d -> %d, %d handles", (int)r->report.genus_in, (int)r->report.genus_out, (int)r->report.nhandles);
  if (r->report.nhandles == 1) LM_EXPECT(fabs(r->report.handles[0].length - 2 * PETSC_PI * 0.3) < 0.1, "handle loop length %g (meridian %g)", r->report.handles[0].length, 2 * PETSC_PI * 0.3);
  LM_EXPECT(closed_outward(s, &t) && !coincident_points(s) && t.genus == 0, "torus cut and capped: closed, genus %d", (int)t.genus);
  r->opt.max_handle = 0;
  LM_TRY(LmSurfaceDestroy(&s));
  /* a Moebius band (non-orientable): cut where the orientation conflicts, then closed */
  LM_TRY(LmSurfaceCreate(&s));
  {
    const LmInt n = 40;
    for (LmInt i = 0; i < n; i++)
      for (int j = 0; j < 2; j++) {
        double u = 2 * PETSC_PI * i / n, w = j ? 0.4 : -0.4, x[3] = {(2 + w * cos(u / 2)) * cos(u), (2 + w * cos(u / 2)) * sin(u), w * sin(u / 2)};
        LM_TRY(LmSurfaceAddPoint(s, x, NULL));
      }
    for (LmInt i = 0; i < n; i++) {
      LmInt a0 = 2 * i, a1 = 2 * i + 1, b0 = 2 * ((i + 1) % n), b1 = b0 + 1;
      if (i == n - 1) { /* the half twist: the band comes back upside down */
        LmInt tmp = b0;
        b0        = b1;
        b1        = tmp;
      }
      LM_TRY(LmSurfaceAddTriangle(s, a0, b0, b1, 0, NULL));
      LM_TRY(LmSurfaceAddTriangle(s, a0, b1, a1, 0, NULL));
    }
    LM_TRY(LmRepairApply(r, s));
    LM_EXPECT(r->report.nnonorientable > 0, "Moebius band detected as non-orientable (%d conflicts)", (int)r->report.nnonorientable);
    LM_EXPECT(closed_outward(s, &t), "Moebius band cut and closed: %d boundary, %d inconsistent", (int)t.nboundary_edges, (int)t.ninconsistent_edges);
  }
  LM_TRY(LmSurfaceDestroy(&s));
  /* self-intersections: two octahedra overlapping (centres 1 apart) are reported near the overlap */
  LM_TRY(octahedron(&s, 0));
  {
    LmSurface o2;
    LM_TRY(octahedron(&o2, 1.0));
    LmInt off = s->np;
    for (LmInt i = 0; i < o2->np; i++) LM_TRY(LmSurfaceAddPoint(s, &o2->xyz[3 * i], NULL));
    for (LmInt k = 0; k < o2->ntri; k++) LM_TRY(LmSurfaceAddTriangle(s, off + o2->tri[3 * k], off + o2->tri[3 * k + 1], off + o2->tri[3 * k + 2], 0, NULL));
    LM_TRY(LmSurfaceDestroy(&o2));
    LM_TRY(LmRepairApply(r, s));
    LM_EXPECT(r->report.nselfintersections > 0 && r->report.nintersections_listed > 0, "overlapping octahedra: %d self-intersections", (int)r->report.nselfintersections);
    if (r->report.nintersections_listed > 0) LM_EXPECT(r->report.intersections[0].x[0] > 0 - 1e-9 && r->report.intersections[0].x[0] < 1 + 1e-9, "located in the overlap (x = %g)", r->report.intersections[0].x[0]);
  }
  LM_TRY(LmSurfaceDestroy(&s));
  /* bad input: empty, all degenerate, absurd options -> errors */
  LM_TRY(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
  LM_TRY(LmSurfaceCreate(&s));
  LM_EXPECT(LmRepairApply(r, s) != 0, "empty surface is an error");
  {
    double x[3] = {0, 0, 0};
    LM_TRY(LmSurfaceAddPoint(s, x, NULL));
    LM_TRY(LmSurfaceAddPoint(s, x, NULL));
    LM_TRY(LmSurfaceAddPoint(s, x, NULL));
    LM_TRY(LmSurfaceAddTriangle(s, 0, 1, 2, 0, NULL));
    LM_EXPECT(LmRepairApply(r, s) != 0, "a surface of degenerate triangles only is an error");
  }
  LM_TRY(LmSurfaceDestroy(&s));
  LM_EXPECT(LmRepairWeld(NULL, -1, NULL) != 0, "negative weld tolerance is an error");
  {
    const char *bad[][2] = {{"-repair_weld_tol", "-1"}, {"-repair_min_component", "2"}, {"-repair_max_hole", "-0.5"}, {"-repair_max_handle", "-3"}, {"-repair_inlet_point", "1,2"}, {"-repair_flat_angle", "400"}};
    for (int k = 0; k < 6; k++) {
      LmRepair r2;
      LM_TRY(LmRepairCreate(&r2));
      LM_TRY(PetscOptionsSetValue(NULL, bad[k][0], bad[k][1]));
      LM_EXPECT(LmRepairSetFromOptions(r2) != 0, "%s %s is refused", bad[k][0], bad[k][1]);
      LM_TRY(PetscOptionsClearValue(NULL, bad[k][0]));
      LM_TRY(LmRepairDestroy(&r2));
    }
  }
  LM_TRY(PetscPopErrorHandler());
  LM_TRY(LmRepairDestroy(&r));
  LM_TEST_END();
}
