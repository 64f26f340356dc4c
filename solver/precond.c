/* Linear solver for the Newton systems.
 *
 * -ns_direct: MUMPS LU of the whole Newton system as the preconditioner of GMRES, factorised at the first Newton
 * iteration and kept (lagged) while GMRES converges in at most -ns_refactor_its iterations; the Stokes initial
 * guess is solved by the block preconditioner below to -ns_guess_rtol (1e-3), so a pipe at Re 450 costs one
 * factorisation in all (docs/solver.md).
 * Default: FGMRES + PCFIELDSPLIT Schur (upper factorisation) over the velocity | pressure fields, the augmented
 * Lagrangian (grad-div) preconditioner of Benzi & Olshanskii (SIAM J. Sci. Comput. 28 (2006) 2095) / deal.II
 * step-57: the velocity block carries gamma (div u, div v) (in the residual and the Jacobian, consistent since
 * div u = 0; gamma = -ns_gamma x rho U D_h, i.e. gamma = 1 in inlet units), and the Schur complement is
 * approximated by
 *   S^{-1} ~ -(mu + gamma) M_p^{-1}                 (-ns_schur graddiv, the default), or
 *   S^{-1} ~ -M_p^{-1} (F_p A_p^{-1} + gamma I)     (-ns_schur pcd: pressure convection-diffusion, pcd.c),
 * given to PETSc as the user Schur matrix (a MATSHELL applied through PCMAT; M_p^{-1} by Jacobi, prefix
 * -ns_pcd_mp_).  The velocity block (session 7) is solved by right-preconditioned GMRES to rtol 1e-2, at most 10
 * iterations, preconditioned by the P2 -> P1 two-level p-multigrid of p2mg.c (fine level Richardson/SOR, P1 level
 * one GAMG cycle); the Newton iterations after the Picard steps cap the Eisenstat-Walker rtol at
 * -ns_newton_ew_rtolmax 0.1 (LmNSSolverSetIteration).  Measured (docs/solver.md, session 7): medium bench pipe
 * 113 -> 30 outer iterations per Newton step, 182 -> 149 s CPU; arch phantom 4 mm BL mesh converged, 145 s CPU.
 * Before (-ns_vel_pc gamg -fieldsplit_0_ksp_max_it 5 -fieldsplit_0_ksp_pc_side left -ns_newton_ew_rtolmax 0):
 * 5 GMRES iterations preconditioned by smoothed-aggregation AMG (PCGAMG, block size 3) with SOR level smoothers (Richardson/SOR: Chebyshev/Jacobi, the GAMG
 * default, needs an SPD-like spectrum; on the convection-dominated, anisotropic boundary-layer block it took the
 * arch phantom's Stokes guess 285 outer iterations against 31, and the coarse pipe 60 -> 39 per Newton step).
 * FGMRES(200) stops at 400 iterations: a failed solve is retried by the Re continuation (ns.c).  Newton is inexact (Eisenstat-Walker forcing, -snes_ksp_ew).
 * Measured (docs/solver.md): with an exact velocity solve the outer count is 4-7 per Newton step and mesh-
 * independent (pipe, Re 450, coarse and medium), so the Schur approximation is sound; the growth of the default's
 * count with the mesh comes from the AMG velocity solve of the grad-div block.  Accurate inner solves
 * (-fieldsplit_0_ksp_rtol 1e-3 -fieldsplit_0_ksp_max_it 100 -fieldsplit_0_mg_levels_ksp_type richardson
 * -fieldsplit_0_mg_levels_pc_type sor) keep the outer count mesh-independent (9.2 -> 7.0) but the inner one grows
 * (18 -> 42) and Newton stalled on the arch phantom with them, so they are not the default.  Defaults go into the
 * options database only where the user set nothing, so -fieldsplit_0_pc_type hypre, -ksp_monitor, ... still work. */
#include "nsimpl.h"

/* sets option `name` to `value` in the global options database unless the user set it (not collective) */
PetscErrorCode LmNSDefaultOption(const char *name, const char *value)
{
  PetscBool set;
  PetscFunctionBegin;
  PetscCall(PetscOptionsHasName(NULL, NULL, name, &set));
  if (!set) PetscCall(PetscOptionsSetValue(NULL, name, value));
  PetscFunctionReturn(0);
}

/* -ns_direct: called before every Newton iteration; when the last GMRES solve (with the kept LU) took more than
   -ns_refactor_its iterations or failed, the preconditioner is factorised again at this iteration (lag -2: once,
   then kept again) */
static PetscErrorCode direct_refactor(SNES snes, PetscInt step)
{
  KSP                ksp;
  KSPConvergedReason reason;
  PetscInt           its;
  LmNS               ns;

  PetscFunctionBegin;
  (void)step;
  PetscCall(SNESGetApplicationContext(snes, &ns));
  PetscCall(SNESGetKSP(snes, &ksp));
  PetscCall(KSPGetConvergedReason(ksp, &reason));
  PetscCall(KSPGetIterationNumber(ksp, &its));
  if (reason < 0 || its > ns->refactor_its) {
    PetscCall(PetscInfo(snes, "last GMRES solve took %d iterations (%s): factorising the Jacobian again\n", (int)its, KSPConvergedReasons[reason]));
    PetscCall(SNESSetLagPreconditioner(snes, -2));
  }
  PetscFunctionReturn(0);
}

/* the MUMPS LU configuration of -ns_direct (GMRES, LU kept until it stops working: see direct_refactor) */
static PetscErrorCode setup_direct(LmNS ns)
{
  KSP ksp;
  PC  pc;

  PetscFunctionBegin;
  PetscCall(SNESGetKSP(ns->snes, &ksp));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, 100));
  PetscCall(KSPSetTolerances(ksp, 1e-10, PETSC_DEFAULT, PETSC_DEFAULT, 3 * ns->refactor_its));
  PetscCall(PCSetType(pc, PCLU));
  PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscFunctionReturn(0);
}

/* the block preconditioner (the default; with -ns_direct only for the Stokes initial guess) */
static PetscErrorCode setup_fieldsplit(LmNS ns)
{
  KSP ksp;
  PC  pc;
  IS  isu, isp;
  Mat Sp;

  PetscFunctionBegin;
  PetscCall(SNESGetKSP(ns->snes, &ksp));
  PetscCall(KSPGetPC(ksp, &pc));
  {
    const PetscInt nu = 3 * ((ns->vrange[ns->rank + 1] - ns->vrange[ns->rank]) + (ns->erange[ns->rank + 1] - ns->erange[ns->rank]));
    PetscCall(ISCreateStride(ns->comm, nu, ns->rstart, 1, &isu));
    PetscCall(ISCreateStride(ns->comm, ns->rend - ns->rstart - nu, ns->rstart + nu, 1, &isp));
    PetscCall(ISSetBlockSize(isu, 3));
  }
  PetscCall(KSPSetType(ksp, KSPFGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, 200));
  PetscCall(KSPSetTolerances(ksp, 1e-8, PETSC_DEFAULT, PETSC_DEFAULT, 400));
  PetscCall(PCSetType(pc, PCFIELDSPLIT));
  if (ns->vel_nearnull || ns->vel_p2mg) {
    /* rigid-body near null space of the velocity block (PCFIELDSPLIT attaches it to the split's matrix); it also
       carries the data of the P2 -> P1 p-multigrid (p2mg.c).  Without -ns_vel_nearnull it is used by nothing but
       the p-multigrid's fine level (whose smoother ignores it) */
    MatNullSpace nsp;
    PetscCall(LmNSVelocityNearNullSpace(ns, &nsp));
    PetscCall(PetscObjectCompose((PetscObject)isu, "nearnullspace", (PetscObject)nsp));
    PetscCall(MatNullSpaceDestroy(&nsp));
  }
  PetscCall(PCFieldSplitSetIS(pc, "0", isu));
  PetscCall(PCFieldSplitSetIS(pc, "1", isp));
  PetscCall(PCFieldSplitSetType(pc, PC_COMPOSITE_SCHUR));
  PetscCall(PCFieldSplitSetSchurFactType(pc, PC_FIELDSPLIT_SCHUR_FACT_UPPER));
  PetscCall(LmNSCreateSchurPCD(ns, ns->schur_pcd, &Sp));
  PetscCall(PCFieldSplitSetSchurPre(pc, PC_FIELDSPLIT_SCHUR_PRE_USER, Sp));
  PetscCall(MatDestroy(&Sp));
  PetscCall(ISDestroy(&isu));
  PetscCall(ISDestroy(&isp));
  /* the velocity block to a relative accuracy 1e-2 of its true residual (right preconditioning: GMRES's rtol is
     then that of the unpreconditioned residual), at most 10 iterations (session 7; before: 5 iterations, left) */
  PetscCall(LmNSDefaultOption("-fieldsplit_0_ksp_type", "gmres"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_ksp_max_it", "10"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_ksp_rtol", "1e-2"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_ksp_pc_side", "right"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_pc_type", ns->vel_p2mg ? "lmp2mg" : "gamg"));
  /* the p-multigrid (-ns_vel_pc p2mg): fine-level Richardson/SOR, the P1 coarse level by one GAMG cycle (SOR) */
  PetscCall(LmNSDefaultOption("-fieldsplit_0_p2mg_mg_levels_ksp_type", "richardson"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_p2mg_mg_levels_pc_type", "sor"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_p2mg_mg_levels_sub_pc_type", "lu"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_p2mg_mg_coarse_ksp_type", "preonly"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_p2mg_mg_coarse_pc_type", "gamg"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_p2mg_mg_coarse_mg_levels_ksp_type", "richardson"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_p2mg_mg_coarse_mg_levels_pc_type", "sor"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_mg_levels_ksp_type", "richardson"));
  PetscCall(LmNSDefaultOption("-fieldsplit_0_mg_levels_pc_type", "sor"));
  PetscCall(LmNSDefaultOption("-fieldsplit_1_ksp_type", "preonly"));
  PetscCall(LmNSDefaultOption("-fieldsplit_1_pc_type", "mat"));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetUpSolver(LmNS ns)
{
  const char *schurs[] = {"graddiv", "pcd"};
  PetscInt    schur    = 0;

  PetscFunctionBegin;
  PetscOptionsBegin(ns->comm, NULL, "lumen Navier-Stokes linear solver", "LmNS");
  PetscCall(PetscOptionsEList("-ns_schur", "Schur complement approximation: graddiv (-(mu+gamma) M_p^-1) or pcd (pressure convection-diffusion + grad-div)", "LmNSSolve", schurs, 2, schurs[schur], &schur, NULL));
  ns->guess_rtol = 1e-3;
  PetscCall(PetscOptionsReal("-ns_guess_rtol", "relative accuracy of the Stokes solve that is Newton's initial guess: one Krylov solve to a tenth of it (0: solved like a Newton step, with the Eisenstat-Walker sequence). Default 1e-3; with -ns_direct the default is 0, the guess by the MUMPS LU, and R > 0 solves it by the block preconditioner", "LmNSSolve", ns->guess_rtol, &ns->guess_rtol, NULL));
  ns->refactor_its = 10;
  PetscCall(PetscOptionsInt("-ns_refactor_its", "-ns_direct: factorise again when GMRES with the kept LU needed more iterations than this", "LmNSSolve", ns->refactor_its, &ns->refactor_its, NULL));
  {
    const char *vpcs[] = {"gamg", "p2mg"};
    PetscInt    vpc    = 1;
    PetscCall(PetscOptionsEList("-ns_vel_pc", "velocity-block preconditioner: gamg (smoothed aggregation AMG) or p2mg (P2 -> P1 p-multigrid, GAMG on the P1 level)", "LmNSSolve", vpcs, 2, vpcs[vpc], &vpc, NULL));
    ns->vel_p2mg = vpc == 1;
  }
  ns->vel_nearnull = PETSC_FALSE;
  PetscCall(PetscOptionsBool("-ns_vel_nearnull", "rigid-body modes as the near null space of the velocity AMG", "LmNSSolve", ns->vel_nearnull, &ns->vel_nearnull, NULL));
  ns->newton_ewmax = 0.1;
  PetscCall(PetscOptionsReal("-ns_newton_ew_rtolmax", "largest Eisenstat-Walker Krylov rtol in the Newton iterations after the Picard steps (0: as in the Picard steps, -snes_ksp_ew_rtolmax)", "LmNSSolve", ns->newton_ewmax, &ns->newton_ewmax, NULL));
  PetscOptionsEnd();
  PetscCheck(ns->newton_ewmax >= 0 && ns->newton_ewmax < 1, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_newton_ew_rtolmax %g must be in [0, 1)", ns->newton_ewmax);
  PetscCheck(ns->guess_rtol >= 0 && ns->guess_rtol < 1, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_guess_rtol %g must be in [0, 1)", ns->guess_rtol);
  PetscCheck(ns->refactor_its >= 1, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_refactor_its %d must be >= 1", (int)ns->refactor_its);
  ns->schur_pcd = schur == 1;
  PetscCall(LmNSRegisterP2MG()); /* also for -ns_direct: its Stokes guess with -ns_guess_rtol R > 0 is block-preconditioned */
  if (ns->direct) {
    /* GMRES on the current Jacobian, preconditioned by a MUMPS LU that is kept (across the Newton iterations and
       the continuation steps: -snes_lag_preconditioner -2, i.e. built once, with persistence) until GMRES needs
       more than -ns_refactor_its iterations; then the next Newton iteration factorises again (direct_refactor).
       The Stokes initial guess is solved by the same LU (ns.c sets -ns_guess_rtol 0 unless the user did), or
       by the block preconditioner when -ns_guess_rtol > 0 (LmNSSolverSetStep). */
    PetscCall(setup_direct(ns));
    PetscCall(LmNSDefaultOption("-snes_lag_preconditioner", "-2"));
    PetscCall(LmNSDefaultOption("-snes_lag_preconditioner_persists", "1"));
    PetscCall(SNESSetMaxLinearSolveFailures(ns->snes, 1000));
    PetscCall(SNESSetApplicationContext(ns->snes, ns));
    PetscCall(SNESSetUpdate(ns->snes, direct_refactor));
    PetscFunctionReturn(0);
  }
  PetscCall(setup_fieldsplit(ns));
  PetscCall(LmNSDefaultOption("-snes_ksp_ew", "1"));
  PetscFunctionReturn(0);
}

/* The Stokes solve that only gives Newton its initial guess needs no inexact-Newton sequence (it is linear) nor
   full accuracy: one Krylov solve to a tenth of -ns_guess_rtol (default 1e-3; 0: solve it like a Newton step).
   Later steps: the Eisenstat-Walker forcing the user chose (default on) and the user's Krylov tolerance.
   -ns_direct: the guess by the LU (default -ns_guess_rtol 0) or by the block preconditioner (R > 0), the Newton
   steps by GMRES + the kept MUMPS LU, factorised at the first Newton iteration. */
PetscErrorCode LmNSSolverSetStep(LmNS ns, PetscBool guess)
{
  KSP             ksp;
  const PetscReal grtol = ns->guess_rtol;

  PetscFunctionBegin;
  PetscCall(SNESGetKSP(ns->snes, &ksp));
  if (ns->direct) {
    PC        pc;
    PetscBool fs;
    PetscCall(KSPGetPC(ksp, &pc));
    PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCFIELDSPLIT, &fs));
    if (guess && grtol > 0) {
      PetscReal atol;
      if (!fs) PetscCall(setup_fieldsplit(ns));
      PetscCall(SNESGetTolerances(ns->snes, &atol, NULL, NULL, NULL, NULL));
      PetscCall(SNESSetTolerances(ns->snes, atol, grtol, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
      PetscCall(KSPSetTolerances(ksp, 0.1 * grtol, PETSC_DEFAULT, PETSC_DEFAULT, 1000));
    } else if (fs) {
      PetscCall(setup_direct(ns));
      PetscCall(SNESSetLagPreconditioner(ns->snes, -2));
    }
    PetscFunctionReturn(0);
  }
  if (!ns->ew_known) {
    PetscCall(SNESKSPGetUseEW(ns->snes, &ns->ew_user));
    PetscCall(KSPGetTolerances(ksp, &ns->krtol_user, NULL, NULL, NULL));
    ns->ew_known = PETSC_TRUE;
  }
  if (guess && grtol > 0) {
    PetscReal atol;
    PetscCall(SNESKSPSetUseEW(ns->snes, PETSC_FALSE));
    PetscCall(SNESGetTolerances(ns->snes, &atol, NULL, NULL, NULL, NULL));
    PetscCall(SNESSetTolerances(ns->snes, atol, grtol, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
    PetscCall(KSPSetTolerances(ksp, 0.1 * grtol, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
  } else {
    PetscCall(SNESKSPSetUseEW(ns->snes, ns->ew_user));
    if (!ns->ew_user) PetscCall(KSPSetTolerances(ksp, ns->krtol_user, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
  }
  PetscFunctionReturn(0);
}

/* Eisenstat-Walker forcing with a cap for the Newton phase (-ns_newton_ew_rtolmax): in the Picard steps the EW
   rtol_max the user chose (PETSc's 0.9 by default: loose Oseen solves are cheap and Picard converges only linearly
   anyway), in the Newton steps at most -ns_newton_ew_rtolmax, so that a slowly converging Newton iteration cannot
   loosen its own forcing (slow Newton -> rtol near 0.9 -> one Krylov iteration -> slower Newton). */
PetscErrorCode LmNSSolverSetIteration(LmNS ns, PetscBool picard)
{
  PetscBool ew;
  PetscReal rmax;

  PetscFunctionBegin;
  if (ns->direct || ns->newton_ewmax <= 0) PetscFunctionReturn(0);
  PetscCall(SNESKSPGetUseEW(ns->snes, &ew));
  if (!ew) PetscFunctionReturn(0);
  if (ns->ewmax_user <= 0) PetscCall(SNESKSPGetParametersEW(ns->snes, NULL, NULL, &ns->ewmax_user, NULL, NULL, NULL, NULL));
  rmax = picard ? ns->ewmax_user : PetscMin(ns->ewmax_user, ns->newton_ewmax);
  PetscCall(SNESKSPSetParametersEW(ns->snes, PETSC_DEFAULT, PETSC_DEFAULT, rmax, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT, PETSC_DEFAULT));
  PetscFunctionReturn(0);
}
