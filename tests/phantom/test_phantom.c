/* Phantoms: every phantom builds as one connected 2-manifold with the expected open ends, has the
 * dimensions of its specification, is deterministic for a seed (and changes with the seed when there
 * is noise), and shows real marching-cubes artefacts; the exact pipe is an exact cylinder. */
#include "lmphantom.h"
#include "lmtest.h"
#include "quality.h"
#include <math.h>
#include <string.h>

/* kappa = 2 r_in / R_circ of triangle t (the project's quality measure) */
static double kappa(LmSurface s, LmInt t) { return LmTriangleKappa(&s->xyz[3 * s->tri[3 * t]], &s->xyz[3 * s->tri[3 * t + 1]], &s->xyz[3 * s->tri[3 * t + 2]]); }

static double kappa_min(LmSurface s, double *frac_below)
{
  double mn = 1;
  LmInt  nb = 0;
  for (LmInt t = 0; t < s->ntri; t++) {
    double k = kappa(s, t);
    mn       = PetscMin(mn, k);
    nb += k < 0.3;
  }
  *frac_below = (double)nb / s->ntri;
  return mn;
}

/* mean distance to the end centre of the vertices on the end plane (the boundary loop), and their number */
static void end_loop(LmSurface s, const LmPhantomEnd *e, double tol, double *meanr, LmInt *n)
{
  double sum = 0;
  *n         = 0;
  for (LmInt v = 0; v < s->np; v++) {
    double w[3];
    LmSub3(&s->xyz[3 * v], e->center, w);
    if (PetscAbsReal(LmDot3(w, e->normal)) < tol && LmNorm3(w) < 2 * e->radius) {
      sum += LmNorm3(w);
      (*n)++;
    }
  }
  *meanr = *n ? sum / *n : 0;
}

static PetscBool same_surface(LmSurface a, LmSurface b)
{
  if (a->np != b->np || a->ntri != b->ntri) return PETSC_FALSE;
  return memcmp(a->xyz, b->xyz, sizeof(double) * 3 * a->np) == 0 && memcmp(a->tri, b->tri, sizeof(LmInt) * 3 * a->ntri) == 0 ? PETSC_TRUE : PETSC_FALSE;
}

/* the generic checks of one voxelised phantom; returns the surface in *out (or destroys it) */
static PetscErrorCode check_phantom(LmPhantomType type, double spacing, int nloops, LmSurface *out)
{
  LmPhantomOptions  o;
  LmPhantomInfo     info;
  LmSurface         s = NULL, c = NULL;
  LmSurfaceTopology t;
  const char       *nm = LmPhantomTypeName(type);
  double            below, kmin, h;

  PetscFunctionBegin;
  PetscCall(LmPhantomOptionsDefault(type, &o));
  o.spacing = spacing;
  h         = spacing;
  PetscCall(LmPhantomGenerate(&o, &s, &info));
  PetscCall(LmSurfaceCheck(s));
  PetscCall(LmSurfaceComputeTopology(s, &t));
  LM_EXPECT(t.nnonmanifold_edges == 0 && t.ninconsistent_edges == 0, "%s: %d non-manifold, %d inconsistent edges", nm, (int)t.nnonmanifold_edges, (int)t.ninconsistent_edges);
  LM_EXPECT(t.ncomponents == 1 && t.genus == 0, "%s: %d components, genus %d", nm, (int)t.ncomponents, (int)t.genus);
  LM_EXPECT(t.nboundary_loops == nloops && info.nends == nloops, "%s: %d boundary loops, %d ends, expected %d", nm, (int)t.nboundary_loops, (int)info.nends, nloops);
  LM_EXPECT(t.nused_points == s->np, "%s: %d of %d points used", nm, (int)t.nused_points, (int)s->np);
  /* each open end: a planar loop on the cut plane whose mean radius is the tube's within a voxel */
  for (int k = 0; k < info.nends; k++) {
    double mr;
    LmInt  n;
    end_loop(s, &info.end[k], 0.02 * h, &mr, &n);
    LM_EXPECT(n >= 12 && PetscAbsReal(mr - info.end[k].radius) < h, "%s end %s: %d loop vertices, mean radius %g vs %g", nm, info.end[k].name, (int)n, mr, info.end[k].radius);
  }
  /* real marching-cubes artefacts: slivers and many poor triangles */
  kmin = kappa_min(s, &below);
  LM_EXPECT(kmin < 0.02 && below > 0.02, "%s: kappa min %g, fraction below 0.3 %g (expected MC slivers)", nm, kmin, below);
  /* the surface follows the implicit model within a voxel */
  {
    LmPhantomModel m;
    double         sum = 0, mx = 0;
    PetscCall(LmPhantomModelCreate(&o, &m));
    for (LmInt v = 0; v < s->np; v++) {
      double phi;
      PetscCall(LmPhantomModelEvaluate(m, &s->xyz[3 * v], &phi));
      sum += PetscAbsReal(phi);
      mx = PetscMax(mx, PetscAbsReal(phi));
    }
    LM_EXPECT(sum / s->np < 0.3 * h && mx < 1.5 * h, "%s: |phi| at the vertices mean %g max %g (h = %g)", nm, sum / s->np, mx, h);
    PetscCall(LmPhantomModelDestroy(&m));
  }
  /* closed variant: the marching-cubes caps */
  o.open = PETSC_FALSE;
  PetscCall(LmPhantomGenerate(&o, &c, NULL));
  PetscCall(LmSurfaceComputeTopology(c, &t));
  LM_EXPECT(t.nboundary_edges == 0 && t.nnonmanifold_edges == 0 && t.ncomponents == 1 && t.genus == 0 && t.volume > 0, "%s closed: %d boundary, %d non-manifold edges, %d components, genus %d, volume %g", nm, (int)t.nboundary_edges, (int)t.nnonmanifold_edges, (int)t.ncomponents, (int)t.genus, t.volume);
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "%-12s h %.2f: %7d triangles, kappa min %.2e, %.1f%% below 0.3, %.2f s\n", nm, h, (int)s->ntri, kmin, 100 * below, info.time_total));
  PetscCall(LmSurfaceDestroy(&c));
  if (out) *out = s;
  else PetscCall(LmSurfaceDestroy(&s));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmSurface         s = NULL, a = NULL, b = NULL;
  LmPhantomOptions  o;
  LmPhantomInfo     info;
  LmSurfaceTopology t;

  LM_TEST_BEGIN(argc, argv);

  /* pipe: mean radius within a voxel of 5, cut exactly at z = 0 and 60 */
  LM_TRY(check_phantom(LM_PHANTOM_PIPE, 0.5, 2, &s));
  {
    double sum = 0, zmin = 1e30, zmax = -1e30;
    for (LmInt v = 0; v < s->np; v++) {
      sum += hypot(s->xyz[3 * v], s->xyz[3 * v + 1]);
      zmin = PetscMin(zmin, s->xyz[3 * v + 2]);
      zmax = PetscMax(zmax, s->xyz[3 * v + 2]);
    }
    LM_EXPECT(PetscAbsReal(sum / s->np - 5) < 0.5, "pipe mean radius %g", sum / s->np);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "pipe mean radius %.4f (5 expected)\n", sum / s->np));
    LM_EXPECT(PetscAbsReal(zmin) < 0.01 && PetscAbsReal(zmax - 60) < 0.01, "pipe z range [%g, %g]", zmin, zmax);
  }
  LM_TRY(LmSurfaceDestroy(&s));

  /* arch: 5 ends, adult dimensions */
  LM_TRY(check_phantom(LM_PHANTOM_ARCH, 1.0, 5, &s));
  LM_TRY(LmSurfaceComputeTopology(s, &t));
  LM_EXPECT(PetscAbsReal(t.bbox[2] + 60) < 1.0 && t.bbox[5] > 120 && t.bbox[5] < 150, "arch z range [%g, %g]", t.bbox[2], t.bbox[5]);
  LM_EXPECT(t.bbox[3] - t.bbox[0] > 50 && t.bbox[3] - t.bbox[0] < 110 && t.bbox[4] - t.bbox[1] > 70 && t.bbox[4] - t.bbox[1] < 130, "arch x, y extents %g, %g", t.bbox[3] - t.bbox[0], t.bbox[4] - t.bbox[1]);
  LM_EXPECT(t.area > 20000 && t.area < 30000, "arch area %g mm^2", t.area);
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_ARCH, &o));
  o.spacing = 1.0;
  LM_TRY(LmPhantomGenerate(&o, &s, &info));
  {
    const double want[5] = {15.0, 10.5, 6.0, 3.7, 4.7}; /* root, descending, innominate, LCCA, LSA */
    for (int k = 0; k < 5; k++) LM_EXPECT(PetscAbsReal(info.end[k].radius - want[k]) < 0.05, "arch end %d radius %g, expected %g", k, info.end[k].radius, want[k]);
    LM_EXPECT(!strcmp(info.end[0].name, "inlet") && !strcmp(info.end[4].name, "outlet_4"), "arch end names %s, %s", info.end[0].name, info.end[4].name);
  }
  LM_TRY(LmSurfaceDestroy(&s));

  /* bifurcation: 3 ends; a gap of 1.2 mm between the daughters is kept open at h = 0.3 */
  LM_TRY(check_phantom(LM_PHANTOM_BIFURCATION, 0.4, 3, NULL));
  LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_BIFURCATION, &o));
  o.gap     = 1.2;
  o.spacing = 0.3;
  LM_TRY(LmPhantomGenerate(&o, &s, NULL));
  LM_TRY(LmSurfaceComputeTopology(s, &t));
  LM_EXPECT(t.nboundary_loops == 3 && t.nnonmanifold_edges == 0 && t.genus == 0, "gap 1.2: %d loops, %d non-manifold edges, genus %d", (int)t.nboundary_loops, (int)t.nnonmanifold_edges, (int)t.genus);
  {
    /* in the parallel section, the lateral gap between the ECA (x < -2) and the ICA (x > -2) walls near y = 0 */
    double eca = -1e30, ica = 1e30, mid = -6 + 2.25 + 0.6;
    for (LmInt v = 0; v < s->np; v++) {
      const double *x = &s->xyz[3 * v];
      if (x[2] < 25 || x[2] > 40 || PetscAbsReal(x[1]) > 0.6) continue;
      if (x[0] < mid) eca = PetscMax(eca, x[0]);
      else ica = PetscMin(ica, x[0]);
    }
    LM_EXPECT(ica - eca > 0.7 && ica - eca < 1.7, "gap 1.2: measured gap %g mm", ica - eca);
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "bifurcation -phantom_gap 1.2 (h 0.3): measured gap %.3f mm\n", ica - eca));
  }
  LM_TRY(LmSurfaceDestroy(&s));
  o.gap          = 0;
  o.crotch_round = PETSC_FALSE;
  o.spacing      = 0.4;
  LM_TRY(LmPhantomGenerate(&o, &s, NULL));
  LM_TRY(LmSurfaceComputeTopology(s, &t));
  LM_EXPECT(t.nboundary_loops == 3 && t.nnonmanifold_edges == 0 && t.genus == 0 && t.ncomponents == 1, "sharp crotch: %d loops, %d non-manifold edges, genus %d", (int)t.nboundary_loops, (int)t.nnonmanifold_edges, (int)t.genus);
  LM_TRY(LmSurfaceDestroy(&s));

  /* aneurysm: 2 ends; the sac (diameter 9, centre 5.6 mm off the parent axis on the outer bend) */
  LM_TRY(check_phantom(LM_PHANTOM_ANEURYSM, 0.25, 2, &s));
  LM_TRY(LmSurfaceComputeTopology(s, &t));
  {
    const double c[3] = {(8 + 5.6) * sqrt(0.5), 0, 8 - (8 + 5.6) * sqrt(0.5)};
    const double n[3] = {sqrt(0.5), 0, -sqrt(0.5)}; /* outward normal of the bend there */
    double       sum = 0;
    LmInt        cnt = 0;
    for (LmInt v = 0; v < s->np; v++) {
      double w[3];
      LmSub3(&s->xyz[3 * v], c, w);
      if (LmDot3(w, n) < 1.0) continue; /* the dome, away from the parent */
      sum += LmNorm3(w);
      cnt++;
    }
    LM_EXPECT(cnt > 500 && PetscAbsReal(sum / cnt - 4.5) < 0.25, "aneurysm sac: %d dome vertices, mean radius %g", (int)cnt, cnt ? sum / cnt : 0);
    LM_EXPECT(t.bbox[5] > 31.9 && t.bbox[0] < -24.9, "aneurysm bbox [%g .. %g]", t.bbox[0], t.bbox[5]);
  }
  LM_TRY(LmSurfaceDestroy(&s));

  /* determinism: same seed, same surface; another seed, another surface */
  LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_ANEURYSM, &o));
  o.spacing = 0.4;
  LM_TRY(LmPhantomGenerate(&o, &a, NULL));
  LM_TRY(LmPhantomGenerate(&o, &b, NULL));
  LM_EXPECT(same_surface(a, b), "same seed: different surfaces (%d/%d points)", (int)a->np, (int)b->np);
  LM_TRY(LmSurfaceDestroy(&b));
  o.seed = 2;
  LM_TRY(LmPhantomGenerate(&o, &b, NULL));
  LM_EXPECT(!same_surface(a, b), "another seed with noise %g: identical surfaces", o.noise);
  LM_TRY(LmSurfaceDestroy(&b));
  o.noise = 0;
  LM_TRY(LmPhantomGenerate(&o, &b, NULL));
  LM_TRY(LmSurfaceDestroy(&a));
  o.seed = 7;
  LM_TRY(LmPhantomGenerate(&o, &a, NULL));
  LM_EXPECT(same_surface(a, b), "no noise: the seed should not matter");
  LM_TRY(LmSurfaceDestroy(&a));
  LM_TRY(LmSurfaceDestroy(&b));

  /* -phantom_scale: the same triangulation, scaled */
  LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_PIPE, &o));
  LM_TRY(LmPhantomGenerate(&o, &a, NULL));
  o.scale = 0.1;
  LM_TRY(LmPhantomGenerate(&o, &b, NULL));
  {
    double err = 0;
    if (a->np == b->np && a->ntri == b->ntri)
      for (LmInt k = 0; k < 3 * a->np; k++) err = PetscMax(err, PetscAbsReal(0.1 * a->xyz[k] - b->xyz[k]));
    LM_EXPECT(a->np == b->np && a->ntri == b->ntri && err < 1e-9, "scale 0.1: %d/%d points, %d/%d triangles, coordinate error %g", (int)a->np, (int)b->np, (int)a->ntri, (int)b->ntri, err);
  }
  LM_TRY(LmSurfaceDestroy(&a));
  LM_TRY(LmSurfaceDestroy(&b));

  /* binary label map (blur 0): every vertex at an edge midpoint, the full staircase */
  LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_PIPE, &o));
  o.blur  = 0;
  o.noise = 0;
  LM_TRY(LmPhantomGenerate(&o, &s, NULL));
  {
    /* all coordinates are on the grid or half-way between grid nodes: differences are multiples of h/2 */
    LmInt         nmid = 0, nin = 0;
    const double *x0   = NULL;
    for (LmInt v = 0; v < s->np; v++) {
      const double *x = &s->xyz[3 * v];
      int           ok = 1;
      if (x[2] < 1 || x[2] > 59) continue; /* the cut planes */
      if (!x0) x0 = x;
      nin++;
      for (int d = 0; d < 3; d++) {
        double q = (x[d] - x0[d]) / 0.25;
        ok &= PetscAbsReal(q - floor(q + 0.5)) < 1e-6;
      }
      nmid += ok;
    }
    LM_EXPECT(nin > 1000 && nmid == nin, "binary pipe: %d of %d vertices at edge midpoints", (int)nmid, (int)nin);
  }
  {
    double below, kmin = kappa_min(s, &below);
    LM_EXPECT(kmin > 0.1, "binary MC has no slivers: kappa min %g", kmin);
  }
  LM_TRY(LmSurfaceDestroy(&s));

  /* exact pipe: vertices exactly on r = 5, good triangles; capped: closed, tagged, volume pi r^2 L */
  LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_PIPE, &o));
  o.exact = PETSC_TRUE;
  LM_TRY(LmPhantomGenerate(&o, &s, &info));
  LM_TRY(LmSurfaceComputeTopology(s, &t));
  {
    double err = 0, below, kmin = kappa_min(s, &below);
    for (LmInt v = 0; v < s->np; v++) err = PetscMax(err, PetscAbsReal(hypot(s->xyz[3 * v], s->xyz[3 * v + 1]) - 5));
    LM_EXPECT(err < 1e-12, "exact pipe radius error %g", err);
    LM_EXPECT(kmin > 0.9, "exact pipe kappa min %g", kmin);
    LM_EXPECT(t.nboundary_loops == 2 && t.nnonmanifold_edges == 0 && t.ninconsistent_edges == 0 && t.genus == 0 && t.ncomponents == 1, "exact open pipe: %d loops, genus %d", (int)t.nboundary_loops, (int)t.genus);
    LM_EXPECT(PetscAbsReal(t.bbox[2]) < 1e-12 && PetscAbsReal(t.bbox[5] - 60) < 1e-12, "exact pipe z [%g, %g]", t.bbox[2], t.bbox[5]);
  }
  LM_TRY(LmSurfaceDestroy(&s));
  o.open = PETSC_FALSE;
  LM_TRY(LmPhantomGenerate(&o, &s, &info));
  LM_TRY(LmSurfaceComputeTopology(s, &t));
  {
    double below, kmin = kappa_min(s, &below), vex = PETSC_PI * 25 * 60;
    LmInt  nin = 0, nout = 0;
    for (LmInt k = 0; k < s->ntri; k++) {
      nin += s->tag[k] == LM_TAG_INLET;
      nout += s->tag[k] == LM_TAG_OUTLET0 + 1;
    }
    LM_EXPECT(t.nboundary_edges == 0 && t.nnonmanifold_edges == 0 && t.ninconsistent_edges == 0 && t.genus == 0, "capped exact pipe: %d boundary edges, genus %d", (int)t.nboundary_edges, (int)t.genus);
    LM_EXPECT(PetscAbsReal(t.volume - vex) < 0.01 * vex, "capped exact pipe volume %g vs %g", t.volume, vex);
    LM_EXPECT(nin > 0 && nout > 0 && !strcmp(LmTagTableName(&s->tags, LM_TAG_INLET), "inlet"), "caps tagged: %d inlet, %d outlet triangles", (int)nin, (int)nout);
    LM_EXPECT(kmin > 0.3, "capped exact pipe kappa min %g", kmin);
  }
  LM_TRY(LmSurfaceDestroy(&s));

  /* bad options give an error, not a surface */
  {
    LmPhantomType  ty;
    PetscErrorCode e;
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    e = LmPhantomTypeFromName("heart", &ty);
    LM_EXPECT(e != 0, "unknown phantom accepted");
    LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_ARCH, &o));
    o.spacing = -1;
    e         = LmPhantomGenerate(&o, &s, NULL);
    LM_EXPECT(e != 0, "negative spacing accepted");
    LM_TRY(LmSurfaceDestroy(&s));
    LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_ANEURYSM, &o));
    o.spacing = 5; /* coarser than the 4 mm artery: the ends would be lost */
    e         = LmPhantomGenerate(&o, &s, NULL);
    LM_EXPECT(e != 0, "aneurysm at spacing 5 accepted");
    LM_TRY(LmSurfaceDestroy(&s));
    LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_ARCH, &o));
    o.exact = PETSC_TRUE;
    e       = LmPhantomGenerate(&o, &s, NULL);
    LM_EXPECT(e != 0, "exact arch accepted");
    LM_TRY(LmSurfaceDestroy(&s));
    PetscCall(PetscPopErrorHandler());
  }
  LM_TEST_END();
}
