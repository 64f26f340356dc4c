/* I/O benchmark (not a unit test; run by bench/io_bench.sh): writes a finely tessellated sphere as
   a binary STL of about N triangles (default 2 million), then times reading it back (whole-file read
   + exact duplicate merge) and writing it, printing times and triangles per second.
   usage: io_bench [-n N] [-dir DIR] [-keep FILE] */
#include "lmio.h"
#include <math.h>
#include <time.h>
#include <unistd.h>

static double now(void)
{
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return t.tv_sec + 1e-9 * t.tv_nsec;
}

/* UV sphere with m rings and 2m sectors: 4m(m-1) triangles */
static PetscErrorCode sphere(LmInt m, LmSurface *out)
{
  LmSurface s;
  LmInt     ns = 2 * m;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(&s));
  {
    double n[3] = {0, 0, 1}, sp[3] = {0, 0, -1};
    PetscCall(LmSurfaceAddPoint(s, n, NULL));
    for (LmInt i = 1; i < m; i++)
      for (LmInt j = 0; j < ns; j++) {
        double th = PETSC_PI * i / m, ph = 2 * PETSC_PI * j / ns, x[3] = {sin(th) * cos(ph), sin(th) * sin(ph), cos(th)};
        PetscCall(LmSurfaceAddPoint(s, x, NULL));
      }
    PetscCall(LmSurfaceAddPoint(s, sp, NULL));
  }
  for (LmInt j = 0; j < ns; j++) PetscCall(LmSurfaceAddTriangle(s, 0, 1 + j, 1 + (j + 1) % ns, LM_TAG_WALL, NULL));
  for (LmInt i = 1; i < m - 1; i++)
    for (LmInt j = 0; j < ns; j++) {
      LmInt a = 1 + (i - 1) * ns + j, b = 1 + (i - 1) * ns + (j + 1) % ns, c = a + ns, d = b + ns;
      PetscCall(LmSurfaceAddTriangle(s, a, c, d, LM_TAG_WALL, NULL));
      PetscCall(LmSurfaceAddTriangle(s, a, d, b, LM_TAG_WALL, NULL));
    }
  {
    LmInt sp = s->np - 1, base = 1 + (m - 2) * ns;
    for (LmInt j = 0; j < ns; j++) PetscCall(LmSurfaceAddTriangle(s, base + j, sp, base + (j + 1) % ns, LM_TAG_WALL, NULL));
  }
  *out = s;
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  PetscInt  n = 2000000;
  char      dir[PETSC_MAX_PATH_LEN] = "/tmp", path[PETSC_MAX_PATH_LEN], keep[PETSC_MAX_PATH_LEN] = "";
  LmSurface s, r;
  double    t0, tr, tw;
  LmInt     m;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-n", &n, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-dir", dir, sizeof(dir), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-keep", keep, sizeof(keep), NULL)); /* keep the file there */
  m = (LmInt)ceil(0.5 * (1 + sqrt(1.0 + (double)n)));
  PetscCall(sphere(m, &s));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/lumen_io_bench_%d.stl", dir, (int)getpid()));
  t0 = now();
  PetscCall(LmSurfaceWrite(s, path));
  tw = now() - t0;
  t0 = now();
  PetscCall(LmSurfaceRead(path, &r));
  tr = now() - t0;
  PetscCheck(r->ntri == s->ntri && r->np == s->np, PETSC_COMM_SELF, PETSC_ERR_PLIB, "read back %d/%d, wrote %d/%d", (int)r->np, (int)r->ntri, (int)s->np, (int)s->ntri);
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "binary STL, %d triangles, %d points (merged exactly on read)\n", (int)r->ntri, (int)r->np));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "read  %.3f s  %.3g triangles/s\n", tr, r->ntri / tr));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "write %.3f s  %.3g triangles/s\n", tw, s->ntri / tw));
  if (keep[0]) rename(path, keep);
  else unlink(path);
  PetscCall(LmSurfaceDestroy(&s));
  PetscCall(LmSurfaceDestroy(&r));
  PetscCall(PetscFinalize());
  return 0;
}
