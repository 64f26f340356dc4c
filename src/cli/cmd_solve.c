/* lumen solve MESH -o OUTDIR: steady Navier-Stokes (P2-P1) with wall shear stress. */
#include "cli.h"
#include "lmio.h"
#include "lmsolver.h"

const char LmCmdSolveUsage[] =
  "usage: lumen solve MESH -o OUTDIR [-ns_flow_rate Q | -ns_re Re | -ns_inlet_profile EXPR] [options]\n"
  "  Steady incompressible Navier-Stokes, Taylor-Hood P2-P1, Newton from a Stokes guess.  Faces tagged inlet*\n"
  "  get a parabolic inflow (Poisson profile on the cap), outlet* are traction-free, all others no-slip walls.\n"
  "  Writes OUTDIR/flow.vtu (velocity, pressure), OUTDIR/wall.vtp (WSS, WSS_magnitude), OUTDIR/summary.json.\n"
  "  -mesh_unit mm|cm|m      mesh length unit (default m)\n"
  "  -ns_rho R -ns_mu M      density kg/m^3, viscosity Pa s (default blood 1060, 3.5e-3)\n"
  "  -ns_flow_rate Q         inflow m^3/s of each inlet;  -ns_re Re: from Re = rho U D_h / mu of the inlet cap\n"
  "  -ns_re_steps N          continuation in Re (N Newton solves at inflow k/N; a failed one is retried with\n"
  "                          half the increment, at most -ns_re_halvings H times in a row, default 5)\n"
  "  -ns_gamma G             grad-div parameter factor (gamma = G max(mu, rho U D_h))\n"
  "  -ns_direct              GMRES + a kept MUMPS LU of the Newton system (new LU when GMRES needs more than\n"
  "                          -ns_refactor_its its; the Stokes guess by its own LU, numeric refactorisation at\n"
  "                          the first Newton step) instead of the default: FGMRES + field-split Schur (grad-div\n"
  "                          Schur approximation, GAMG velocity block), inexact Newton (Eisenstat-Walker)\n"
  "  -ns_picard_its N        Picard (Oseen) steps before Newton in each solve, until the residual is -ns_picard_rtol\n"
  "                          (1e-3) of its start (default 10 with the iterative solver, 0 with -ns_direct)\n"
  "  -ns_forces TAG[,TAG]    forces on these tags into summary.json (volume-integral form on walls/inlets)\n"
  "  -ns_curved_wall         isoparametric P2 wall (mid-edge wall nodes on the smooth surface): accurate WSS\n"
  "  -ns_inlet_profile EXPR  inlet velocity (m/s) in x,y,z (mesh units), r (to the cap centroid), R (cap radius),\n"
  "                          e.g. \"0.2*(1-(r/R)^2)\"; scaled to -ns_flow_rate/-ns_re when given\n"
  "  PETSc options (-snes_monitor, -ksp_monitor, -snes_view, ...) pass through; run in parallel with mpiexec.\n";

PetscErrorCode LmCmdSolve(int argc, char **argv)
{
  const char *in;
  char        out[PETSC_MAX_PATH_LEN];
  LmVolume    v = NULL;
  LmNS        ns;
  LmNSStats   st;

  PetscFunctionBegin;
  PetscCall(LmNSCreate(PETSC_COMM_WORLD, &ns));
  if (LmCliWantsHelp()) {
    PetscCall(LmNSSetFromOptions(ns));
    PetscCall(LmNSDestroy(&ns));
    PetscFunctionReturn(0);
  }
  PetscCall(LmCliRequireInput(argc, argv, "solve", &in));
  PetscCall(LmCliRequireOutput("solve", out, sizeof(out)));
  PetscCall(LmVolumeRead(in, &v));
  PetscCall(LmNSSetMesh(ns, v));
  PetscCall(LmVolumeDestroy(&v));
  PetscCall(LmNSSetFromOptions(ns));
  PetscCall(LmNSSolve(ns));
  PetscCall(LmNSWriteResults(ns, out));
  PetscCall(LmNSGetStats(ns, &st));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s: %d unknowns, %d Newton iterations, %d Krylov iterations, %.3g s, Jacobian %.0f tets/s per rank, mass imbalance %.1e -> %s\n", in, (int)st.ndofs, (int)st.newton_its, (int)st.krylov_its, st.time_solve, st.jacobian_rate, st.mass_imbalance, out));
  PetscCall(LmNSDestroy(&ns));
  PetscFunctionReturn(0);
}
