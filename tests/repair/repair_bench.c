/* Repair benchmark (not a unit test; run by bench/repair_bench.sh): writes a fine arch-like bent tube
   (tapered, with wall ripples, two open ends and a small hole) of about N triangles (default 2 million)
   as binary STL, or takes an existing file (-in FILE), then times reading it and repairing it (weld,
   clean, split, orient, fill, cap), printing times and triangles per second.
   With -phantom NAME the input is lumen's phantom (e.g. arch, with -phantom_spacing 0.2) instead.
   usage: repair_bench [-n N] [-dir DIR] [-in FILE] [-keep FILE (write the tube only)] [-phantom NAME -phantom_spacing H] */
#include "lmio.h"
#include "lmrepair.h"
#include "lmphantom.h"
#include <math.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

static PetscErrorCode arch(PetscInt n, LmSurface *out)
{
  LmSurface s;
  LmInt     nv = (LmInt)sqrt(n / 2.0 * 2.0), nu = (LmInt)(n / (2.0 * nv)); /* aspect: 2 x longer than round */

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(LmSurfaceReserve(s, nu * (nv + 1), 2 * nu * nv));
  for (LmInt j = 0; j <= nv; j++) {
    double a = PETSC_PI * j / nv, c[3] = {40 * cos(a), 0, 40 * sin(a)}, tx[3] = {-sin(a), 0, cos(a)}, ey[3] = {0, 1, 0}, ex[3];
    LmCross3(tx, ey, ex);
    for (LmInt i = 0; i < nu; i++) {
      double th = 2 * PETSC_PI * i / nu, r = (12 - 2.0 * j / nv) * (1 + 0.01 * sin(40 * th) * sin(60 * a)), x[3];
      for (int d = 0; d < 3; d++) x[d] = c[d] + r * (cos(th) * ex[d] + sin(th) * ey[d]);
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
    }
  }
  for (LmInt j = 0; j < nv; j++)
    for (LmInt i = 0; i < nu; i++) {
      LmInt a = j * nu + i, b = j * nu + (i + 1) % nu, c = a + nu, d = b + nu;
      if (j == nv / 2 && i == nu / 3) continue; /* a small hole */
      PetscCall(LmSurfaceAddTriangle(s, a, d, b, 0, NULL));
      PetscCall(LmSurfaceAddTriangle(s, a, c, d, 0, NULL));
    }
  *out = s;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscInt  n = 2000000;
  char      dir[PETSC_MAX_PATH_LEN] = "/tmp", in[PETSC_MAX_PATH_LEN] = "", path[PETSC_MAX_PATH_LEN];
  PetscBool has_in, has_ph, has_keep;
  char      keep[PETSC_MAX_PATH_LEN];
  char      ph[64];
  LmSurface s;
  LmRepair  r;
  double    t0, t1, t2;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-n", &n, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-dir", dir, sizeof(dir), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-in", in, sizeof(in), &has_in));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-phantom", ph, sizeof(ph), &has_ph));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-keep", keep, sizeof(keep), &has_keep));
  if (has_keep) { /* only write the generated tube there */
    PetscCall(arch(n, &s));
    PetscCall(LmSurfaceWrite(s, keep));
    PetscCall(LmSurfaceDestroy(&s));
    PetscCall(PetscFinalize());
    return 0;
  }
  if (has_in) PetscCall(PetscStrncpy(path, in, sizeof(path)));
  else if (has_ph) {
    LmPhantomOptions po;
    LmPhantomType    type;
    double           tp = now();
    PetscCall(LmPhantomTypeFromName(ph, &type));
    PetscCall(LmPhantomOptionsDefault(type, &po));
    PetscCall(LmPhantomOptionsFromCommandLine(&po));
    PetscCall(LmPhantomGenerate(&po, &s, NULL));
    PetscCall(PetscSNPrintf(path, sizeof(path), "%s/lumen_repair_bench_%d.stl", dir, (int)getpid()));
    PetscCall(LmSurfaceWrite(s, path));
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "phantom %s, spacing %g: %d triangles (generated in %.1f s)\n", ph, po.spacing, (int)s->ntri, now() - tp));
    PetscCall(LmSurfaceDestroy(&s));
  } else {
    PetscCall(PetscSNPrintf(path, sizeof(path), "%s/lumen_repair_bench_%d.stl", dir, (int)getpid()));
    PetscCall(arch(n, &s));
    PetscCall(LmSurfaceWrite(s, path));
    PetscCall(LmSurfaceDestroy(&s));
  }
  clock_t c0 = clock();
  t0         = now();
  PetscCall(LmSurfaceRead(path, &s));
  t1 = now();
  PetscCall(LmRepairCreate(&r));
  PetscCall(LmRepairSetFromOptions(r));
  PetscCall(LmRepairApply(r, s));
  t2        = now();
  clock_t c2 = clock();
  PetscCall(LmRepairReportView(r, NULL));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "read %.3f s, repair %.3f s, read + repair %.3f s wall (%.3f s CPU) for %d triangles: %.3g triangles/s (target: < 5 s)\n", t1 - t0, t2 - t1, t2 - t0, (double)(c2 - c0) / CLOCKS_PER_SEC, (int)r->report.ntri_in, r->report.ntri_in / (t2 - t0)));
  PetscCall(LmRepairDestroy(&r));
  PetscCall(LmSurfaceDestroy(&s));
  if (!has_in) unlink(path);
  (void)has_ph;
  PetscCall(PetscFinalize());
  return 0;
}
