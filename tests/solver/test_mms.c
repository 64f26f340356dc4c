/* Solver: quadrature exactness, then the method of manufactured solutions for steady Navier-Stokes on three
 * box meshes (Kuhn tets), Dirichlet velocity on five faces and the traction (do-nothing) condition with
 * manufactured data on x = 1.  Exact: u = (sin x cos y + cos z, -cos x sin y + sin z, sin(x+y)) (div-free),
 * p = sin(x+y+z), rho = mu = 1.  Asserts the rates of |u|_L2 ~ h^3, |grad u|_L2 ~ h^2, |p|_L2 ~ h^2 within 0.3,
 * and the Jacobian assembly rate. */
#include "lmsolver.h"
#include "../../solver/nsimpl.h"
#include "lmtest.h"
#include "meshgen.h"
#include <math.h>

static void exact(const double x[3], double u[3], double G[9], double *p, void *ctx)
{
  const double X = x[0], Y = x[1], Z = x[2];
  u[0] = sin(X) * cos(Y) + cos(Z);
  u[1] = -cos(X) * sin(Y) + sin(Z);
  u[2] = sin(X + Y);
  G[0] = cos(X) * cos(Y); G[1] = -sin(X) * sin(Y); G[2] = -sin(Z);
  G[3] = sin(X) * sin(Y); G[4] = -cos(X) * cos(Y); G[5] = cos(Z);
  G[6] = cos(X + Y);      G[7] = cos(X + Y);       G[8] = 0;
  *p = sin(X + Y + Z);
}

static void force(const double x[3], double f[3], void *ctx)
{
  const double X = x[0], Y = x[1], Z = x[2];
  double       u[3], G[9], p, lap[3];
  exact(x, u, G, &p, ctx);
  lap[0] = -2 * sin(X) * cos(Y) - cos(Z);
  lap[1] = 2 * cos(X) * sin(Y) - sin(Z);
  lap[2] = -2 * sin(X + Y);
  for (int c = 0; c < 3; c++) f[c] = -lap[c] + (u[0] * G[3 * c] + u[1] * G[3 * c + 1] + u[2] * G[3 * c + 2]) + cos(X + Y + Z);
}

static void bcvel(const double x[3], double u[3], void *ctx)
{
  double G[9], p;
  exact(x, u, G, &p, ctx);
}

/* on x = 1 (n = e_x): mu du/dn - p n */
static void traction(const double x[3], double h[3], void *ctx)
{
  double u[3], G[9], p;
  exact(x, u, G, &p, ctx);
  for (int c = 0; c < 3; c++) h[c] = G[3 * c + 0];
  h[0] -= p;
}

static LmInt box_tag(const double c[3], void *ctx) { return c[0] > 1 - 1e-9 ? LM_TAG_OUTLET0 + 1 : LM_TAG_WALL; }

static double fact(int n) { double f = 1; for (int i = 2; i <= n; i++) f *= i; return f; }

int main(int argc, char **argv)
{
  const LmInt ns_[3] = {3, 6, 9};
  double      eu[3], eg[3], ep[3], h[3];

  LM_TEST_BEGIN(argc, argv);
  {
    PetscBool set; /* MUMPS unless told otherwise: keeps the suite quick */
    LM_TRY(PetscOptionsHasName(NULL, NULL, "-ns_direct", &set));
    if (!set) LM_TRY(PetscOptionsSetValue(NULL, "-ns_direct", "1"));
  }
  /* quadrature exactness: int_T x^a y^b z^c = a! b! c! / (a+b+c+3)! on the reference tet */
  {
    double worst14 = 0, worst4 = 0, worst6 = 0;
    for (int a = 0; a <= 5; a++)
      for (int b = 0; a + b <= 5; b++)
        for (int c = 0; a + b + c <= 5; c++) {
          double ex = fact(a) * fact(b) * fact(c) / fact(a + b + c + 3), s = 0;
          for (int q = 0; q < LM_TET_NQ; q++) s += LmTetQ14[q][4] / 6 * pow(LmTetQ14[q][1], a) * pow(LmTetQ14[q][2], b) * pow(LmTetQ14[q][3], c);
          worst14 = PetscMax(worst14, PetscAbsReal(s - ex) / ex);
          if (a + b + c <= 2) {
            s = 0;
            for (int q = 0; q < LM_TET_NQ2; q++) s += LmTetQ4[q][4] / 6 * pow(LmTetQ4[q][1], a) * pow(LmTetQ4[q][2], b) * pow(LmTetQ4[q][3], c);
            worst4 = PetscMax(worst4, PetscAbsReal(s - ex) / ex);
          }
        }
    for (int a = 0; a <= 4; a++)
      for (int b = 0; a + b <= 4; b++) {
        double ex = fact(a) * fact(b) / fact(a + b + 2), s = 0;
        for (int q = 0; q < LM_TRI_NQ; q++) s += LmTriQ6[q][3] / 2 * pow(LmTriQ6[q][1], a) * pow(LmTriQ6[q][2], b);
        worst6 = PetscMax(worst6, PetscAbsReal(s - ex) / ex);
      }
    LM_EXPECT(worst14 < 1e-12 && worst4 < 1e-12 && worst6 < 1e-12, "quadrature exactness: tet14 %g tet4 %g tri6 %g", worst14, worst4, worst6);
  }
  for (int l = 0; l < 3; l++) {
    LmVolume  v = NULL;
    LmNS      ns = NULL;
    LmNSStats st;
    LM_TRY(LmTestBox(ns_[l], 1.0, box_tag, NULL, &v));
    LM_TRY(LmNSCreate(PETSC_COMM_WORLD, &ns));
    LM_TRY(LmNSSetMesh(ns, v));
    LM_TRY(LmNSSetFluid(ns, 1.0, 1.0));
    LM_TRY(LmNSSetBodyForce(ns, force, NULL));
    LM_TRY(LmNSSetBoundaryVelocity(ns, bcvel, NULL));
    LM_TRY(LmNSSetOutletTraction(ns, traction, NULL));
    LM_TRY(LmNSSetFromOptions(ns));
    LM_TRY(LmNSSolve(ns));
    LM_TRY(LmNSComputeErrors(ns, exact, NULL, &eu[l], &eg[l], &ep[l]));
    LM_TRY(LmNSGetStats(ns, &st));
    h[l] = 1.0 / ns_[l];
    printf("mms n=%d tets=%d dofs=%d: |u-uh|_L2 %.3e |grad(u-uh)|_L2 %.3e |p-ph|_L2 %.3e  Newton %d Krylov %d, Jacobian %.0f tets/s, mass imbalance %.1e\n", (int)ns_[l], (int)v->ntet, (int)st.ndofs, eu[l], eg[l], ep[l], (int)st.newton_its, (int)st.krylov_its, st.jacobian_rate, st.mass_imbalance);
    if (l == 2) LM_EXPECT(st.jacobian_rate > 20000, "Jacobian assembly %.0f P2 tets/s, target 20000", st.jacobian_rate);
    LM_TRY(LmNSDestroy(&ns));
    LM_TRY(LmVolumeDestroy(&v));
  }
  for (int l = 1; l < 3; l++) {
    double ru = log(eu[l - 1] / eu[l]) / log(h[l - 1] / h[l]), rg = log(eg[l - 1] / eg[l]) / log(h[l - 1] / h[l]), rp = log(ep[l - 1] / ep[l]) / log(h[l - 1] / h[l]);
    printf("rates h=%.3f->%.3f: u L2 %.2f (3), u H1 %.2f (2), p L2 %.2f (2)\n", h[l - 1], h[l], ru, rg, rp);
    if (l == 2) {
      LM_EXPECT(PetscAbsReal(ru - 3) < 0.3, "velocity L2 rate %.2f, expected 3", ru);
      LM_EXPECT(PetscAbsReal(rg - 2) < 0.3, "velocity H1 rate %.2f, expected 2", rg);
      LM_EXPECT(PetscAbsReal(rp - 2) < 0.3, "pressure L2 rate %.2f, expected 2", rp);
    }
  }
  LM_TEST_END();
}
