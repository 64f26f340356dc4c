/* remesh with worker threads (-remesh_threads): the patches' maps and planar meshes run in parallel, and
 * the output must be exactly the serial one (same points in the same order, same triangles and tags),
 * for both maps, on a noisy tube cut into many small patches (so that the tasks interleave).  Also the
 * direct CHOLMOD map solve (the threads' path) against PETSc KSP's Cholesky (-remesh_map_solver ksp). */
#include "lmremesh.h"
#include "lmtest.h"
#include "synth.h"
#include "remeshimpl.h"
#include "aabb.h"
#include <math.h>

static PetscErrorCode run(LmSurface in, const char *map, const char *threads, const char *solver, LmSurface *out, LmRemeshReport *rep)
{
  LmRemesh r;
  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-remesh_map", map));
  PetscCall(PetscOptionsSetValue(NULL, "-remesh_threads", threads));
  PetscCall(PetscOptionsSetValue(NULL, "-remesh_map_solver", solver));
  PetscCall(PetscOptionsSetValue(NULL, "-remesh_triangles", "3000"));
  PetscCall(PetscOptionsSetValue(NULL, "-remesh_partition_max_triangles", "300"));
  PetscCall(LmRemeshCreate(PETSC_COMM_SELF, &r));
  PetscCall(LmRemeshSetFromOptions(r));
  PetscCall(LmRemeshApply(r, in, out));
  PetscCall(LmRemeshGetReport(r, rep));
  PetscCall(LmRemeshDestroy(&r));
  PetscFunctionReturn(0);
}

/* largest coordinate difference, or -1 when the sizes, triangles or tags differ */
static double mesh_diff(LmSurface a, LmSurface b)
{
  double d = 0;
  if (a->np != b->np || a->ntri != b->ntri) return -1;
  for (LmInt k = 0; k < 3 * a->ntri; k++)
    if (a->tri[k] != b->tri[k]) return -1;
  for (LmInt t = 0; t < a->ntri; t++)
    if (a->tag[t] != b->tag[t]) return -1;
  for (LmInt k = 0; k < 3 * a->np; k++) d = PetscMax(d, PetscAbsReal(a->xyz[k] - b->xyz[k]));
  return d;
}

int main(int argc, char **argv)
{
  LmSurface in = NULL;

  LM_TEST_BEGIN(argc, argv);
  LM_TRY(synth_tube(1.0, 8.0, 0.02, 48, 160, &in));
  LM_TRY(LmSurfaceBuildAdjacency(in));
  for (int m = 0; m < 2; m++) {
    const char    *map = m ? "harmonic" : "conformal";
    LmSurface      ref = NULL, out = NULL;
    LmRemeshReport r1, rn;
    LM_TRY(run(in, map, "1", "cholmod", &ref, &r1));
    printf("%s, 1 thread: %d patches, %d triangles, kappa min %.3f mean %.3f\n", map, (int)r1.npatches, (int)r1.ntri_out, r1.kappa_min, r1.kappa_mean);
    LM_EXPECT(r1.npatches >= 20, "%s: only %d patches (the test wants many tasks)", map, (int)r1.npatches);
    for (int t = 2; t <= 4; t += 2) {
      char buf[8];
      LM_TRY(PetscSNPrintf(buf, sizeof(buf), "%d", t));
      LM_TRY(run(in, map, buf, "cholmod", &out, &rn));
      double d = mesh_diff(ref, out);
      printf("%s, %d threads: %d triangles, difference to the serial run %g\n", map, t, (int)rn.ntri_out, d);
      LM_EXPECT(d == 0, "%s: %d threads differ from the serial run (%g; -1: sizes/triangles/tags)", map, t, d);
      LM_EXPECT(rn.npatches == r1.npatches && rn.nfallback == r1.nfallback && rn.nfold_splits == r1.nfold_splits, "%s: %d threads: report differs (patches %d/%d)", map, t, (int)rn.npatches, (int)r1.npatches);
      LM_TRY(LmSurfaceDestroy(&out));
    }
    /* PETSc KSP path (the default: map solves on the calling thread, meshing on the pool): same partition
       and mesh size as CHOLMOD; the solves agree to rounding, so the meshes are not bitwise equal but of
       the same quality; and 2 threads give exactly its serial run */
    {
      LmSurface      k1 = NULL;
      LmRemeshReport rk;
      LM_TRY(run(in, map, "1", "ksp", &k1, &rk));
      LM_TRY(run(in, map, "2", "ksp", &out, &rn));
      double d = mesh_diff(k1, out);
      printf("%s, KSP solver: %d patches, %d triangles, kappa min %.3f mean %.3f; 2 threads vs 1: difference %g\n", map, (int)rn.npatches, (int)rn.ntri_out, rn.kappa_min, rn.kappa_mean, d);
      LM_EXPECT(d == 0, "%s: KSP path, 2 threads differ from 1 (%g; -1: sizes/triangles/tags)", map, d);
      LM_EXPECT(rn.nthreads == 2, "%s: KSP path ran on %d threads, 2 asked", map, (int)rn.nthreads);
      LM_EXPECT(rn.npatches == r1.npatches, "%s: KSP path %d patches, CHOLMOD path %d", map, (int)rn.npatches, (int)r1.npatches);
      LM_EXPECT(PetscAbsReal(rn.kappa_mean - r1.kappa_mean) < 0.01, "%s: kappa_mean KSP %.4f vs CHOLMOD %.4f", map, rn.kappa_mean, r1.kappa_mean);
      LM_TRY(LmSurfaceDestroy(&out));
      LM_TRY(LmSurfaceDestroy(&k1));
    }
    LM_TRY(LmSurfaceDestroy(&ref));
  }
  /* the two solvers on one patch: the same map to rounding */
  {
    LmSurface strip;
    LmPatch   p;
    LmInt    *all;
    double   *u[2][2], err[2] = {0, 0}, scale[2] = {0, 0};
    LM_TRY(synth_strip(1.0, 1.5, 8.0, 12, 64, &strip));
    LM_TRY(PetscMalloc1(strip->ntri, &all));
    for (LmInt t = 0; t < strip->ntri; t++) all[t] = t;
    LM_TRY(LmPatchBuild(strip, strip->ntri, all, &p));
    for (int m = 0; m < 2; m++)
      for (int k = 0; k < 2; k++) {
        LmMapSolver sv = k ? LM_MAP_SOLVER_KSP : LM_MAP_SOLVER_CHOLMOD;
        LM_TRY(PetscMalloc1(2 * p.nv, &u[m][k]));
        if (m) LM_TRY(LmHarmonicMap(&p, LM_WEIGHTS_COTAN, sv, u[m][k]));
        else LM_TRY(LmLSCMMap(&p, sv, u[m][k]));
      }
    for (int m = 0; m < 2; m++) {
      for (LmInt i = 0; i < 2 * p.nv; i++) {
        err[m]   = PetscMax(err[m], PetscAbsReal(u[m][0][i] - u[m][1][i]));
        scale[m] = PetscMax(scale[m], PetscAbsReal(u[m][1][i]));
      }
      printf("%s map of the strip: CHOLMOD vs KSP max difference %.3g (coordinates up to %.3g)\n", m ? "harmonic" : "conformal", err[m], scale[m]);
      LM_EXPECT(err[m] <= 1e-9 * scale[m], "%s map: solvers differ by %g", m ? "harmonic" : "conformal", err[m]);
      for (int k = 0; k < 2; k++) LM_TRY(PetscFree(u[m][k]));
    }
    LM_TRY(LmPatchFree(&p));
    LM_TRY(PetscFree(all));
    LM_TRY(LmSurfaceDestroy(&strip));
  }
  /* the self-intersection search of repair on threads: two crossing tubes, the same sorted pair list */
  {
    LmSurface x;
    LmInt     n1, n2, *p1, *p2;
    double   *l1, *l2;
    LM_TRY(synth_tube(1.0, 8.0, 0.02, 48, 160, &x));
    {
      LmInt np = x->np, nt = x->ntri;
      LM_TRY(LmSurfaceReserve(x, 2 * np, 2 * nt));
      for (LmInt v = 0; v < np; v++) { /* the copy along x, through the middle of the first */
        double q[3] = {x->xyz[3 * v + 2] - 4.0, x->xyz[3 * v + 1] + 0.3, x->xyz[3 * v] + 4.0};
        LM_TRY(LmSurfaceAddPoint(x, q, NULL));
      }
      for (LmInt t = 0; t < nt; t++) LM_TRY(LmSurfaceAddTriangle(x, np + x->tri[3 * t], np + x->tri[3 * t + 1], np + x->tri[3 * t + 2], x->tag[t], NULL));
    }
    LM_TRY(LmSurfaceFindSelfIntersectionsThreads(x, 0, NULL, 1, 0, &n1, NULL, NULL));
    LM_TRY(PetscMalloc4(2 * n1 + 2, &p1, 2 * n1 + 2, &p2, 3 * n1 + 3, &l1, 3 * n1 + 3, &l2));
    LM_TRY(LmSurfaceFindSelfIntersectionsThreads(x, 0, NULL, 1, n1, &n1, p1, l1));
    LM_EXPECT(n1 > 100, "crossing tubes: only %d intersecting pairs", (int)n1);
    for (LmInt t = 2; t <= 4; t += 2) {
      PetscBool same = PETSC_TRUE;
      LM_TRY(LmSurfaceFindSelfIntersectionsThreads(x, 0, NULL, t, n1, &n2, p2, l2));
      same = n2 == n1;
      for (LmInt k = 0; k < 2 * n1 && same; k++) same = p1[k] == p2[k];
      for (LmInt k = 0; k < 3 * n1 && same; k++) same = l1[k] == l2[k];
      printf("self-intersections of two crossing tubes (%d triangles): %d pairs with 1 thread, %d with %d threads%s\n", (int)x->ntri, (int)n1, (int)n2, (int)t, same ? ", identical" : ", DIFFERENT");
      LM_EXPECT(same, "self-intersection pairs with %d threads differ from the serial search", (int)t);
    }
    LM_TRY(PetscFree4(p1, p2, l1, l2));
    LM_TRY(LmSurfaceDestroy(&x));
  }
  LM_TRY(LmSurfaceDestroy(&in));
  LM_TEST_END();
}
