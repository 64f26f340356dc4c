/* Solver: Poiseuille flow in a pipe made by lumen's own pipeline (analytic-cylinder phantom -> repair -> remesh ->
 * boundary layers + TetGen core), the acceptance case of issue 5.  D = 3 mm, L = 9 mm, wall edges 0.45 mm
 * (h/R = 0.3, a coarse pipe), 3 boundary layers, Stokes (Poiseuille flow is the same at any Re in a straight pipe;
 * test_poiseuille covers Re = 100), the default iterative solver (field-split Schur).
 *   - with -ns_curved_wall (isoparametric P2 wall) and the default WSS recovery there (the consistent boundary
 *     flux, wss_recovery.c): WSS within 1 % of 4 mu Q / (pi R_h^3) at every wall node of the middle third (the
 *     issue's acceptance figure; mean within 0.3 %), pressure drop within 1 % of Hagen-Poiseuille
 *     8 mu L Q / (pi R_h^4), R_h = sqrt(A_inlet / pi), global mass balance 1e-8, wall force (volume-integral form)
 *     = dp A within 0.2 % and closer than the surface traction integral; the consistent flux is more accurate
 *     than the nodal average of the face gradients on the same solution;
 *   - straight-sided (the default), Stokes: the WSS error is several times larger (the layer cells resolve the
 *     corner singularities at the kinks of the faceted wall: the root cause of the noisy WSS), asserted > 3x.
 * The three recoveries (average, projection, consistent) are printed for both walls. */
#include "lmphantom.h"
#include "lmremesh.h"
#include "lmrepair.h"
#include "lmsolver.h"
#include "lmtest.h"
#include "lmvolume.h"
#include <math.h>
#include <time.h>

typedef struct {
  double mean, max, dp, Rh, qin, qout, imbalance, F, Fs, FdpA;
  double mean_m[4], max_m[4]; /* per WSS recovery, indexed like the names below */
} Result;

static const char *const methods[4] = {"auto", "average", "projection", "consistent"};

static PetscErrorCode run(LmVolume v, PetscBool curved, PetscBool stokes, double L, Result *r)
{
  LmNS        ns;
  LmNSStats   st;
  LmWallField w = {0};
  double      ain, aout, pin, pout, F[3], Fs[3], tau, dpref, mu = 3.5e-3;
  int         cnt = 0;

  PetscFunctionBegin;
  PetscCall(LmNSCreate(PETSC_COMM_WORLD, &ns));
  PetscCall(LmNSSetMesh(ns, v));
  PetscCall(LmNSSetMeshUnit(ns, 1e-3));
  if (stokes) {
    PetscCall(LmNSSetFluid(ns, 0, mu));
    PetscCall(LmNSSetFlowRate(ns, 7.7e-7));
  } else PetscCall(LmNSSetReynolds(ns, 100));
  PetscCall(LmNSSetFromOptions(ns));
  PetscCall(PetscOptionsSetValue(NULL, "-ns_curved_wall", curved ? "1" : "0"));
  PetscCall(LmNSSetFromOptions(ns));
  PetscCall(LmNSSolve(ns));
  PetscCall(LmNSGetStats(ns, &st));
  PetscCall(LmNSFaceIntegrals(ns, "inlet", &r->qin, &ain, &pin));
  PetscCall(LmNSFaceIntegrals(ns, "outlet_1", &r->qout, &aout, &pout));
  PetscCall(LmNSForce(ns, "wall", F));
  PetscCall(LmNSForceSurface(ns, "wall", Fs));
  r->Rh        = sqrt(ain / PETSC_PI);
  tau          = 4 * mu * (-r->qin) / (PETSC_PI * pow(r->Rh, 3));
  dpref        = 8 * mu * L * 1e-3 * (-r->qin) / (PETSC_PI * pow(r->Rh, 4));
  r->dp        = (pin - pout - dpref) / dpref;
  r->imbalance = st.mass_imbalance;
  r->FdpA      = (pin - pout) * ain;
  r->F         = F[2];
  r->Fs        = Fs[2];
  for (int k = 3; k >= 0; k--) {
    double xmax[3] = {0, 0, 0};
    PetscCall(LmNSSetWSSRecovery(ns, methods[k]));
    PetscCall(LmNSComputeWSS(ns, &w));
    r->mean_m[k] = r->max_m[k] = 0;
    cnt                        = 0;
    for (LmInt i = 0; i < w.nnode; i++) {
      const double z = w.xyz[3 * i + 2];
      double       e;
      if (z < L / 3 || z > 2 * L / 3) continue;
      e = fabs(LmNorm3(&w.wss[3 * i]) - tau) / tau;
      r->mean_m[k] += e;
      if (e > r->max_m[k]) {
        r->max_m[k] = e;
        for (int d = 0; d < 3; d++) xmax[d] = w.xyz[3 * i + d];
      }
      cnt++;
    }
    r->mean_m[k] /= PetscMax(cnt, 1);
    if (k > 0) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  %s wall, WSS by %-10s: mean error %.3f %%, max %.3f %% (at z %.3f mm, r %.5f mm)\n", curved ? "curved" : "straight-sided", methods[k], 100 * r->mean_m[k], 100 * r->max_m[k], xmax[2], sqrt(xmax[0] * xmax[0] + xmax[1] * xmax[1])));
    PetscCall(LmWallFieldDestroy(&w));
  }
  r->mean = r->mean_m[0];
  r->max  = r->max_m[0];
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s, %s: %d unknowns, R_h %.5f mm, WSS (default recovery) over the middle third (%d nodes): mean error %.3f %%, max %.3f %%; dp error %.3f %%; mass imbalance %.1e; wall force z %.6e N (volume form), %.6e N (surface), dp A %.6e N; Newton %d, Krylov %d, %.1f s\n", curved ? "curved wall" : "straight-sided", stokes ? "Stokes" : "Re 100", (int)st.ndofs, 1e3 * r->Rh, cnt, 100 * r->mean, 100 * r->max, 100 * r->dp, r->imbalance, r->F, r->Fs, r->FdpA, (int)st.newton_its, (int)st.krylov_its, st.time_solve));
  PetscCall(LmNSDestroy(&ns));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  const double     D = 3, L = 9;
  LmPhantomOptions po;
  LmPhantomInfo    info;
  LmSurface        s = NULL, rs = NULL;
  LmRepair         rep;
  LmRemesh         rm;
  LmVolumeMesher   vm;
  LmVolume         v = NULL;
  Result           c, f;

  LM_TEST_BEGIN(argc, argv);
  {
    const char *defaults[][2] = {{"-remesh_size", "0.45"}, {"-volume_size", "0.45"}, {"-bl_layers", "3"}};
    for (size_t i = 0; i < sizeof(defaults) / sizeof(defaults[0]); i++) {
      PetscBool set;
      LM_TRY(PetscOptionsHasName(NULL, NULL, defaults[i][0], &set));
      if (!set) LM_TRY(PetscOptionsSetValue(NULL, defaults[i][0], defaults[i][1]));
    }
  }
  LM_TRY(LmPhantomOptionsDefault(LM_PHANTOM_PIPE, &po));
  po.exact         = PETSC_TRUE;
  po.spacing       = 0.05; /* ring spacing of the analytic cylinder: its facets are within 2e-4 R of the circle */
  po.pipe_diameter = D;
  po.pipe_length   = L;
  LM_TRY(LmPhantomGenerate(&po, &s, &info));
  LM_TRY(LmRepairCreate(&rep));
  LM_TRY(LmRepairSetFromOptions(rep));
  LM_TRY(LmRepairApply(rep, s));
  LM_TRY(LmRemeshCreate(PETSC_COMM_SELF, &rm));
  LM_TRY(LmRemeshSetFromOptions(rm));
  LM_TRY(LmRemeshApply(rm, s, &rs));
  LM_TRY(LmVolumeMesherCreate(&vm));
  LM_TRY(LmVolumeMesherSetFromOptions(vm));
  LM_TRY(LmVolumeMesherApply(vm, rs, &v));
  printf("pipe by lumen's pipeline: %d wall+cap triangles, %d tetrahedra (boundary layers on), %.1f s CPU\n", (int)rs->ntri, (int)v->ntet, (double)clock() / CLOCKS_PER_SEC);
  LM_TRY(run(v, PETSC_TRUE, PETSC_TRUE, L, &c));
  LM_EXPECT(c.max < 0.01, "curved wall: WSS max error over the middle third %.3f %% >= 1 %%", 100 * c.max);
  LM_EXPECT(c.mean < 0.003, "curved wall: WSS mean error over the middle third %.3f %% >= 0.3 %%", 100 * c.mean);
  LM_EXPECT(c.max_m[3] < c.max_m[1] && c.mean_m[3] < c.mean_m[1], "curved wall: the consistent flux (mean %.3f %%, max %.3f %%) is not better than the nodal average (%.3f %%, %.3f %%)", 100 * c.mean_m[3], 100 * c.max_m[3], 100 * c.mean_m[1], 100 * c.max_m[1]);
  LM_EXPECT(fabs(c.dp) < 0.01, "curved wall: pressure drop error %.3f %% >= 1 %%", 100 * c.dp);
  LM_EXPECT(fabs(c.qin + c.qout) < 1e-8 * fabs(c.qin) && c.imbalance < 1e-8, "curved wall: mass balance in %.10e out %.10e (imbalance %.1e)", c.qin, c.qout, c.imbalance);
  LM_EXPECT(fabs(fabs(c.F) - c.FdpA) < 2e-3 * c.FdpA, "wall force (volume form) %.6e vs dp A %.6e", c.F, c.FdpA);
  LM_EXPECT(fabs(fabs(c.F) - c.FdpA) <= fabs(fabs(c.Fs) - c.FdpA), "volume-form force %.6e no closer to dp A %.6e than the surface form %.6e", c.F, c.FdpA, c.Fs);
  LM_TRY(run(v, PETSC_FALSE, PETSC_TRUE, L, &f));
  LM_EXPECT(f.mean > 3 * c.mean && f.max > 3 * c.max, "straight-sided WSS error (mean %.3f %%, max %.3f %%) not > 3x the curved wall's (%.3f %%, %.3f %%)", 100 * f.mean, 100 * f.max, 100 * c.mean, 100 * c.max);
  LM_EXPECT(fabs(fabs(f.F) - f.FdpA) < 2e-3 * f.FdpA, "straight-sided wall force (volume form) %.6e vs dp A %.6e", f.F, f.FdpA);
  printf("curved wall reduces the WSS error by %.1fx (mean) and %.1fx (max)\n", f.mean / c.mean, f.max / c.max);
  printf("%.1f s CPU in all\n", (double)clock() / CLOCKS_PER_SEC);
  LM_TRY(LmVolumeDestroy(&v));
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmSurfaceDestroy(&rs));
  LM_TRY(LmRepairDestroy(&rep));
  LM_TRY(LmRemeshDestroy(&rm));
  LM_TRY(LmVolumeMesherDestroy(&vm));
  LM_TEST_END();
}
