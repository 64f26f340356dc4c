/* lumen adapt IN.mesh -adapt_metric M.sol -o OUT.mesh: anisotropic adaptation of a tet mesh to a
 * given vertex metric (medit .sol: 6 components per vertex = a tensor, or 1 = an isotropic size). */
#include "cli.h"
#include "lmio.h"
#include "lmadapt.h"
#include "aabb.h"

const char LmCmdAdaptUsage[] = "usage: lumen adapt IN.mesh -adapt_metric M.sol -o OUT.mesh [-adapt_metric_out OUT.sol] [-adapt_* ...]\n"
                               "  Adapts the tetrahedra of IN (medit .mesh, .msh or .vtu) to the metric M (medit .sol with one\n"
                               "  symmetric tensor per vertex, or one isotropic size per vertex) by edge splits, collapses, swaps\n"
                               "  and smoothing in metric space; boundary points stay on IN's boundary surface (closest point,\n"
                               "  same tag; planar tags stay planar), face and region tags are kept, prism layers are kept as\n"
                               "  they are.  Prints the metric edge-length histogram and the quality before and after.\n"
                               "  -adapt_surface S: project boundary points onto the surface S instead (e.g. the remeshed wall).\n"
                               "  The solve -> metric -> adapt loop (-adapt_cycles) needs the flow solver stage.\n";

typedef struct {
  LmSurface  s;
  LmAABBTree tree;
} ProjCtx;

/* closest point on the reference surface among the triangles of the same tag (any tag if none) */
static PetscErrorCode project_closest(void *ctx, LmInt tag, const double x[3], double y[3])
{
  ProjCtx  *p = (ProjCtx *)ctx;
  LmAABBHit hit;

  PetscFunctionBegin;
  PetscCall(LmAABBTreeClosestPoint(p->tree, x, tag, 0, &hit));
  if (hit.tri < 0) PetscCall(LmAABBTreeClosestPoint(p->tree, x, LM_AABB_ANY_TAG, 0, &hit));
  if (hit.tri >= 0)
    for (int k = 0; k < 3; k++) y[k] = hit.x[k];
  else if (y != x)
    for (int k = 0; k < 3; k++) y[k] = x[k];
  PetscFunctionReturn(0);
}

PetscErrorCode LmCmdAdapt(int argc, char **argv)
{
  const char   *in;
  char          out[PETSC_MAX_PATH_LEN] = "", metpath[PETSC_MAX_PATH_LEN] = "", metout[PETSC_MAX_PATH_LEN] = "", surf[PETSC_MAX_PATH_LEN] = "";
  PetscBool     hasmet = PETSC_FALSE;
  LmVolume      v = NULL, w = NULL;
  LmAdapt       ad = NULL;
  LmAdaptReport rep;
  double       *met = NULL, *mo = NULL, *raw = NULL;
  LmInt         np;
  int           ncomp;
  ProjCtx       pc = {NULL, NULL};

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "lumen adapt", NULL);
  PetscCall(PetscOptionsString("-adapt_metric", "vertex metric (medit .sol, tensor or size)", NULL, metpath, metpath, sizeof(metpath), &hasmet));
  PetscCall(PetscOptionsString("-adapt_metric_out", "write the output mesh's metric here (medit .sol)", NULL, metout, metout, sizeof(metout), NULL));
  PetscCall(PetscOptionsString("-adapt_surface", "reference surface for boundary projection (default: IN's boundary)", NULL, surf, surf, sizeof(surf), NULL));
  PetscOptionsEnd();
  PetscCall(LmAdaptCreate(&ad));
  PetscCall(LmAdaptSetFromOptions(ad));
  if (LmCliWantsHelp()) {
    PetscCall(LmAdaptDestroy(&ad));
    PetscFunctionReturn(0);
  }
  PetscCall(LmCliRequireInput(argc, argv, "adapt", &in));
  PetscCall(LmCliRequireOutput("adapt", out, sizeof(out)));
  PetscCheck(hasmet && metpath[0], PETSC_COMM_SELF, PETSC_ERR_SUP, "adapt: give the metric with -adapt_metric M.sol (the solve -> metric -> adapt loop needs the flow solver stage, not in this build)");
  PetscCall(LmVolumeRead(in, &v));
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
  if (surf[0]) PetscCall(LmSurfaceRead(surf, &pc.s));
  else PetscCall(LmVolumeBoundarySurface(v, &pc.s));
  if (pc.s->ntri) {
    PetscCall(LmAABBTreeCreate(pc.s, &pc.tree));
    PetscCall(LmAdaptSetProjection(ad, project_closest, &pc));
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
  PetscCall(LmAABBTreeDestroy(&pc.tree));
  PetscCall(LmSurfaceDestroy(&pc.s));
  PetscCall(PetscFree(raw));
  PetscCall(PetscFree(met));
  PetscCall(PetscFree(mo));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmVolumeDestroy(&w));
  PetscCall(LmAdaptDestroy(&ad));
  PetscFunctionReturn(0);
}
