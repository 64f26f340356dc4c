/* lumen adapt IN.mesh -adapt_metric M.sol -o OUT.mesh: anisotropic adaptation of a tet mesh to a
 * given vertex metric (medit .sol: 6 components per vertex = a tensor, or 1 = an isotropic size). */
#include "cli.h"
#include "lmio.h"
#include "lmadapt.h"
#include "lmsolver.h"
#include <stdlib.h>
#include <string.h>
#include <time.h>

const char LmCmdAdaptUsage[] = "usage: lumen adapt IN.mesh -adapt_metric M.sol -o OUT.mesh [-adapt_metric_out OUT.sol] [-adapt_* ...]\n"
                               "  Adapts the tetrahedra of IN (medit .mesh, .msh or .vtu) to the metric M (medit .sol with one\n"
                               "  symmetric tensor per vertex, or one isotropic size per vertex) by edge splits, collapses, swaps\n"
                               "  and smoothing in metric space; boundary points stay on IN's boundary surface (closest point,\n"
                               "  same tag; planar tags stay planar), face and region tags are kept, prism layers are kept as\n"
                               "  they are.  Prints the metric edge-length histogram and the quality before and after.\n"
                               "  -adapt_surface S: project boundary points onto the surface S instead (e.g. the remeshed wall).\n"
                               "  Without -adapt_metric: the loop solve -> metric -> adapt -> transfer (-adapt_cycles K,\n"
                               "  -adapt_complexity N, -adapt_bl ...) with the Navier-Stokes solver (-ns_* options); OUT is the\n"
                               "  last mesh, OUT_cycleK.mesh each intermediate one; -adapt_section x,y,z,nx,ny,nz [-adapt_section_ref x,y,z]\n"
                               "  writes OUT_cycleK_section.csv (WSS along the wall cut by that plane, as `lumen section`);\n"
                               "  -adapt_reference FINE.mesh then solves on FINE from the last solution (OUT_reference_section.csv).\n";

typedef struct {
  LmInt a, b, id;
} EdgeKey;

static int edge_cmp(const void *x, const void *y)
{
  const EdgeKey *p = (const EdgeKey *)x, *q = (const EdgeKey *)y;
  return p->a != q->a ? (p->a > q->a) - (p->a < q->a) : (p->b > q->b) - (p->b < q->b);
}

typedef struct {
  const char *out;
  LmNS        ns;         /* the last solve (kept for the WSS of the summary) */
  PetscBool   section;    /* -adapt_section x,y,z,nx,ny,nz given */
  double      plane[6], ref[3];
  PetscBool   hasref;
  LmNSStats   st;
  clock_t     c0;         /* processor clock at the start of the loop */
} LoopCtx;

/* base name of OUT without .mesh */
static PetscErrorCode out_base(const char *out, char *base, size_t len)
{
  size_t n;

  PetscFunctionBegin;
  PetscCall(PetscStrncpy(base, out, len));
  PetscCall(PetscStrlen(base, &n));
  if (n > 5 && !strcmp(base + n - 5, ".mesh")) base[n - 5] = 0;
  PetscFunctionReturn(0);
}

/* one flow solve; lumen's P2 order (vertices, then the edges of LmVolumeEdges) is mapped onto the
   solver's (LmNSGetNodes).  With have_guess the transferred field in u, p is the Newton initial guess
   (LmNSSetInitialGuess: Newton at the full Re, no Stokes solve). */
static PetscErrorCode loop_solve(void *ctx, LmVolume mesh, LmInt ne, const LmInt *edges, PetscBool have_guess, double *u, double *p)
{
  LoopCtx      *c = (LoopCtx *)ctx;
  LmNS          ns;
  LmInt         nv, ne2;
  const LmInt  *e2;
  const double *u2, *p2;
  EdgeKey      *k;
  LmInt        *map; /* lumen edge e -> solver edge */

  PetscFunctionBegin;
  PetscCall(LmNSDestroy(&c->ns));
  PetscCall(LmNSCreate(PETSC_COMM_WORLD, &ns));
  c->ns = ns;
  PetscCall(LmNSSetMesh(ns, mesh));
  PetscCall(LmNSSetFromOptions(ns));
  PetscCall(LmNSGetNodes(ns, &nv, &ne2, &e2));
  PetscCheck(nv == mesh->np && ne2 == ne, PETSC_COMM_SELF, PETSC_ERR_PLIB, "adapt: the solver has %d vertices and %d edges, the mesh %d and %d", (int)nv, (int)ne2, (int)mesh->np, (int)ne);
  PetscCall(PetscMalloc1((size_t)ne2 + 1, &k));
  PetscCall(PetscMalloc1((size_t)ne + 1, &map));
  for (LmInt e = 0; e < ne2; e++) k[e].a = PetscMin(e2[2 * e], e2[2 * e + 1]), k[e].b = PetscMax(e2[2 * e], e2[2 * e + 1]), k[e].id = e;
  qsort(k, (size_t)ne2, sizeof(EdgeKey), edge_cmp);
  for (LmInt e = 0; e < ne; e++) {
    EdgeKey key = {edges[2 * e], edges[2 * e + 1], 0}, *f = (EdgeKey *)bsearch(&key, k, (size_t)ne2, sizeof(EdgeKey), edge_cmp);
    PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_PLIB, "adapt: edge (%d,%d) is not among the solver's", (int)key.a, (int)key.b);
    map[e] = f->id;
  }
  PetscCall(PetscFree(k));
  if (have_guess) {
    double *g;
    PetscCall(PetscMalloc1(3 * ((size_t)nv + ne2), &g));
    PetscCall(PetscArraycpy(g, u, 3 * (size_t)nv));
    for (LmInt e = 0; e < ne; e++)
      for (int d = 0; d < 3; d++) g[3 * (nv + map[e]) + d] = u[3 * (nv + e) + d];
    PetscCall(LmNSSetInitialGuess(ns, g, p));
    PetscCall(PetscFree(g));
  }
  PetscCall(LmNSSolve(ns));
  PetscCall(LmNSGetStats(ns, &c->st));
  PetscCall(LmNSGetSolution(ns, &nv, &ne2, &e2, &u2, &p2));
  PetscCall(PetscArraycpy(u, u2, 3 * (size_t)nv));
  PetscCall(PetscArraycpy(p, p2, (size_t)nv));
  for (LmInt e = 0; e < ne; e++)
    for (int d = 0; d < 3; d++) u[3 * (nv + e) + d] = u2[3 * (nv + map[e]) + d];
  PetscCall(PetscFree(map));
  PetscFunctionReturn(0);
}

/* per cycle: the mesh (OUT_cycleK.mesh), a line with elements, Newton iterations, solve time and the
   WSS summary, and with -adapt_section the WSS along the section (OUT_cycleK_section.csv, the columns
   of `lumen section`) */
static PetscErrorCode loop_summary(void *ctx, LmInt cycle, LmVolume mesh, LmInt ne, const LmInt *edges, const double *u, const double *p)
{
  LoopCtx    *c = (LoopCtx *)ctx;
  char        path[PETSC_MAX_PATH_LEN], base[PETSC_MAX_PATH_LEN];
  double      umax = 0, wmean = 0, wmax = 0;
  LmWallField w;
  LmInt       nsec = 0, nwtri;

  PetscFunctionBegin;
  (void)ne, (void)edges, (void)p;
  for (LmInt i = 0; i < mesh->np; i++) umax = PetscMax(umax, LmNorm3(&u[3 * i]));
  PetscCall(LmNSComputeWSS(c->ns, &w));
  nwtri = w.ntri;
  for (LmInt i = 0; i < w.nnode; i++) {
    double m = LmNorm3(&w.wss[3 * i]);
    wmean += m / w.nnode, wmax = PetscMax(wmax, m);
  }
  PetscCall(out_base(c->out, base, sizeof(base)));
  if (c->section) {
    double   *ang, *xyz, *wss;
    LmOutFile f;
    PetscCall(LmWallSection(&w, c->plane, &c->plane[3], c->hasref ? c->ref : NULL, &nsec, &ang, &xyz, &wss));
    if (cycle < 0) PetscCall(PetscSNPrintf(path, sizeof(path), "%s_reference_section.csv", base));
    else PetscCall(PetscSNPrintf(path, sizeof(path), "%s_cycle%d_section.csv", base, (int)cycle));
    PetscCall(LmFileOpenAtomic(path, "w", &f));
    fprintf(f.fp, "angle_deg,x,y,z,wss_magnitude,wss_x,wss_y,wss_z\n");
    for (LmInt i = 0; i < nsec; i++) fprintf(f.fp, "%.6f,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.8g\n", ang[i], xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], LmNorm3(&wss[3 * i]), wss[3 * i], wss[3 * i + 1], wss[3 * i + 2]);
    PetscCall(LmFileCommit(&f));
    PetscCall(PetscFree(ang));
    PetscCall(PetscFree(xyz));
    PetscCall(PetscFree(wss));
  }
  PetscCall(LmWallFieldDestroy(&w));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "adapt %s %d: %d points, %d tets, %d unknowns, %d Newton its, %d Krylov its, solve %.3g s wall; max |u| %.4g m/s, %d wall triangles, wall WSS mean %.4g max %.4g Pa; %d section points; loop %.1f s cpu so far\n", cycle < 0 ? "reference" : "cycle", (int)cycle, (int)mesh->np, (int)mesh->ntet, (int)c->st.ndofs, (int)c->st.newton_its, (int)c->st.krylov_its, c->st.time_solve, umax, (int)nwtri, wmean, wmax, (int)nsec, (double)(clock() - c->c0) / CLOCKS_PER_SEC));
  if (cycle >= 0) {
    PetscCall(PetscSNPrintf(path, sizeof(path), "%s_cycle%d.mesh", base, (int)cycle));
    PetscCall(LmVolumeWrite(mesh, path));
  }
  PetscFunctionReturn(0);
}

typedef struct {
  double x[3];
  LmInt  id;
} PtKey;

static int pt_cmp(const void *a, const void *b)
{
  const PtKey *p = (const PtKey *)a, *q = (const PtKey *)b;
  for (int k = 0; k < 3; k++)
    if (p->x[k] != q->x[k]) return p->x[k] < q->x[k] ? -1 : 1;
  return 0;
}

/* the wall field of the loop's wall metric: |WSS| of the last solve at the mesh's wall vertices (matched by
   coordinates: the solver's wall nodes are the mesh's points, up to the unit conversion's round-off) */
static PetscErrorCode loop_wall(void *ctx, LmVolume mesh, double *f)
{
  LoopCtx    *c = (LoopCtx *)ctx;
  LmWallField w;
  PtKey      *k;
  double      scale = 0;

  PetscFunctionBegin;
  PetscCall(LmNSComputeWSS(c->ns, &w));
  PetscCall(PetscMalloc1((size_t)mesh->np + 1, &k));
  for (LmInt i = 0; i < mesh->np; i++) {
    for (int d = 0; d < 3; d++) k[i].x[d] = mesh->xyz[3 * i + d], scale = PetscMax(scale, PetscAbsReal(mesh->xyz[3 * i + d]));
    k[i].id = i;
  }
  qsort(k, (size_t)mesh->np, sizeof(PtKey), pt_cmp);
  for (LmInt t = 0; t < w.ntri; t++)
    for (int j = 0; j < 3; j++) {
      LmInt   n = w.tri[w.tri_nodes * t + j], lo = 0, hi = mesh->np;
      const double *x = &w.xyz[3 * n];
      double  tol = 1e-9 * (scale + 1);
      while (lo < hi) { /* first key with x[0] >= x - tol */
        LmInt mid = (lo + hi) / 2;
        if (k[mid].x[0] < x[0] - tol) lo = mid + 1;
        else hi = mid;
      }
      for (LmInt q = lo; q < mesh->np && k[q].x[0] <= x[0] + tol; q++)
        if (PetscAbsReal(k[q].x[1] - x[1]) <= tol && PetscAbsReal(k[q].x[2] - x[2]) <= tol) {
          f[k[q].id] = LmNorm3(&w.wss[3 * n]);
          break;
        }
    }
  PetscCall(PetscFree(k));
  PetscCall(LmWallFieldDestroy(&w));
  PetscFunctionReturn(0);
}

PetscErrorCode LmCmdAdapt(int argc, char **argv)
{
  const char   *in;
  char          out[PETSC_MAX_PATH_LEN] = "", metpath[PETSC_MAX_PATH_LEN] = "", metout[PETSC_MAX_PATH_LEN] = "", surf[PETSC_MAX_PATH_LEN] = "", refmesh[PETSC_MAX_PATH_LEN] = "";
  PetscBool     hasmet = PETSC_FALSE;
  LmVolume      v = NULL, w = NULL;
  LmAdapt       ad = NULL;
  LmAdaptReport rep;
  double       *met = NULL, *mo = NULL, *raw = NULL;
  LmInt         np;
  int           ncomp;
  LmSurface     bsurf = NULL;
  LoopCtx       lc;
  PetscInt      nplane = 6, nref = 3;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&lc, sizeof(lc)));
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "lumen adapt", NULL);
  PetscCall(PetscOptionsString("-adapt_metric", "vertex metric (medit .sol, tensor or size)", NULL, metpath, metpath, sizeof(metpath), &hasmet));
  PetscCall(PetscOptionsString("-adapt_metric_out", "write the output mesh's metric here (medit .sol)", NULL, metout, metout, sizeof(metout), NULL));
  PetscCall(PetscOptionsString("-adapt_surface", "reference surface for boundary projection (default: IN's boundary)", NULL, surf, surf, sizeof(surf), NULL));
  PetscCall(PetscOptionsRealArray("-adapt_section", "loop: write the WSS along the wall cut by this plane x,y,z,nx,ny,nz per cycle", NULL, lc.plane, &nplane, &lc.section));
  PetscCall(PetscOptionsString("-adapt_reference", "loop: after the last cycle, solve on this (fine) mesh from the last solution interpolated onto it", NULL, refmesh, refmesh, sizeof(refmesh), NULL));
  PetscCall(PetscOptionsRealArray("-adapt_section_ref", "loop: reference point x,y,z of angle 0 on the section", NULL, lc.ref, &nref, &lc.hasref));
  PetscOptionsEnd();
  PetscCheck(!lc.section || nplane == 6, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "adapt: -adapt_section needs 6 numbers x,y,z,nx,ny,nz (got %d)", (int)nplane);
  PetscCheck(!lc.hasref || nref == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "adapt: -adapt_section_ref needs 3 numbers x,y,z (got %d)", (int)nref);
  PetscCall(LmAdaptCreate(&ad));
  PetscCall(LmAdaptSetFromOptions(ad));
  if (LmCliWantsHelp()) {
    LmAdaptLoopParams lp;
    PetscCall(LmAdaptLoopParamsSetFromOptions(&lp));
    PetscCall(LmAdaptDestroy(&ad));
    PetscFunctionReturn(0);
  }
  PetscCall(LmCliRequireInput(argc, argv, "adapt", &in));
  PetscCall(LmCliRequireOutput("adapt", out, sizeof(out)));
  PetscCall(LmVolumeRead(in, &v));
  /* boundary projection: onto -adapt_surface, or IN's own boundary */
  if (surf[0]) PetscCall(LmSurfaceRead(surf, &bsurf));
  else PetscCall(LmVolumeBoundarySurface(v, &bsurf));
  PetscCall(LmAdaptSetSurface(ad, bsurf));
  if (!(hasmet && metpath[0])) { /* the solve -> metric -> adapt loop */
    LmAdaptLoopParams lp;
    LmAdaptSolver     sv;
    PetscBool         cyc = PETSC_FALSE;
    double           *uv = NULL, *pv = NULL;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-adapt_cycles", &cyc));
    PetscCheck(cyc, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "adapt: give the metric with -adapt_metric M.sol, or -adapt_cycles K to run the solve -> adapt loop");
    PetscCall(LmAdaptLoopParamsSetFromOptions(&lp));
    lc.out     = out;
    lc.c0      = clock();
    sv.solve   = loop_solve;
    sv.summary = loop_summary;
    sv.wall    = loop_wall;
    sv.ctx     = &lc;
    PetscCall(LmAdaptLoop(ad, &lp, &sv, &v, &uv, &pv));
    PetscCall(LmVolumeWrite(v, out));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "adapt: wrote %s (%d points, %d tets)\n", out, (int)v->np, (int)v->ntet));
    if (refmesh[0]) { /* the reference: Newton on the fine mesh from the last solution (P1-interpolated) */
      LmVolume f;
      LmInt    nef, *ef;
      double  *uf, *pf;
      PetscCall(LmVolumeRead(refmesh, &f));
      PetscCall(LmVolumeEdges(f, &nef, &ef));
      PetscCall(PetscMalloc2(3 * ((size_t)f->np + nef), &uf, (size_t)f->np + 1, &pf));
      PetscCall(LmTransferP1(v, 3, uv, f, uf));
      PetscCall(LmTransferP1(v, 1, pv, f, pf));
      for (LmInt e = 0; e < nef; e++)
        for (int d = 0; d < 3; d++) uf[3 * (f->np + e) + d] = 0.5 * (uf[3 * ef[2 * e] + d] + uf[3 * ef[2 * e + 1] + d]);
      PetscCall(loop_solve(&lc, f, nef, ef, PETSC_TRUE, uf, pf));
      PetscCall(loop_summary(&lc, -1, f, nef, ef, uf, pf));
      PetscCall(PetscFree2(uf, pf));
      PetscCall(PetscFree(ef));
      PetscCall(LmVolumeDestroy(&f));
    }
    PetscCall(PetscFree(uv));
    PetscCall(PetscFree(pv));
    PetscCall(LmNSDestroy(&lc.ns));
    PetscCall(LmAdaptDestroy(&ad));
    PetscCall(LmSurfaceDestroy(&bsurf));
    PetscCall(LmVolumeDestroy(&v));
    PetscFunctionReturn(0);
  }
  PetscCheck(v->ntet > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no tetrahedra to adapt", in);
  PetscCall(LmSolRead(metpath, &np, &ncomp, &raw));
  PetscCheck(np == v->np, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "%s: %d values, but %s has %d vertices", metpath, (int)np, in, (int)v->np);
  PetscCheck(ncomp == 6 || ncomp == 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: %d components per vertex; a metric is a symmetric tensor (6) or a size (1)", metpath, ncomp);
  PetscCall(PetscMalloc1(6 * (size_t)np, &met));
  for (LmInt i = 0; i < np; i++) {
    double *m = &met[6 * i];
    if (ncomp == 1) {
      PetscCheck(raw[i] > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: size %g at vertex %d is not positive", metpath, raw[i], (int)i + 1);
      LmMetricIsotropic(raw[i], m);
    } else { /* lmio keeps xx xy xz yy yz zz; lmadapt uses medit's xx xy yy xz yz zz */
      const double *r = &raw[6 * i];
      m[0] = r[0], m[1] = r[1], m[2] = r[3], m[3] = r[2], m[4] = r[4], m[5] = r[5];
      PetscCheck(m[0] > 0 && LmMetricDet(m) > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: the tensor at vertex %d is not positive definite", metpath, (int)i + 1);
    }
  }
  PetscCall(LmAdaptApply(ad, v, met, &w, &mo));
  PetscCall(LmAdaptGetReport(ad, &rep));
  PetscCall(LmAdaptReportPrint(&rep));
  PetscCall(LmVolumeWrite(w, out));
  if (metout[0]) {
    for (LmInt i = 0; i < w->np; i++) { /* back to lmio's order */
      double t = mo[6 * i + 2];
      mo[6 * i + 2] = mo[6 * i + 3], mo[6 * i + 3] = t;
    }
    PetscCall(LmSolWrite(metout, w->np, 6, mo));
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "adapt: wrote %s (%d points, %d tets, %d boundary triangles)\n", out, (int)w->np, (int)w->ntet, (int)w->nbtri));
  PetscCall(LmAdaptDestroy(&ad));
  PetscCall(LmSurfaceDestroy(&bsurf));
  PetscCall(PetscFree(raw));
  PetscCall(PetscFree(met));
  PetscCall(PetscFree(mo));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmVolumeDestroy(&w));
  PetscFunctionReturn(0);
}
