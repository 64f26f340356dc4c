/* Solver: expressions (LmExprParse / LmExprEval: precedence, associativity, functions, error messages naming the
 * option and the column) and -ns_inlet_profile on a small pipe: the expression 2 U (1 - (r/R)^2) gives the flow
 * rate U A_h as given (to the P2 interpolation error), and scaled by -ns_flow_rate the same field as the default
 * Poisson profile (both parabolic; WSS of both within 1 % of Hagen-Poiseuille); bad expressions are errors. */
#include "lmsolver.h"
#include "lmtest.h"
#include "meshgen.h"
#include <math.h>
#include <string.h>

static double ev(const char *src, double x, double y, double z, PetscErrorCode *err)
{
  const char *vars[3] = {"x", "y", "z"};
  double      val[3]  = {x, y, z}, r = NAN;
  LmExpr      e       = NULL;
  *err                = LmExprParse(src, "-test_expr", 3, vars, &e);
  if (!*err) r = LmExprEval(e, val);
  LmExprDestroy(&e);
  return r;
}

static PetscErrorCode solve(LmVolume v, const char *profile, double Q, double *qin, double *wss_err, const double **u, LmNS *nsout)
{
  LmNS        ns;
  LmWallField w = {0};
  double      ain, pin, tau, mu = 3.5e-3;

  PetscFunctionBegin;
  PetscCall(LmNSCreate(PETSC_COMM_WORLD, &ns));
  PetscCall(LmNSSetMesh(ns, v));
  PetscCall(LmNSSetMeshUnit(ns, 1e-3));
  PetscCall(LmNSSetFluid(ns, 0, mu));
  if (Q > 0) PetscCall(LmNSSetFlowRate(ns, Q));
  PetscCall(LmNSSetFromOptions(ns));
  PetscCall(LmNSSetInletProfile(ns, profile));
  PetscCall(LmNSSolve(ns));
  PetscCall(LmNSFaceIntegrals(ns, "inlet", qin, &ain, &pin));
  tau = 4 * mu * (-*qin) / (PETSC_PI * pow(sqrt(ain / PETSC_PI), 3));
  PetscCall(LmNSComputeWSS(ns, &w));
  *wss_err = 0;
  for (LmInt i = 0; i < w.nnode; i++)
    if (w.xyz[3 * i + 2] > 2 && w.xyz[3 * i + 2] < 4) *wss_err = PetscMax(*wss_err, fabs(LmNorm3(&w.wss[3 * i]) - tau) / tau);
  PetscCall(LmWallFieldDestroy(&w));
  PetscCall(LmNSGetSolution(ns, NULL, NULL, NULL, u, NULL));
  *nsout = ns;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscErrorCode err;
  LmVolume       v = NULL;
  LmNS           a = NULL, b = NULL, c = NULL;

  LM_TEST_BEGIN(argc, argv);
  {
    PetscBool set; /* MUMPS unless told otherwise: keeps the test quick */
    LM_TRY(PetscOptionsHasName(NULL, NULL, "-ns_direct", &set));
    if (!set) LM_TRY(PetscOptionsSetValue(NULL, "-ns_direct", "1"));
  }
  /* values */
  {
    struct {
      const char *s;
      double      x, y, z, want;
    } cases[] = {
      {"1 + 2 * 3", 0, 0, 0, 7},
      {"(1 + 2) * 3", 0, 0, 0, 9},
      {"2^3^2", 0, 0, 0, 512},       /* right-associative */
      {"-x^2", 3, 0, 0, -9},         /* unary minus below ^ */
      {"2^-1", 0, 0, 0, 0.5},
      {"8 / 4 / 2", 0, 0, 0, 1},     /* left-associative */
      {"x - y - z", 10, 3, 2, 5},
      {" sqrt(x*x + y*y) ", 3, 4, 0, 5},
      {"exp(0) + sin(pi/2) + cos(0) + abs(-2) + log(exp(1)) + tan(0)", 0, 0, 0, 6},
      {"1.5e-3 * 2e3", 0, 0, 0, 3},
      {"2*0.1*(1 - (x^2 + y^2)/1.5^2)", 0.75, 0, 0, 0.15},
      {"+z*-1", 0, 0, 4, -4},
    };
    for (size_t i = 0; i < sizeof(cases) / sizeof(cases[0]); i++) {
      double r = ev(cases[i].s, cases[i].x, cases[i].y, cases[i].z, &err);
      LM_EXPECT(!err && fabs(r - cases[i].want) < 1e-12 * (1 + fabs(cases[i].want)), "\"%s\" = %g (error %d), expected %g", cases[i].s, r, (int)err, cases[i].want);
    }
  }
  /* errors: the message names the option and the column */
  {
    struct {
      const char *s, *msg;
    } bad[] = {
      {"1 +", "column 4"}, {"(x + 1", "column 7"}, {"2 x", "column 3"}, {"foo(x)", "unknown name 'foo'"},
      {"sqrt x", "expected '('"}, {"x $ 2", "column 3"}, {"", "column 1"}, {"sin(x", "close sin("},
    };
    LM_TRY(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    for (size_t i = 0; i < sizeof(bad) / sizeof(bad[0]); i++) {
      const char *text = NULL;
      char       *spec = NULL;
      (void)ev(bad[i].s, 0, 0, 0, &err);
      if (err) PetscErrorMessage(err, &text, &spec);
      LM_EXPECT(err && spec && strstr(spec, "-test_expr") && strstr(spec, bad[i].msg), "\"%s\": error %d, message \"%s\" (wanted '%s')", bad[i].s, (int)err, spec ? spec : "", bad[i].msg);
      if (spec) printf("  \"%s\" -> %s\n", bad[i].s, spec);
    }
    LM_TRY(PetscPopErrorHandler());
  }
  /* -ns_inlet_profile on a pipe R = 1.5 mm, L = 6 mm */
  {
    const double  R = 1.5, U = 0.05, Q = 7.7e-7;
    double        q1, q2, q3, e1, e2, e3, du = 0, un = 0;
    const double *u2, *u3;
    LmInt         nv, ne;
    LM_TRY(LmTestPipe(R, 6.0, 4, 48, 3, &v));
    LM_TRY(solve(v, "2*0.05*(1 - (r/R)^2)", 0, &q1, &e1, &u2, &a));
    LM_TRY(solve(v, "1 - (x^2 + y^2)/R^2", Q, &q2, &e2, &u2, &b));
    LM_TRY(solve(v, NULL, Q, &q3, &e3, &u3, &c));
    LM_TRY(LmNSGetSolution(c, &nv, &ne, NULL, NULL, NULL));
    for (LmInt i = 0; i < 3 * (nv + ne); i++) {
      du += PetscSqr(u2[i] - u3[i]);
      un += PetscSqr(u3[i]);
    }
    printf("inlet profile 2U(1-(r/R)^2), U = %g m/s: Q %.6e m^3/s (U pi R^2 = %.6e), WSS max error %.3f %%\n", U, -q1, U * PETSC_PI * R * R * 1e-6, 100 * e1);
    printf("scaled to Q = %g: Q %.6e, WSS max error %.3f %%; Poisson profile: WSS max error %.3f %%; fields differ by %.2e (relative L2 at the nodes)\n", Q, -q2, 100 * e2, 100 * e3, sqrt(du / un));
    LM_EXPECT(fabs(-q1 - U * PETSC_PI * R * R * 1e-6) < 0.01 * U * PETSC_PI * R * R * 1e-6, "profile as given: Q %.6e vs U pi R^2 %.6e", -q1, U * PETSC_PI * R * R * 1e-6);
    LM_EXPECT(fabs(-q2 - Q) < 1e-10 * Q, "scaled profile: Q %.10e vs %.10e", -q2, Q);
    LM_EXPECT(e1 < 0.01 && e2 < 0.01 && e3 < 0.01, "WSS errors %.3f %% %.3f %% %.3f %%", 100 * e1, 100 * e2, 100 * e3);
    LM_EXPECT(sqrt(du / un) < 0.01, "expression and Poisson profiles differ by %.2e", sqrt(du / un));
  }
  /* bad expressions through the solver: errors, no solve */
  {
    LmNS        d = NULL;
    const char *text;
    char       *spec = NULL;
    LM_TRY(LmNSCreate(PETSC_COMM_WORLD, &d));
    LM_TRY(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    err = LmNSSetInletProfile(d, "1 - (r/R^2");
    if (err) PetscErrorMessage(err, &text, &spec);
    LM_EXPECT(err && spec && strstr(spec, "-ns_inlet_profile"), "unbalanced parenthesis accepted (error %d: %s)", (int)err, spec ? spec : "");
    printf("  -ns_inlet_profile \"1 - (r/R^2\" -> %s\n", spec ? spec : "");
    LM_TRY(LmNSSetMesh(d, v));
    LM_TRY(LmNSSetMeshUnit(d, 1e-3));
    LM_TRY(LmNSSetFluid(d, 0, 3.5e-3));
    LM_TRY(LmNSSetInletProfile(d, "-1"));
    err = LmNSSolve(d);
    spec = NULL;
    if (err) PetscErrorMessage(err, &text, &spec);
    LM_EXPECT(err && spec && strstr(spec, "not positive"), "an outflow profile was accepted (error %d: %s)", (int)err, spec ? spec : "");
    printf("  -ns_inlet_profile \"-1\" -> %s\n", spec ? spec : "");
    LM_TRY(PetscPopErrorHandler());
    LM_TRY(LmNSDestroy(&d));
  }
  LM_TRY(LmNSDestroy(&a));
  LM_TRY(LmNSDestroy(&b));
  LM_TRY(LmNSDestroy(&c));
  LM_TRY(LmVolumeDestroy(&v));
  LM_TEST_END();
}
