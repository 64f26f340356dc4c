/* lumen solver: steady incompressible Navier-Stokes, Taylor-Hood P2-P1 on tetrahedra, with wall shear stress.
 *
 *   -div(sigma) + rho (u.grad)u = f,  div u = 0,   sigma = -p I + mu (grad u + grad u^T)
 *
 * Weak form (Laplacian form of the viscous term, exact for div u = 0; its natural condition is the
 * "do-nothing" outlet mu du/dn - p n = 0, which is exact for fully developed flow, and on a no-slip wall
 * mu du/dn - p n equals sigma n because (grad u)^T n = 0 there):
 *   sum_K int mu grad u : grad v + rho (u.grad u).v - p div v + gamma div u div v - f.v  = int_outlet h.v
 *   -int q div u = 0
 * gamma is the grad-div (augmented Lagrangian) parameter.  Element kernels are hand-written (reference P2/P1
 * basis, 14-point degree-5 symmetric quadrature); Newton's method (PETSc SNES, line search) starts from the Stokes
 * solution, optionally with continuation in Re.
 *
 * Boundary conditions by face tag name: "inlet*" gets a parabolic inflow (the normalised solution of a Poisson
 * problem on the cap, scaled to a flow rate or a Reynolds number), "outlet*" is traction-free, every other tag is a
 * no-slip wall.
 *
 * Parallel model: the mesh is replicated on every rank (every rank passes the same LmVolume); the unknowns, the
 * Jacobian rows and the elements are distributed in contiguous blocks; post-processing uses the gathered solution.
 * Units: SI for rho, mu, flow rate, pressure, WSS; mesh coordinates in the mesh unit (-mesh_unit mm|cm|m).
 */
#ifndef LUMEN_SOLVER_H
#define LUMEN_SOLVER_H

#include "lmmesh.h"

typedef struct _p_LmNS *LmNS;

/* A pointwise function for manufactured solutions and custom boundary data: x in metres, out[3]. */
typedef void (*LmNSPointFn)(const double x[3], double out[3], void *ctx);

/* LmNSCreate - an empty solver on comm.  Defaults: blood (rho 1060 kg/m^3, mu 3.5e-3 Pa s), mesh unit m.
   Collective. */
PETSC_EXTERN PetscErrorCode LmNSCreate(MPI_Comm comm, LmNS *ns);
/* LmNSDestroy - frees everything; *ns = NULL.  Collective. */
PETSC_EXTERN PetscErrorCode LmNSDestroy(LmNS *ns);
/* LmNSSetMesh - the volume mesh (tetrahedra; every rank passes the same mesh).  Face tags named inlet*,
   outlet*, others = wall.  The mesh is copied (v may be destroyed afterwards).  Errors on prisms, inverted
   or degenerate tets, untagged boundary faces, or no outlet/inlet where one is needed.  Collective. */
PETSC_EXTERN PetscErrorCode LmNSSetMesh(LmNS ns, LmVolume v);
/* LmNSSetFluid - density (kg/m^3, 0 gives Stokes) and dynamic viscosity (Pa s).  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSSetFluid(LmNS ns, double rho, double mu);
/* LmNSSetMeshUnit - metres per mesh length unit (1e-3 for mm).  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSSetMeshUnit(LmNS ns, double metres_per_unit);
/* LmNSSetFlowRate - inflow rate Q (m^3/s) of every inlet (overrides Re).  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSSetFlowRate(LmNS ns, double Q);
/* LmNSSetReynolds - inflow by Re = rho U D_h / mu (U mean inlet velocity, D_h = 4 A / P of the cap). */
PETSC_EXTERN PetscErrorCode LmNSSetReynolds(LmNS ns, double Re);
/* LmNSSetInletProfile - inlet velocity (m/s, along the inward cap normal) given by an expression in x, y, z (mesh
   units), r (distance to the cap's centroid) and R (the cap's radius sqrt(A/pi)), e.g. "0.2*(1-(r/R)^2)"; used
   as given, or scaled to the flow rate / Re when one is set.  NULL or "" restores the Poisson profile.  Errors
   name the option and the column.  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSSetInletProfile(LmNS ns, const char *expr);
/* Manufactured solutions / custom data (all optional; x in metres):
   body force f; velocity on every Dirichlet (non-outlet) boundary node instead of wall/inlet values;
   outlet data h in  mu du/dn - p n = h  on outlet faces. */
PETSC_EXTERN PetscErrorCode LmNSSetBodyForce(LmNS ns, LmNSPointFn f, void *ctx);
PETSC_EXTERN PetscErrorCode LmNSSetBoundaryVelocity(LmNS ns, LmNSPointFn g, void *ctx);
PETSC_EXTERN PetscErrorCode LmNSSetOutletTraction(LmNS ns, LmNSPointFn h, void *ctx);
/* LmNSSetFromOptions - options with prefix -ns_ (see -help): -ns_rho -ns_mu -ns_flow_rate -ns_re -ns_re_steps
   -ns_re_halvings -ns_gamma -ns_direct -ns_rtol -ns_atol -ns_max_it, -ns_pmat newton|oseen (the block
   preconditioner built from the Oseen matrix; sets PCSetUseAmat and PCFieldSplitSetOffDiagUseAmat), -ns_picard_its N
   and -ns_picard_rtol r (the first N iterations of each Navier-Stokes solve are Picard steps: the Oseen matrix as
   the Jacobian), -ns_supg S (SUPG stabilisation of the momentum equation, tau_K times S; 0 = off, the default;
   solver/supg.c), and -mesh_unit mm|cm|m.  Collective. */
PETSC_EXTERN PetscErrorCode LmNSSetFromOptions(LmNS ns);
/* LmNSGetNodes - the P2 node numbering, valid right after LmNSSetMesh (before the solve): nodes 0..nv-1 are the
   mesh vertices, nodes nv..nv+ne-1 the edge midpoints, edge e joining vertices edges[2e], edges[2e+1].  Use it to
   build an initial guess.  Arrays are owned by ns.  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSGetNodes(LmNS ns, LmInt *nv, LmInt *ne, const LmInt **edges);
/* LmNSSetInitialGuess - start Newton from this field instead of the Stokes solution (e.g. a solution interpolated
   from a previous mesh): u is 3*(nv+ne) velocities (m/s) at the nodes of LmNSGetNodes, p is nv pressures (Pa),
   p may be NULL (zero pressure).  Both are copied; the Dirichlet values (wall, inlet) are imposed on top of u.
   With a guess, LmNSSolve does no Stokes solve and no Re continuation: Newton at the full Re directly.
   u = NULL clears the guess.  Every rank passes the same arrays.  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSSetInitialGuess(LmNS ns, const double *u, const double *p);
/* LmNSSolve - Stokes solve, then Newton with adaptive continuation in Re (initial increment 1/-ns_re_steps; a
   diverged Newton or Krylov solve is retried from the last converged Re with half the increment, at most
   -ns_re_halvings times in a row).  A solve that still diverges is an error naming the step, the reason and the
   residual.  Collective. */
PETSC_EXTERN PetscErrorCode LmNSSolve(LmNS ns);

/* Results, after LmNSSolve (valid on every rank).  Nodes: the mesh vertices 0..nv-1, then one node per edge
   nv..nv+ne-1 (the edge midpoints).  *u is 3*(nv+ne) velocities (m/s), *p is nv pressures (Pa); edges in
   *edges (2*ne vertex pairs).  Arrays are owned by ns.  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSGetSolution(LmNS ns, LmInt *nv, LmInt *ne, const LmInt **edges, const double **u, const double **p);
/* LmNSComputeErrors - L2 and H1-seminorm errors of u and L2 error of p against exact fields (x in metres;
   gradu[9] row-major du_i/dx_j).  Not collective. */
typedef void (*LmNSExactFn)(const double x[3], double u[3], double gradu[9], double *p, void *ctx);
PETSC_EXTERN PetscErrorCode LmNSComputeErrors(LmNS ns, LmNSExactFn exact, void *ctx, double *eu_l2, double *eu_h1, double *ep_l2);
/* LmNSFlowRate - int u.n dA over the faces with tag name (n outward from the fluid; < 0 for inflow), the area
   and the mean pressure there.  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSFaceIntegrals(LmNS ns, const char *tag, double *flow, double *area, double *mean_p);
/* LmNSForce - force exerted by the fluid on the faces of tag, -int sigma n_out dA, by the variationally
   consistent volume-integral form (the momentum residual of the discrete solution tested with the basis
   functions of the tag's nodes; see forces.c) on a wall or inlet tag, by the surface integral on an outlet.
   LmNSForceSurface - the same by the surface traction integral (P2 gradient, P1 pressure).  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSForce(LmNS ns, const char *tag, double F[3]);
PETSC_EXTERN PetscErrorCode LmNSForceSurface(LmNS ns, const char *tag, double F[3]);

/* Wall shear stress on the wall faces (every face whose tag is neither inlet* nor outlet*): quadratic
   triangles over the wall nodes.  WSS = t - (t.n) n,  t = mu (grad u + grad u^T) n with n the unit normal into
   the fluid (so the WSS vector is the fluid's shear on the wall, along the near-wall flow), from the P2 gradient of
   the face's tetrahedron averaged to nodes weighted by face area, or recovered on the wall (LmNSSetWSSRecovery). */
typedef struct {
  LmInt   nnode, ntri;
  LmInt   tri_nodes; /* 6: quadratic triangles (LmNSComputeWSS); 3: linear (LmWallFieldReadVTP) */
  double *xyz;   /* 3*nnode, mesh units */
  LmInt  *tri;   /* tri_nodes*ntri: 3 vertices, then mid-edge nodes of (0,1),(1,2),(2,0) (VTK quadratic triangle) */
  LmInt  *tag;   /* ntri */
  double *wss;   /* 3*nnode (Pa) */
} LmWallField;
PETSC_EXTERN PetscErrorCode LmNSComputeWSS(LmNS ns, LmWallField *w);
/* LmNSSetWSSRecovery - how LmNSComputeWSS gets the wall traction (also -ns_wss): "average" (the face gradients
   averaged to the nodes, as above), "consistent" (the momentum residual of the discrete solution at the wall nodes,
   minus the pressure part, solved with the wall mass matrix: the consistent boundary flux), "projection" (the L2
   projection of the face gradients' traction on the wall), "auto" (the default: consistent with -ns_curved_wall
   when the grad-div parameter gamma <= mu, whose residual term would otherwise pollute the flux; average on a
   straight-sided wall, where the consistent flux resolves the corner singularities at the facet kinks).  May be called after LmNSSolve.  Not collective. */
PETSC_EXTERN PetscErrorCode LmNSSetWSSRecovery(LmNS ns, const char *method);
PETSC_EXTERN PetscErrorCode LmWallFieldDestroy(LmWallField *w);
/* LmWallFieldWriteVTP / LmWallFieldReadVTP - the wall as an ASCII VTP with point arrays WSS and WSS_magnitude
   (the reader reads the files this writer writes).  Not collective. */
PETSC_EXTERN PetscErrorCode LmWallFieldWriteVTP(const LmWallField *w, const char *path);
PETSC_EXTERN PetscErrorCode LmWallFieldReadVTP(const char *path, LmWallField *w);

/* LmNSWriteResults - OUTDIR/flow.vtu (velocity, pressure on quadratic tets), OUTDIR/wall.vtp (WSS),
   OUTDIR/summary.json (parameters, flow_rates, mean_pressures, forces of the -ns_forces tags, Newton and
   Krylov history, timings).  Written by rank 0.  Collective. */
PETSC_EXTERN PetscErrorCode LmNSWriteResults(LmNS ns, const char *outdir);

/* Statistics of the last solve. */
typedef struct {
  PetscInt newton_its, krylov_its, nsteps;
  PetscInt nse_newton_its, nse_krylov_its; /* the same over the Navier-Stokes steps only (Stokes guess excluded) */
  PetscInt picard_its;      /* Navier-Stokes iterations whose Jacobian was the Oseen (Picard) matrix (-ns_picard_its) */
  PetscInt nfailed;         /* continuation attempts that failed and were retried with a smaller Re increment */
  double   jacobian_rate;   /* P2 tets per second per rank, Jacobian assembly */
  double   time_solve, time_jacobian; /* wall time of the solve; CPU time in Jacobian assembly */
  PetscInt ndofs;
  double   mass_imbalance;  /* |sum of boundary flow rates| / inflow */
} LmNSStats;
PETSC_EXTERN PetscErrorCode LmNSGetStats(LmNS ns, LmNSStats *s);

/* LmWallSection - cut the wall by the plane through x0 with normal n; the loop nearest x0, as points ordered by
   azimuthal angle (degrees in [0,360), zero towards ref projected on the plane; ref NULL: the first point).
   Outputs (PetscMalloc'ed, caller frees): *npt, *angle, *xyz (3 per point), *wss (3 per point).  Not collective. */
PETSC_EXTERN PetscErrorCode LmWallSection(const LmWallField *w, const double x0[3], const double n[3], const double *ref, LmInt *npt, double **angle, double **xyz, double **wss);

/* Arithmetic expressions in named variables (expr.c), used by -ns_inlet_profile: + - * / ^, parentheses, unary
   minus, numbers, pi, sqrt exp log sin cos tan abs.  LmExprParse parses src with the nvar variable names vars[];
   its errors name `what` (e.g. the option), the column and what was expected.  LmExprEval gives the value with
   vars[i] the value of the i-th name.  Not collective. */
typedef struct _p_LmExpr *LmExpr;
PETSC_EXTERN PetscErrorCode LmExprParse(const char *src, const char *what, int nvar, const char *const *vars, LmExpr *e);
PETSC_EXTERN double         LmExprEval(LmExpr e, const double *vars);
PETSC_EXTERN PetscErrorCode LmExprDestroy(LmExpr *e);

#endif
