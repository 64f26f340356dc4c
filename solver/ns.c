/* The LmNS object: set-up, options, the Stokes + Newton (SNES) solve with Re continuation, and results. */
#include "nsimpl.h"
#include <string.h>

PetscErrorCode LmNSCreate(MPI_Comm comm, LmNS *ns)
{
  LmNS s;

  PetscFunctionBegin;
  PetscCall(PetscNew(&s));
  s->comm = comm;
  PetscCallMPI(MPI_Comm_rank(comm, &s->rank));
  PetscCallMPI(MPI_Comm_size(comm, &s->size));
  s->rho          = 1060.0;
  s->mu           = 3.5e-3;
  s->unit         = 1.0;
  s->gamma_factor = 1.0;
  s->re_steps     = 1;
  s->re_halvings  = 5;
  s->max_it       = 30;
  s->rtol         = 1e-9;
  s->atol         = 1e-30;
  s->inflow_scale = 1.0;
  s->conv_scale   = 1.0;
  s->wss_method   = LM_WSS_AUTO;
  s->picard_its   = -1; /* auto: see LmNSSolve */
  s->picard_rtol  = 1e-3;
  *ns             = s;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSDestroy(LmNS *ns)
{
  LmNS s = *ns;

  PetscFunctionBegin;
  if (!s) PetscFunctionReturn(0);
  PetscCall(LmP2MeshDestroy(&s->m));
  PetscCall(PetscFree(s->udof));
  PetscCall(PetscFree(s->pdof));
  PetscCall(PetscFree(s->vrange));
  PetscCall(PetscFree(s->erange));
  PetscCall(PetscFree(s->tperm));
  PetscCall(PetscFree(s->isdir));
  PetscCall(PetscFree(s->g));
  PetscCall(PetscFree(s->u));
  PetscCall(PetscFree(s->p));
  PetscCall(PetscFree(s->guess_u));
  PetscCall(PetscFree(s->guess_p));
  PetscCall(LmExprDestroy(&s->inlet_expr));
  PetscCall(VecDestroy(&s->X));
  PetscCall(VecDestroy(&s->F));
  PetscCall(VecDestroy(&s->Xall));
  PetscCall(VecScatterDestroy(&s->toall));
  PetscCall(MatDestroy(&s->J));
  PetscCall(LmNSWeakGradDivDestroy(s));
  PetscCall(MatDestroy(&s->P));
  PetscCall(SNESDestroy(&s->snes));
  PetscCall(PetscFree(s));
  *ns = NULL;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetMesh(LmNS ns, LmVolume v)
{
  PetscFunctionBegin;
  PetscCheck(!ns->have_mesh, ns->comm, PETSC_ERR_ORDER, "LmNSSetMesh: the mesh is already set");
  PetscCall(LmP2MeshBuild(v, 1.0, &ns->m));
  ns->have_mesh = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSGetNodes(LmNS ns, LmInt *nv, LmInt *ne, const LmInt **edges)
{
  PetscFunctionBegin;
  PetscCheck(ns->have_mesh, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSGetNodes: call LmNSSetMesh first");
  if (nv) *nv = ns->m.nv;
  if (ne) *ne = ns->m.ne;
  if (edges) *edges = ns->m.ev;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetInitialGuess(LmNS ns, const double *u, const double *p)
{
  PetscInt nn;

  PetscFunctionBegin;
  PetscCheck(ns->have_mesh, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSSetInitialGuess: call LmNSSetMesh first");
  PetscCall(PetscFree(ns->guess_u));
  PetscCall(PetscFree(ns->guess_p));
  if (!u) PetscFunctionReturn(0);
  nn = ns->m.nv + ns->m.ne;
  PetscCall(PetscMalloc1(3 * nn, &ns->guess_u));
  PetscCall(PetscCalloc1(ns->m.nv, &ns->guess_p));
  for (PetscInt i = 0; i < 3 * nn; i++) {
    PetscCheck(!PetscIsInfOrNanReal(u[i]), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "LmNSSetInitialGuess: velocity entry %d (node %d) is not finite", (int)i, (int)(i / 3));
    ns->guess_u[i] = u[i];
  }
  if (p)
    for (PetscInt i = 0; i < ns->m.nv; i++) {
      PetscCheck(!PetscIsInfOrNanReal(p[i]), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "LmNSSetInitialGuess: pressure at vertex %d is not finite", (int)i);
      ns->guess_p[i] = p[i];
    }
  PetscFunctionReturn(0);
}

/* X = the initial guess (owned entries) */
static PetscErrorCode load_guess(LmNS ns, Vec X)
{
  PetscScalar *x;

  PetscFunctionBegin;
  PetscCall(VecGetArray(X, &x));
  for (PetscInt n = 0; n < ns->nnode; n++) {
    const PetscInt u0 = ns->udof[n];
    if (u0 < ns->rstart || u0 >= ns->rend) continue;
    for (int c = 0; c < 3; c++) x[u0 + c - ns->rstart] = ns->guess_u[3 * n + c];
  }
  for (PetscInt v = 0; v < ns->m.nv; v++) {
    const PetscInt p0 = ns->pdof[v];
    if (p0 < ns->rstart || p0 >= ns->rend) continue;
    x[p0 - ns->rstart] = ns->guess_p[v];
  }
  PetscCall(VecRestoreArray(X, &x));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetFluid(LmNS ns, double rho, double mu)
{
  PetscFunctionBegin;
  PetscCheck(rho >= 0 && mu > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "fluid: rho %g must be >= 0 and mu %g > 0", rho, mu);
  ns->rho = rho;
  ns->mu  = mu;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetMeshUnit(LmNS ns, double u)
{
  PetscFunctionBegin;
  PetscCheck(u > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "mesh unit %g must be positive", u);
  ns->unit = u;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetFlowRate(LmNS ns, double Q)
{
  PetscFunctionBegin;
  PetscCheck(Q > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-ns_flow_rate %g must be positive", Q);
  ns->flow_rate = Q;
  ns->set_q     = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetReynolds(LmNS ns, double Re)
{
  PetscFunctionBegin;
  PetscCheck(Re > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-ns_re %g must be positive", Re);
  ns->re     = Re;
  ns->set_re = PETSC_TRUE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetBodyForce(LmNS ns, LmNSPointFn f, void *ctx)
{
  PetscFunctionBegin;
  ns->force     = f;
  ns->force_ctx = ctx;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetBoundaryVelocity(LmNS ns, LmNSPointFn g, void *ctx)
{
  PetscFunctionBegin;
  ns->bcvel     = g;
  ns->bcvel_ctx = ctx;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetOutletTraction(LmNS ns, LmNSPointFn h, void *ctx)
{
  PetscFunctionBegin;
  ns->traction     = h;
  ns->traction_ctx = ctx;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetInletProfile(LmNS ns, const char *expr)
{
  const char *vars[5] = {"x", "y", "z", "r", "R"};
  char        src[512];

  PetscFunctionBegin;
  PetscCall(PetscStrncpy(src, expr ? expr : "", sizeof(src)));
  PetscCall(LmExprDestroy(&ns->inlet_expr));
  ns->inlet_expr_src[0] = 0;
  if (!src[0]) PetscFunctionReturn(0);
  PetscCall(LmExprParse(src, "-ns_inlet_profile", 5, vars, &ns->inlet_expr));
  PetscCall(PetscStrncpy(ns->inlet_expr_src, src, sizeof(ns->inlet_expr_src)));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSetFromOptions(LmNS ns)
{
  char      unit[16] = "";
  PetscBool set;
  char     *ft[16];
  PetscInt  nft = 16;

  PetscFunctionBegin;
  PetscOptionsBegin(ns->comm, NULL, "lumen Navier-Stokes solver", "LmNS");
  PetscCall(PetscOptionsString("-mesh_unit", "length unit of the mesh coordinates: mm, cm or m", "LmNSSetMeshUnit", unit, unit, sizeof(unit), &set));
  if (set) {
    if (!strcmp(unit, "mm")) ns->unit = 1e-3;
    else if (!strcmp(unit, "cm")) ns->unit = 1e-2;
    else if (!strcmp(unit, "m")) ns->unit = 1.0;
    else SETERRQ(ns->comm, PETSC_ERR_ARG_WRONG, "-mesh_unit %s: use mm, cm or m", unit);
  }
  PetscCall(PetscOptionsReal("-ns_rho", "density (kg/m^3), 0 for Stokes", "LmNSSetFluid", ns->rho, &ns->rho, NULL));
  PetscCall(PetscOptionsReal("-ns_mu", "dynamic viscosity (Pa s)", "LmNSSetFluid", ns->mu, &ns->mu, NULL));
  PetscCall(PetscOptionsReal("-ns_flow_rate", "inflow rate of each inlet (m^3/s)", "LmNSSetFlowRate", ns->flow_rate, &ns->flow_rate, &set));
  if (set) PetscCall(LmNSSetFlowRate(ns, ns->flow_rate));
  PetscCall(PetscOptionsReal("-ns_re", "inlet Reynolds number rho U D_h / mu (used without -ns_flow_rate)", "LmNSSetReynolds", ns->re, &ns->re, &set));
  if (set) PetscCall(LmNSSetReynolds(ns, ns->re));
  PetscCall(PetscOptionsInt("-ns_re_steps", "continuation steps in Re (inflow scaled by k/steps)", "LmNSSolve", ns->re_steps, &ns->re_steps, NULL));
  PetscCall(PetscOptionsInt("-ns_re_halvings", "continuation: a failed Newton solve is retried from the last converged Re with half the increment, at most this many times in a row", "LmNSSolve", ns->re_halvings, &ns->re_halvings, NULL));
  {
    const char *gdf[] = {"pointwise", "weak"};
    PetscInt    gd    = ns->graddiv_weak ? 1 : 0;
    PetscCall(PetscOptionsEList("-ns_graddiv", "form of the grad-div term: pointwise (gamma (div u, div v)) or weak (gamma B^T W^-1 B: measured in the pressure space, the discrete solution plain Taylor-Hood)", "LmNSSolve", gdf, 2, gdf[gd], &gd, NULL));
    ns->graddiv_weak = gd == 1;
  }
  PetscCall(PetscOptionsReal("-ns_gamma", "grad-div parameter as a multiple of max(mu, rho U D_h)", "LmNSSolve", ns->gamma_factor, &ns->gamma_factor, NULL));
  PetscCall(PetscOptionsReal("-ns_supg", "SUPG stabilisation of the momentum equation: factor of tau_K (0 = off, 1 = the standard tau; solver/supg.c)", "LmNSSolve", ns->supg, &ns->supg, NULL));
  PetscCall(PetscOptionsReal("-ns_graddiv_pointwise", "with -ns_graddiv weak: a pointwise grad-div term as well, with this multiple of max(mu, rho U D_h) (a consistent stabilisation: it changes the discrete solution)", "LmNSSolve", ns->gamma_pw_factor, &ns->gamma_pw_factor, NULL));
  PetscCall(PetscOptionsString("-ns_inlet_profile", "inlet velocity (m/s, into the fluid) as an expression in x, y, z (mesh units), r (distance to the cap centroid), R (cap radius sqrt(A/pi)); scaled to -ns_flow_rate / -ns_re if given", "LmNSSetInletProfile", ns->inlet_expr_src, ns->inlet_expr_src, sizeof(ns->inlet_expr_src), &set));
  if (set) PetscCall(LmNSSetInletProfile(ns, ns->inlet_expr_src));
  PetscCall(PetscOptionsBool("-ns_curved_wall", "isoparametric P2 wall: wall mid-edge nodes on the smooth wall surface", "LmNSSolve", ns->curved_wall, &ns->curved_wall, NULL));
  PetscCall(PetscOptionsEList("-ns_wss", "wall traction for the WSS: consistent (the momentum residual projected on the wall), projection (of the face gradients), average (face gradients averaged to nodes), auto (consistent with -ns_curved_wall, else average)", "LmNSSetWSSRecovery", LmNSWSSMethods, 4, LmNSWSSMethods[ns->wss_method], &ns->wss_method, NULL));
  PetscCall(PetscOptionsBool("-ns_direct", "MUMPS LU of the whole Newton system instead of the block preconditioner", "LmNSSolve", ns->direct, &ns->direct, NULL));
  {
    const char *pmats[] = {"newton", "oseen"};
    PetscCall(PetscOptionsEList("-ns_pmat", "matrix the block preconditioner is built from: newton (the Newton Jacobian) or oseen (the Oseen/Picard matrix, without the reaction term; the Krylov operator stays the Newton Jacobian). Not used with -ns_direct", "LmNSSolve", pmats, 2, pmats[ns->pmat], &ns->pmat, NULL));
  }
  PetscCall(PetscOptionsInt("-ns_picard_its", "Picard (defect-correction) steps: the first N iterations of each Navier-Stokes solve take the Oseen matrix as their Jacobian, then Newton (-1: 10 with the block preconditioner from the Stokes guess, 0 with -ns_direct or an initial guess)", "LmNSSolve", ns->picard_its, &ns->picard_its, NULL));
  PetscCall(PetscOptionsReal("-ns_picard_rtol", "with -ns_picard_its: switch to Newton earlier, once the residual is below this fraction of the solve's first residual (0: after the N steps only)", "LmNSSolve", ns->picard_rtol, &ns->picard_rtol, NULL));
  PetscCall(PetscOptionsReal("-ns_rtol", "Newton relative tolerance", "LmNSSolve", ns->rtol, &ns->rtol, NULL));
  PetscCall(PetscOptionsReal("-ns_atol", "Newton absolute tolerance", "LmNSSolve", ns->atol, &ns->atol, NULL));
  PetscCall(PetscOptionsInt("-ns_max_it", "Newton iterations per continuation step", "LmNSSolve", ns->max_it, &ns->max_it, NULL));
  PetscCall(PetscOptionsStringArray("-ns_forces", "tags whose force goes into summary.json", "LmNSWriteResults", ft, &nft, &set));
  if (set) {
    ns->nforces = nft;
    for (PetscInt i = 0; i < nft; i++) {
      PetscCall(PetscStrncpy(ns->forces_tags[i], ft[i], LM_TAG_NAME_LEN));
      PetscCall(PetscFree(ft[i]));
    }
  }
  PetscOptionsEnd();
  PetscCheck(ns->rho >= 0 && ns->mu > 0, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_rho %g must be >= 0 and -ns_mu %g > 0", ns->rho, ns->mu);
  PetscCheck(ns->re_steps >= 1 && ns->re_steps <= 60, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_re_steps %d must be in [1, 60]", (int)ns->re_steps);
  PetscCheck(ns->re_halvings >= 0 && ns->re_halvings <= 20, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_re_halvings %d must be in [0, 20]", (int)ns->re_halvings);
  PetscCheck(ns->gamma_factor >= 0, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_gamma %g must be >= 0", ns->gamma_factor);
  PetscCheck(ns->supg >= 0 && ns->supg <= 100, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_supg %g must be in [0, 100]", ns->supg);
  PetscCheck(ns->gamma_pw_factor >= 0, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_graddiv_pointwise %g must be >= 0", ns->gamma_pw_factor);
  PetscCheck(ns->gamma_pw_factor == 0 || ns->graddiv_weak, ns->comm, PETSC_ERR_ARG_INCOMP, "-ns_graddiv_pointwise %g needs -ns_graddiv weak (the pointwise form's parameter is -ns_gamma)", ns->gamma_pw_factor);
  PetscCheck(ns->picard_its >= -1, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_picard_its %d must be >= 0 (or -1: the default)", (int)ns->picard_its);
  PetscCheck(ns->picard_rtol >= 0 && ns->picard_rtol < 1, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_picard_rtol %g must be in [0, 1)", ns->picard_rtol);
  PetscCheck(ns->max_it >= 1, ns->comm, PETSC_ERR_ARG_OUTOFRANGE, "-ns_max_it %d must be >= 1", (int)ns->max_it);
  PetscFunctionReturn(0);
}

static PetscErrorCode ns_setup(LmNS ns)
{
  PetscFunctionBegin;
  PetscCheck(ns->have_mesh, ns->comm, PETSC_ERR_ORDER, "LmNSSolve: call LmNSSetMesh first");
  if (ns->snes) PetscFunctionReturn(0);
  if (ns->unit != 1.0)
    for (PetscInt i = 0; i < 3 * (ns->m.nv + ns->m.ne); i++) ns->m.x[i] *= ns->unit;
  if (ns->curved_wall) {
    LmInt nmv, nstr;
    PetscCall(LmP2MeshCurveWall(&ns->m, &nmv, &nstr));
    PetscCall(PetscInfo(NULL, "curved wall: %d wall mid-edge nodes moved, %d straightened again to keep elements valid\n", (int)nmv, (int)nstr));
  }
  PetscCall(LmNSSetUpLayout(ns));
  PetscCall(LmNSSetUpInlet(ns));
  /* grad-div parameter: gamma_factor * max(mu, rho U D_h) */
  {
    const double gref = PetscMax(ns->mu, ns->rho * ns->inlet_umean * ns->inlet_dh);
    ns->gamma           = ns->gamma_factor * gref;
    ns->gamma_pointwise = ns->graddiv_weak ? ns->gamma_pw_factor * gref : ns->gamma;
  }
  PetscCall(LmNSCreateMatrix(ns, ns->graddiv_weak, &ns->J));
  PetscCall(MatCreateVecs(ns->J, &ns->X, &ns->F));
  PetscCall(VecScatterCreateToAll(ns->X, &ns->toall, &ns->Xall));
  PetscCall(SNESCreate(ns->comm, &ns->snes));
  PetscCall(SNESSetFunction(ns->snes, ns->F, LmNSFormFunction, ns));
  if (ns->graddiv_weak) PetscCall(LmNSWeakGradDivSetUp(ns));
  if (ns->pmat == LM_PMAT_OSEEN && !ns->direct) {
    /* the block preconditioner from the Oseen matrix, the Krylov operator the Newton Jacobian: PCFIELDSPLIT then
       takes the operators of its splits and the off-diagonal blocks from the Amat (PETSc: with a separate
       preconditioning matrix, -pc_use_amat -pc_fieldsplit_off_diag_use_amat) */
    PetscCall(LmNSCreateMatrix(ns, ns->graddiv_weak, &ns->P));
    PetscCall(SNESSetJacobian(ns->snes, ns->J, ns->P, LmNSFormJacobian, ns));
  } else PetscCall(SNESSetJacobian(ns->snes, ns->J, ns->J, LmNSFormJacobian, ns));
  PetscCall(SNESSetTolerances(ns->snes, ns->atol, ns->rtol, 1e-14, ns->max_it, 100000));
  /* -ns_direct: the Stokes guess by the MUMPS LU as well (measured on the medium bench pipe: 1 GMRES iteration and
     a numeric-only second factorisation, ~1 s CPU less than the block-preconditioned guess to 1e-3 with its GAMG
     set-up; docs/solver.md); -ns_guess_rtol R > 0 brings the block-preconditioned guess back */
  if (ns->direct) PetscCall(LmNSDefaultOption("-ns_guess_rtol", "0"));
  PetscCall(LmNSSetUpSolver(ns));
  if (ns->P) {
    KSP       ksp;
    PC        pc;
    PetscBool fs;
    PetscCall(SNESGetKSP(ns->snes, &ksp));
    PetscCall(KSPGetPC(ksp, &pc));
    PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCFIELDSPLIT, &fs));
    PetscCall(PCSetUseAmat(pc, PETSC_TRUE));
    if (fs) PetscCall(PCFieldSplitSetOffDiagUseAmat(pc, PETSC_TRUE));
  }
  PetscCall(SNESSetFromOptions(ns->snes));
  PetscFunctionReturn(0);
}

/* set the Dirichlet entries of X to scale * g */
static PetscErrorCode apply_dirichlet(LmNS ns, Vec X)
{
  PetscScalar *x;

  PetscFunctionBegin;
  PetscCall(VecGetArray(X, &x));
  for (PetscInt n = 0; n < ns->nnode; n++) {
    const PetscInt u0 = ns->udof[n];
    if (!ns->isdir[n] || u0 < ns->rstart || u0 >= ns->rend) continue;
    for (int c = 0; c < 3; c++) x[u0 + c - ns->rstart] = ns->inflow_scale * ns->g[3 * n + c];
  }
  PetscCall(VecRestoreArray(X, &x));
  PetscFunctionReturn(0);
}

/* one SNES solve at the current inflow_scale / conv_scale from ns->X; *ok = converged (and finite).  Every attempt
   goes into the history (a failed one with its DIVERGED_* reason); the caller decides what a failure means. */
static PetscErrorCode solve_step(LmNS ns, const char *what, PetscBool *ok)
{
  SNESConvergedReason reason;
  PetscInt            its, lits;
  PetscReal           fnorm, fnorm0;

  PetscFunctionBegin;
  PetscCall(apply_dirichlet(ns, ns->X));
  PetscCall(LmNSFormFunction(ns->snes, ns->X, ns->F, ns));
  PetscCall(VecNorm(ns->F, NORM_2, &fnorm0));
  /* absolute floor 1e-11 of the first residual of the solve: a later step that starts near the solution (a pipe,
     where Stokes is nearly Navier-Stokes) must not chase round-off with its relative tolerance; the Krylov solve
     stops at a tenth of that floor (CONVERGED_ATOL) instead of failing on round-off */
  if (ns->nhist == 0) ns->fscale = fnorm0;
  ns->step_fnorm0 = fnorm0;
  {
    const PetscReal floor_ = PetscMax(ns->atol, 1e-11 * ns->fscale);
    KSP             ksp;
    PetscReal       krtol, kdtol;
    PetscInt        kmax;
    PetscCall(SNESSetTolerances(ns->snes, floor_, ns->rtol, 1e-14, ns->max_it, 100000));
    PetscCall(SNESGetKSP(ns->snes, &ksp));
    PetscCall(KSPGetTolerances(ksp, &krtol, NULL, &kdtol, &kmax));
    PetscCall(KSPSetTolerances(ksp, krtol, 0.1 * floor_, kdtol, kmax));
  }
  PetscCall(LmNSSolverSetStep(ns, ns->conv_scale == 0 && ns->rho > 0 && !ns->guess_u));
  /* -ns_direct with the Stokes guess by the LU (-ns_guess_rtol 0): the kept LU is the Stokes one, which does not
     precondition the Newton Jacobian at Re 450; factorise again at the first Newton iteration (numeric only: the
     pattern is the same, so MUMPS keeps its analysis and workspace) */
  if (ns->direct && ns->conv_scale > 0 && ns->nhist > 0 && ns->hist_scale[ns->nhist - 1] == 0) PetscCall(SNESSetLagPreconditioner(ns->snes, -2));
  PetscCall(SNESSolve(ns->snes, NULL, ns->X));
  PetscCall(SNESGetConvergedReason(ns->snes, &reason));
  PetscCall(SNESGetIterationNumber(ns->snes, &its));
  PetscCall(SNESGetLinearSolveIterations(ns->snes, &lits));
  PetscCall(SNESGetFunctionNorm(ns->snes, &fnorm));
  *ok = reason > 0 && !PetscIsInfOrNanReal(fnorm) ? PETSC_TRUE : PETSC_FALSE;
  if (*ok) {
    Vec       r;
    PetscReal rn;
    PetscCall(SNESGetFunction(ns->snes, &r, NULL, NULL));
    PetscCall(VecNorm(r, NORM_2, &rn));
    if (PetscIsInfOrNanReal(rn)) *ok = PETSC_FALSE;
  }
  PetscCall(PetscInfo(ns->snes, "%s (inflow x %g): %s after %d Newton iterations, residual %g -> %g, %d Krylov iterations\n", what, ns->inflow_scale, SNESConvergedReasons[reason], (int)its, (double)fnorm0, (double)fnorm, (int)lits));
  PetscCall(PetscSNPrintf(ns->last_failure, sizeof(ns->last_failure), "%s (inflow x %g): %s after %d Newton iterations, residual %g (%d Krylov iterations)", what, ns->inflow_scale, SNESConvergedReasons[reason], (int)its, (double)fnorm, (int)lits));
  if (ns->nhist < 64) {
    ns->hist_newton[ns->nhist] = its;
    ns->hist_krylov[ns->nhist] = lits;
    ns->hist_scale[ns->nhist]  = ns->inflow_scale * (ns->conv_scale > 0 ? 1 : 0);
    ns->hist_fnorm[ns->nhist]  = fnorm;
    ns->hist_fnorm0[ns->nhist] = fnorm0;
    ns->hist_reason[ns->nhist] = (int)reason;
    ns->nhist++;
  }
  ns->stats.newton_its += its;
  ns->stats.krylov_its += lits;
  ns->stats.nsteps++;
  if (ns->conv_scale > 0) {
    ns->stats.nse_newton_its += its;
    ns->stats.nse_krylov_its += lits;
  }
  PetscFunctionReturn(0);
}

/* Adaptive continuation in Re (the inflow scale s, Re proportional to s): from the Stokes solution at s = 1/K,
   Newton at s + ds with ds = 1/K (-ns_re_steps K); a failed Newton or Krylov solve (any SNES DIVERGED_* reason)
   restores the last converged state, halves ds and tries again (at most -ns_re_halvings times in a row); after a
   success ds doubles again up to 1/K.  The start of each attempt is the last converged state scaled by
   s_new / s_old (exact for Stokes flow, consistent with the new inflow data; without a body force).  A solve that
   still fails with the smallest increment is an error naming the step, the reason and the residual. */
static PetscErrorCode continuation(LmNS ns)
{
  const PetscInt K     = ns->re_steps;
  PetscReal      s_acc = 1.0 / K, ds = 1.0 / K, s_try;
  PetscBool      newton_acc = PETSC_FALSE; /* Xacc is a Navier-Stokes solution (else the Stokes one) */
  PetscInt       halvings = 0, attempt = 0;
  Vec            Xacc;

  PetscFunctionBegin;
  PetscCall(VecDuplicate(ns->X, &Xacc));
  PetscCall(VecCopy(ns->X, Xacc));
  ns->conv_scale = 1;
  /* the first attempt is the Newton solve at the Stokes level itself */
  s_try = s_acc;
  for (;;) {
    char      what[96];
    PetscBool ok;
    PetscCall(VecCopy(Xacc, ns->X));
    if (!ns->force && s_try != s_acc) PetscCall(VecScale(ns->X, s_try / s_acc));
    ns->inflow_scale = s_try;
    attempt++;
    PetscCall(PetscSNPrintf(what, sizeof(what), "Newton solve %d of the continuation", (int)attempt));
    PetscCall(solve_step(ns, what, &ok));
    if (ok) {
      PetscCall(VecCopy(ns->X, Xacc));
      s_acc      = s_try;
      newton_acc = PETSC_TRUE;
      halvings   = 0;
      if (s_acc >= 1) break;
      ds    = PetscMin(2 * ds, 1.0 / K);
      s_try = PetscMin(1.0, s_acc + ds);
      continue;
    }
    ns->stats.nfailed++;
    PetscCheck(halvings < ns->re_halvings, ns->comm, PETSC_ERR_NOT_CONVERGED, "%s did not converge, also after %d halvings of the Re increment (last converged: %s at Re x %g); try -ns_re_steps N (N > %d), -ns_re_halvings, or -ns_direct", ns->last_failure, (int)halvings, newton_acc ? "Newton" : "the Stokes guess", (double)s_acc, (int)K);
    halvings++;
    if (newton_acc) {
      ds    = 0.5 * (s_try - s_acc);
      s_try = s_acc + ds;
    } else {
      /* nothing converged yet above the Stokes level: Newton at a lower Re, from the Stokes solution scaled down */
      s_try = 0.5 * s_try;
    }
    PetscCall(PetscInfo(ns->snes, "%s: back to Re x %g, trying Re x %g\n", ns->last_failure, (double)s_acc, (double)s_try));
  }
  PetscCall(VecDestroy(&Xacc));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSSolve(LmNS ns)
{
  PetscLogDouble t0, t1;
  PetscInt       K;
  PetscBool      ok;

  PetscFunctionBegin;
  PetscCall(PetscTime(&t0));
  PetscCall(ns_setup(ns));
  PetscCall(PetscMemzero(&ns->stats, sizeof(ns->stats)));
  ns->nhist          = 0;
  ns->time_jac_total = 0;
  ns->njac           = 0;
  K                  = ns->rho > 0 ? ns->re_steps : 1;
  /* Picard steps before Newton (Elman, Silvester & Wathen 2014, sec. 8.3: a few Picard iterations, globally
     convergent for moderate Re, then Newton).  Measured on the aortic-arch phantom at Re 450 (docs/solver.md):
     Newton from the Stokes guess reaches an iterate far from any flow field whose Jacobian the block preconditioner
     cannot handle (the session-5 default needed a retried continuation step, 446 s CPU on the 2450 mesh); up to 10
     Picard steps, ending once the residual is 1e-3 of the first one, then Newton converged on the 1500, 2450 and
     3000 meshes without any retry (148-216 s CPU).  Not with -ns_direct (Newton with an exact solve converges from
     the Stokes guess, and its cost is the factorisations) nor from the user's initial guess (near the solution). */
  ns->picard_n = ns->picard_its >= 0 ? ns->picard_its : (ns->direct || ns->guess_u ? 0 : 10);
  PetscCall(VecZeroEntries(ns->X));
  if (ns->guess_u) {
    /* the user's guess: Newton at the full inflow */
    PetscCall(load_guess(ns, ns->X));
    ns->conv_scale   = ns->rho > 0 ? 1 : 0;
    ns->inflow_scale = 1.0;
    PetscCall(solve_step(ns, ns->rho > 0 ? "Newton from the initial guess" : "Stokes solve from the initial guess", &ok));
    PetscCheck(ok, ns->comm, PETSC_ERR_NOT_CONVERGED, "%s did not converge; try without the initial guess (Re continuation), or -ns_direct", ns->last_failure);
  } else {
    /* Stokes initial guess at the first continuation level */
    ns->conv_scale   = 0;
    ns->inflow_scale = 1.0 / K;
    PetscCall(solve_step(ns, "Stokes solve", &ok));
    PetscCheck(ok, ns->comm, PETSC_ERR_NOT_CONVERGED, "%s did not converge; try -ns_direct", ns->last_failure);
  }
  if (ns->rho > 0 && !ns->guess_u) PetscCall(continuation(ns));
  /* gather */
  PetscCall(VecScatterBegin(ns->toall, ns->X, ns->Xall, INSERT_VALUES, SCATTER_FORWARD));
  PetscCall(VecScatterEnd(ns->toall, ns->X, ns->Xall, INSERT_VALUES, SCATTER_FORWARD));
  if (!ns->u) PetscCall(PetscMalloc1(3 * ns->nnode, &ns->u));
  if (!ns->p) PetscCall(PetscMalloc1(ns->m.nv, &ns->p));
  {
    const PetscScalar *x;
    PetscCall(VecGetArrayRead(ns->Xall, &x));
    for (PetscInt n = 0; n < ns->nnode; n++)
      for (int c = 0; c < 3; c++) ns->u[3 * n + c] = x[ns->udof[n] + c];
    for (PetscInt v = 0; v < ns->m.nv; v++) ns->p[v] = x[ns->pdof[v]];
    PetscCall(VecRestoreArrayRead(ns->Xall, &x));
  }
  PetscCall(PetscTime(&t1));
  ns->stats.time_solve    = t1 - t0;
  ns->stats.time_jacobian = ns->time_jac_total;
  ns->stats.ndofs         = ns->ndof;
  ns->stats.jacobian_rate = ns->njac && ns->time_jac_total > 0 ? (double)(ns->tend - ns->tstart) * ns->njac / ns->time_jac_total : 0;
  {
    double net = 0, in = 0;
    for (LmInt i = 0; i < ns->m.tags.n; i++) {
      double q, a, pm;
      PetscCall(LmNSFaceIntegrals(ns, ns->m.tags.name[i], &q, &a, &pm));
      net += q;
      if (q < 0) in -= q;
    }
    ns->stats.mass_imbalance = in > 0 ? PetscAbsReal(net) / in : 0;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSGetStats(LmNS ns, LmNSStats *s)
{
  PetscFunctionBegin;
  *s = ns->stats;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSGetSolution(LmNS ns, LmInt *nv, LmInt *ne, const LmInt **edges, const double **u, const double **p)
{
  PetscFunctionBegin;
  PetscCheck(ns->u, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSGetSolution: call LmNSSolve first");
  if (nv) *nv = ns->m.nv;
  if (ne) *ne = ns->m.ne;
  if (edges) *edges = ns->m.ev;
  if (u) *u = ns->u;
  if (p) *p = ns->p;
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSComputeErrors(LmNS ns, LmNSExactFn exact, void *ctx, double *eu_l2, double *eu_h1, double *ep_l2)
{
  LmP2Mesh *m = &ns->m;
  double    su = 0, sg = 0, sp = 0;

  PetscFunctionBegin;
  PetscCheck(ns->u, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSComputeErrors: call LmNSSolve first");
  for (LmInt t = 0; t < m->ntet; t++) {
    LmInt  nodes[10];
    double X[10][3], g[4][3], vol;
    LmP2TetNodes(m, t, nodes);
    LmP2MeshTetX(m, t, X);
    for (int q = 0; q < LM_TET_NQ; q++) {
      const double *L = LmTetQ14[q];
      double        phi[10], dphi[10][3], xq[3], uh[3] = {0, 0, 0}, Gh[9] = {0}, ph = 0, ue[3], Ge[9], pe;
      vol = PetscAbsReal(LmP2IsoGeometry(X, L, g)) / 6; /* exact for straight tets too */
      LmP2Eval(L, phi);
      LmP2Grad(L, g, dphi);
      LmP2IsoPoint(X, L, xq);
      for (int k = 0; k < 4; k++) ph += L[k] * ns->p[nodes[k]];
      for (int a = 0; a < 10; a++)
        for (int c = 0; c < 3; c++) {
          uh[c] += phi[a] * ns->u[3 * nodes[a] + c];
          for (int d = 0; d < 3; d++) Gh[3 * c + d] += dphi[a][d] * ns->u[3 * nodes[a] + c];
        }
      exact(xq, ue, Ge, &pe, ctx);
      for (int c = 0; c < 3; c++) su += L[4] * vol * PetscSqr(uh[c] - ue[c]);
      for (int c = 0; c < 9; c++) sg += L[4] * vol * PetscSqr(Gh[c] - Ge[c]);
      sp += L[4] * vol * PetscSqr(ph - pe);
    }
  }
  if (eu_l2) *eu_l2 = PetscSqrtReal(su);
  if (eu_h1) *eu_h1 = PetscSqrtReal(sg);
  if (ep_l2) *ep_l2 = PetscSqrtReal(sp);
  PetscFunctionReturn(0);
}
