/* Private to solver/: the P2 mesh, the dof layout and the LmNS object. */
#ifndef LUMEN_NSIMPL_H
#define LUMEN_NSIMPL_H

#include "lmsolver.h"
#include <petscsnes.h>

/* ---- reference basis and quadrature (p2p1_basis.c) ---- */
#define LM_TET_NQ 14
#define LM_TET_NQ2 4
#define LM_TRI_NQ 6
/* barycentric coordinates (4) and weights (sum 1) */
extern const double LmTetQ14[LM_TET_NQ][5];
extern const double LmTetQ4[LM_TET_NQ2][5];
extern const double LmTriQ6[LM_TRI_NQ][4];
/* local edges of a tet in VTK quadratic-tetra order, of a triangle in VTK quadratic-triangle order */
extern const int LmTetEdge[6][2];
extern const int LmTriEdge[3][2];
/* P2 values at barycentric L (10) and gradients given the physical barycentric gradients g[4][3] */
void LmP2Eval(const double L[4], double phi[10]);
void LmP2Grad(const double L[4], const double g[4][3], double dphi[10][3]);
/* triangle P2 values at barycentric l[3] */
void LmP2TriEval(const double l[3], double phi[6]);
/* physical gradients g of the barycentric coordinates for the map Jacobian J = dx/dxi, xi = (L1, L2, L3) (columns:
   dx/dL_k); returns det J */
double LmBaryGradients(const double J[3][3], double g[4][3]);
/* barycentric gradients of the tet X; returns signed 6*volume */
double LmTetGeometry(const double X[4][3], double g[4][3]);

/* ---- mesh ---- */
typedef struct {
  LmInt   nv, ne, ntet, nbf;
  double *x;     /* 3*(nv+ne) node coordinates in metres (vertices, then edge midpoints) */
  LmInt  *tv;    /* 4*ntet */
  LmInt  *te;    /* 6*ntet edges (LmTetEdge order) */
  LmInt  *ev;    /* 2*ne */
  LmInt  *bf;    /* 3*nbf boundary face vertices */
  LmInt  *bfe;   /* 3*nbf face edges (LmTriEdge order) */
  LmInt  *bftag; /* nbf */
  LmInt  *bftet; /* nbf: the tet owning the face */
  char   *bfkind;/* nbf: 'w' wall, 'i' inlet, 'o' outlet */
  LmTagTable tags;
  LmInt  *n2t_off, *n2t; /* node -> tets (CSR over nv+ne nodes) */
  char   *curved; /* ntet or NULL: 1 for a tet with a moved (curved-wall) mid-edge node */
} LmP2Mesh;

PetscErrorCode LmP2MeshBuild(LmVolume v, double unit, LmP2Mesh *m);
PetscErrorCode LmP2MeshDestroy(LmP2Mesh *m);
/* curved_wall.c: wall mid-edge nodes onto the smooth wall (sets m->curved); counts of moved / straightened edges */
PetscErrorCode LmP2MeshCurveWall(LmP2Mesh *m, LmInt *nmoved, LmInt *nstraightened);
/* quadric_normals.c: refine the unit wall vertex normals vn (3 per vertex) by local quadric fits */
PetscErrorCode LmP2MeshWallNormalsQuadric(const LmP2Mesh *m, double *vn, LmInt *nrefined);
/* isogeom.c: det J (6 x volume density) and physical barycentric gradients g of the quadratic map at L; the point
   x(L); the normal t1 x t2 of a quadratic triangle at l (length: 2 x area density); node coordinates */
double LmP2IsoGeometry(const double X[10][3], const double L[4], double g[4][3]);
void   LmP2IsoPoint(const double X[10][3], const double L[4], double x[3]);
void   LmP2TriIsoNormal(const double xf[6][3], const double l[3], double nr[3]);
/* surface gradients of the 6 basis functions of a quadratic triangle at l, the normal t1 x t2; returns the area
   density (|t1 x t2| / 2, so that int f dA = sum_q w_q f dA_q with weights summing to 1) */
double LmP2TriIsoGrad(const double xf[6][3], const double l[3], double dphi[6][3], double nr[3]);
void   LmP2MeshTetX(const LmP2Mesh *m, LmInt t, double X[10][3]);
void   LmP2MeshFaceX(const LmP2Mesh *m, LmInt b, double xf[6][3]);
/* the 10 P2 nodes of tet t */
static inline void LmP2TetNodes(const LmP2Mesh *m, LmInt t, LmInt nodes[10])
{
  for (int k = 0; k < 4; k++) nodes[k] = m->tv[4 * t + k];
  for (int k = 0; k < 6; k++) nodes[4 + k] = m->nv + m->te[6 * t + k];
}

/* the 6 P2 nodes of boundary face b: its vertices, then its mid-edge nodes (LmTriEdge order) */
static inline void LmP2FaceNodes(const LmP2Mesh *m, LmInt b, LmInt nodes[6])
{
  for (int k = 0; k < 3; k++) {
    nodes[k]     = m->bf[3 * b + k];
    nodes[3 + k] = m->nv + m->bfe[3 * b + k];
  }
}

/* the P2 velocity u and its gradient G[c][d] = d_d u_c at a point, from the basis values phi, gradients dphi and the
   element dofs ue (3 per node) */
static inline void LmP2EvalVelocity(const double phi[10], const double dphi[10][3], const double ue[30], double u[3], double G[3][3])
{
  for (int c = 0; c < 3; c++) {
    u[c] = 0;
    G[c][0] = G[c][1] = G[c][2] = 0;
  }
  for (int i = 0; i < 10; i++) {
    const double *ui = &ue[3 * i];
    for (int c = 0; c < 3; c++) {
      u[c] += phi[i] * ui[c];
      G[c][0] += ui[c] * dphi[i][0];
      G[c][1] += ui[c] * dphi[i][1];
      G[c][2] += ui[c] * dphi[i][2];
    }
  }
}

/* ---- the solver object ---- */
struct _p_LmNS {
  MPI_Comm    comm;
  PetscMPIInt rank, size;
  LmP2Mesh    m;
  PetscBool   have_mesh;
  double      rho, mu, unit, gamma_factor, gamma;
  double      supg;                             /* -ns_supg: SUPG factor (0 = off) */
  double      gamma_pw_factor, gamma_pointwise; /* the pointwise grad-div term's parameter: gamma, or with -ns_graddiv
                                                   weak -ns_graddiv_pointwise x max(mu, rho U D_h) (0 by default) */
  double      flow_rate, re;
  PetscBool   set_q, set_re, direct, curved_wall;
  PetscInt    re_steps, re_halvings, max_it; /* continuation: initial increment 1/re_steps, halvings allowed */
  char        last_failure[256];             /* ns.c: the last SNES solve, for the error message */
  double      rtol, atol;
  double      fscale;       /* residual norm at the start of the solve (Dirichlet data only): absolute floor */
  double      conv_scale;   /* multiplies rho in the convection term (0 for Stokes) */
  double      inflow_scale; /* continuation factor on the inlet velocity */
  LmNSPointFn force, bcvel, traction;
  void       *force_ctx, *bcvel_ctx, *traction_ctx;
  char        forces_tags[16][LM_TAG_NAME_LEN];
  PetscInt    nforces;
  /* dof layout */
  PetscInt    nnode, ndof, rstart, rend; /* owned dof range [rstart, rend) */
  PetscInt   *udof, *pdof;               /* first velocity dof of node (3 consecutive); pressure dof of vertex */
  PetscInt   *vrange, *erange;           /* size+1 vertex / edge ownership ranges */
  PetscInt    tstart, tend;              /* this rank's elements */
  PetscInt   *tperm;                     /* elements ordered by owner; tperm[tstart..tend) are ours */
  char       *isdir;                     /* per node: Dirichlet (wall, inlet) */
  double     *g;                         /* 3 per node: Dirichlet value (full inflow) */
  /* PETSc objects */
  Vec         X, F;
  Mat         J;
  Mat         P;          /* -ns_pmat oseen: the Oseen (Picard) matrix, SNES's preconditioning matrix (else NULL) */
  PetscInt    pmat;       /* LM_PMAT_*: -ns_pmat */
  PetscInt    picard_its; /* -ns_picard_its: Picard (Oseen) steps at the start of each Navier-Stokes solve (-1: auto) */
  PetscInt    picard_n;   /* ns.c: the number in effect for this solve */
  double      picard_rtol;/* -ns_picard_rtol: ... while the residual is above this fraction of the first one */
  double      step_fnorm0;/* ns.c: the first residual of the current SNES solve */
  SNES        snes;
  VecScatter  toall;
  Vec         Xall;
  LmExpr      inlet_expr;         /* -ns_inlet_profile */
  char        inlet_expr_src[512];
  /* initial guess (LmNSSetInitialGuess), node layout */
  double     *guess_u, *guess_p;
  /* gathered solution */
  double     *u, *p;
  /* inlet information */
  double      inlet_q, inlet_area, inlet_dh, inlet_umean;
  /* stats and history */
  LmNSStats   stats;
  PetscInt    nhist;
  PetscInt    hist_newton[64], hist_krylov[64];
  double      hist_scale[64], hist_fnorm[64], hist_fnorm0[64];
  int         hist_reason[64];
  double      time_jac_total;
  PetscInt    njac;
  PetscBool   ew_user, ew_known; /* precond.c: the user's Eisenstat-Walker choice and Krylov rtol for Newton */
  double      krtol_user, guess_rtol;
  PetscInt    refactor_its;   /* precond.c, -ns_direct: GMRES its with the kept LU that trigger a new factorisation */
  PetscBool   schur_pcd;      /* precond.c: -ns_schur pcd */
  PetscBool   vel_p2mg;       /* precond.c: -ns_vel_pc p2mg */
  PetscBool   vel_nearnull;   /* precond.c: -ns_vel_nearnull (rigid-body modes for the velocity AMG) */
  PetscBool   graddiv_weak;   /* -ns_graddiv weak (graddiv_weak.c): the grad-div term as gamma B^T W^-1 B */
  PetscInt    gd_np;          /* graddiv_weak.c: rows of B = dF_p/du of the owned vertices (vrange order) ... */
  PetscInt   *gd_off, *gd_col;/* ... CSR offsets, velocity columns (full numbering, sorted) */
  double     *gd_val, *gd_w;  /* ... B's values; gamma / W_k (W the lumped P1 mass) */
  double      newton_ewmax;   /* precond.c: -ns_newton_ew_rtolmax (0: the EW rtol_max of the Picard steps too) */
  double      ewmax_user;     /* precond.c: the EW rtol_max in effect for the Picard steps */
  PetscInt    wss_method; /* LM_WSS_*: -ns_wss (auto: consistent on a curved wall, average on a straight-sided one) */
};

/* precond.c */
PetscErrorCode LmNSDefaultOption(const char *, const char *);
/* -ns_pmat: the preconditioning matrix of the iterative solver, the Newton Jacobian itself or the Oseen matrix */
enum { LM_PMAT_NEWTON, LM_PMAT_OSEEN };

/* assemble.c */
PetscErrorCode LmNSSetUpLayout(LmNS ns);
/* the Jacobian's matrix, its pattern exact in serial; wide: with the second-ring velocity couplings of -ns_graddiv weak */
PetscErrorCode LmNSCreateMatrix(LmNS ns, PetscBool wide, Mat *J);
PetscErrorCode LmNSFormFunction(SNES snes, Vec X, Vec F, void *ctx);
PetscErrorCode LmNSFormJacobian(SNES snes, Vec X, Mat J, Mat P, void *ctx);
/* the Newton (picard = 0) or Oseen (1) Jacobian at the gathered iterate x (all dofs) into A (assembled) */
PetscErrorCode LmNSAssembleJacobian(LmNS ns, const PetscScalar *x, int picard, Mat A);
/* graddiv_weak.c: -ns_graddiv weak */
PetscErrorCode LmNSWeakGradDivSetUp(LmNS ns);
PetscErrorCode LmNSWeakGradDivDestroy(LmNS ns);
PetscErrorCode LmNSWeakGradDivResidual(LmNS ns, Vec F);
PetscErrorCode LmNSWeakGradDivJacobian(LmNS ns, Mat A, const PetscInt *ia, const PetscInt *ja, PetscScalar *a);
/* full residual (no Dirichlet elimination) of the gathered solution, 3*nnode velocity rows; serial */
PetscErrorCode LmNSFullVelocityResidual(LmNS ns, double *R);
/* the same, complete at the nodes with mark[node] != 0 (only the elements touching them are assembled) */
PetscErrorCode LmNSNodeVelocityResidual(LmNS ns, const char *mark, double *R);
/* forces.c: +1 or -1 so that the face normal (B-A)x(C-A) times it points out of the fluid; the traction
   -p n + mu (G (+ G^T)) n (n outward unit) at face point l from the face's tet, the normal and area density */
double         LmNSFaceOrientation(const LmP2Mesh *m, LmInt b);
PetscErrorCode LmNSFaceTraction(LmNS ns, LmInt b, const double l[3], PetscBool symmetric, double t[3], double nrm[3], double *dA);
/* wss_recovery.c: the wall traction sigma n_out at the wall nodes (3 per node, zero elsewhere) by the L2
   projection of the face traction (LM_WSS_PROJECTION) or the consistent boundary flux (LM_WSS_CONSISTENT) */
enum { LM_WSS_AUTO, LM_WSS_AVERAGE, LM_WSS_PROJECTION, LM_WSS_CONSISTENT };
extern const char *const LmNSWSSMethods[4]; /* wss.c: the names of -ns_wss */
PetscErrorCode LmNSRecoverWallTraction(LmNS ns, PetscInt method, double *t);
/* bc_inlet.c: fills ns->g for inlet nodes (cap Poisson profile), ns->inlet_* */
PetscErrorCode LmNSSetUpInlet(LmNS ns);
/* precond.c */
PetscErrorCode LmNSSetUpSolver(LmNS ns);
/* precond.c: per-step solver settings; guess = a Stokes solve that is only Newton's initial guess */
PetscErrorCode LmNSSolverSetStep(LmNS ns, PetscBool guess);
/* pcd.c: the user Schur matrix (MATSHELL): PCD + grad-div (use_pcd) or -(mu + gamma) M_p^{-1} */
PetscErrorCode LmNSCreateSchurPCD(LmNS ns, PetscBool use_pcd, Mat *S);
/* p2mg.c: the rigid-body near null space of the velocity split, carrying the P2 -> P1 p-multigrid data (collective) */
PetscErrorCode LmNSVelocityNearNullSpace(LmNS ns, MatNullSpace *nsp);
/* p2mg.c: the vertex stars restricted to the owned dofs (the vertex's velocity dofs if it is owned, those of its
   owned incident edges), of every vertex with such a dof; CSR over velocity-split global indices (sorted within a
   star), in vertex order */
typedef struct {
  PetscInt  n;
  PetscInt *off, *idx;
} LmStarPatches;
/* p2mg.c: registers the PC type "lmp2mg" (the two-level P2 -> P1 p-multigrid of the velocity split; not collective) */
PetscErrorCode LmNSRegisterP2MG(void);
/* star_smoother.c: registers the PC type "lmstar" (multiplicative vertex-star smoother; not collective) */
PetscErrorCode LmNSRegisterStarSmoother(void);
/* precond.c: per-iteration solver settings, called by the Jacobian callback; picard = this iteration is a Picard step */
PetscErrorCode LmNSSolverSetIteration(LmNS ns, PetscBool picard);
/* p2p1_kernels.c */
typedef struct {
  double rho, mu, gamma;
  double supg; /* SUPG: the factor s of tau_K (solver/supg.c), 0 = off */
  LmNSPointFn force;
  void       *force_ctx;
  int         picard; /* Jacobian kernels: 1 = Oseen (Picard) linearisation, without the Newton reaction term
                         rho phi_i phi_j d_d u_c; 0 = Newton */
} LmNSKernelParams;
void LmP2P1Residual(const double X[4][3], const double ue[30], const double pe[4], const LmNSKernelParams *k, double R[34]);
void LmP2P1Jacobian(const double X[4][3], const double ue[30], const LmNSKernelParams *k, double K[34 * 34]);
/* p2p1_iso.c: the same on a curved (10-node) tetrahedron */
void LmP2P1ResidualIso(const double X[10][3], const double ue[30], const double pe[4], const LmNSKernelParams *k, double R[34]);
void LmP2P1JacobianIso(const double X[10][3], const double ue[30], const LmNSKernelParams *k, double K[34 * 34]);
/* supg.c: the SUPG term added to an element residual / Jacobian (straight geometry X: the vertices) */
double LmP2P1SUPGTau(const double X[4][3], const double ue[30], const LmNSKernelParams *k);
void   LmP2P1SUPGResidual(const double X[4][3], const double ue[30], const double pe[4], const LmNSKernelParams *k, double tau, double R[34]);
void   LmP2P1SUPGJacobian(const double X[4][3], const double ue[30], const double pe[4], const LmNSKernelParams *k, double tau, double K[34 * 34]);

#endif
