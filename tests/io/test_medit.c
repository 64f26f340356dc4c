/* medit .mesh and .sol: round trips (bitwise, %.17g) of surfaces, mixed volumes, scalar and tensor
   solutions; meshio reads the .mesh files lumen writes. */
#include "iotest.h"

int main(int argc, char **argv)
{
  LmSurface   s = NULL, r = NULL;
  LmVolume    v = NULL, w = NULL;
  char        why[256], p[512], cmd[2048];
  const char *dir;
  int         have_meshio = access("/usr/bin/python3", X_OK) == 0 && access("/usr/lib/python3/dist-packages/meshio", R_OK) == 0;

  LM_TEST_BEGIN(argc, argv);
  dir = IoTestTmpDir();
  LM_EXPECT(dir != NULL, "temporary folder");
  if (!dir) goto lm_test_end;
  LM_TRY(IoTestSurface(0.1, &s));
  LM_TRY(IoTestVolume(0.3, &v));
  snprintf(p, sizeof(p), "%s/s.mesh", dir);
  LM_TRY(LmSurfaceWrite(s, p));
  LM_TRY(LmSurfaceRead(p, &r));
  LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "surface .mesh round trip: %s", why);
  LM_TRY(LmSurfaceDestroy(&r));
  snprintf(p, sizeof(p), "%s/v.mesh", dir);
  LM_TRY(LmVolumeWrite(v, p));
  LM_TRY(LmVolumeRead(p, &w));
  LM_EXPECT(IoTestSameVolume(v, w, why, sizeof(why)), "volume .mesh round trip: %s", why);
  LM_TRY(LmVolumeDestroy(&w));
  if (have_meshio) {
    snprintf(cmd, sizeof(cmd),
             "/usr/bin/python3 -c \"\nimport meshio\nm=meshio.read('%s')\nc={}\nfor b in m.cells: c[b.type]=c.get(b.type,0)+len(b.data)\n"
             "assert c=={'triangle':12,'quad':4,'tetra':6,'wedge':2}, c\nassert len(m.points)==12\n"
             "refs=sorted(set(sum([list(x) for x in m.cell_data['medit:ref']],[])))\nassert refs==[1,2,3], refs\n\"",
             p);
    LM_EXPECT(IoTestRun(cmd), "meshio reads %s", p);
  }
  /* solutions: a scalar size and a symmetric tensor metric, bitwise */
  {
    double *a, *b = NULL, *m;
    LmInt   np;
    int     nc;
    LM_TRY(PetscMalloc1(v->np, &a));
    LM_TRY(PetscMalloc1(6 * v->np, &m));
    for (LmInt i = 0; i < v->np; i++) {
      a[i] = 0.1 + i / 3.0;
      for (int c = 0; c < 6; c++) m[6 * i + c] = (c == 0 || c == 3 || c == 5 ? 100.0 : 1.0 / 7) * (1 + i) + c;
    }
    snprintf(p, sizeof(p), "%s/v.sol", dir);
    LM_TRY(LmSolWrite(p, v->np, 1, a));
    LM_TRY(LmSolRead(p, &np, &nc, &b));
    LM_EXPECT(np == v->np && nc == 1 && !memcmp(a, b, sizeof(double) * np), "scalar .sol round trip");
    LM_TRY(PetscFree(b));
    LM_TRY(LmSolWrite(p, v->np, 6, m));
    LM_TRY(LmSolRead(p, &np, &nc, &b));
    LM_EXPECT(np == v->np && nc == 6 && !memcmp(m, b, sizeof(double) * 6 * np), "tensor .sol round trip");
    LM_TRY(PetscFree(b));
    { /* the file is in medit order: first vertex xx xy yy xz yz zz */
      FILE  *f = fopen(p, "r");
      char   line[512];
      double x[6];
      int    ok = 0;
      while (f && fgets(line, sizeof(line), f))
        if (sscanf(line, "%lf %lf %lf %lf %lf %lf", &x[0], &x[1], &x[2], &x[3], &x[4], &x[5]) == 6) {
          ok = x[0] == m[0] && x[1] == m[1] && x[2] == m[3] && x[3] == m[2] && x[4] == m[4] && x[5] == m[5];
          break;
        }
      if (f) fclose(f);
      LM_EXPECT(ok, "tensor written in medit order m11 m12 m22 m13 m23 m33");
    }
    LM_TRY(PetscFree(a));
    LM_TRY(PetscFree(m));
  }
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmVolumeDestroy(&v));
  IoTestRemoveDir(dir);
  LM_TEST_END();
}
