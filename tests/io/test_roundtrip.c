/* Round trips across formats, preserving points, cells and tags exactly (bitwise):
   surface STL -> MSH -> VTU -> .mesh -> OBJ -> PLY -> VTP -> STL (ASCII) -> MSH (binary);
   volume MSH -> VTU -> .mesh -> MSH (binary); a real case through every format; and `lumen convert`
   (LUMEN_EXE): STL -> binary MSH -> VTP, VTU volume -> STL boundary. */
#define _XOPEN_SOURCE 700 /* realpath */
#include "iotest.h"
#include <limits.h>

static PetscErrorCode set_opt(const char *o, const char *v)
{
  PetscFunctionBegin;
  if (v) PetscCall(PetscOptionsSetValue(NULL, o, v));
  else PetscCall(PetscOptionsClearValue(NULL, o));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmSurface   s0 = NULL, s = NULL, r = NULL;
  LmVolume    v0 = NULL, v = NULL, w = NULL;
  char        why[256], p[512], cmd[8192];
  const char *dir, *exe = getenv("LUMEN_EXE");
  const char *chain[] = {"stl", "msh", "vtu", "mesh", "obj", "ply", "vtp", "stl", "msh"};
  const char *vchain[] = {"msh", "vtu", "mesh", "msh"};

  LM_TEST_BEGIN(argc, argv);
  dir = IoTestTmpDir();
  LM_EXPECT(dir != NULL, "temporary folder");
  if (!dir) goto lm_test_end;
  /* exact floats (binary STL stores floats); the chain ends with ASCII STL and binary MSH */
  LM_TRY(IoTestSurface(2.0, &s0));
  LM_TRY(LmSurfaceDuplicate(s0, &s));
  for (int k = 0; k < (int)(sizeof(chain) / sizeof(chain[0])); k++) {
    snprintf(p, sizeof(p), "%s/chain%d.%s", dir, k, chain[k]);
    LM_TRY(set_opt("-stl_ascii", k == 7 ? "1" : NULL));
    LM_TRY(set_opt("-msh_binary", k == 8 ? "1" : NULL));
    LM_TRY(LmSurfaceWrite(s, p));
    LM_TRY(LmSurfaceRead(p, &r));
    LM_EXPECT(IoTestSameSurface(s0, r, why, sizeof(why)), "surface after %s (step %d): %s", chain[k], k, why);
    LM_TRY(LmSurfaceDestroy(&s));
    s = r;
    r = NULL;
  }
  LM_TRY(set_opt("-stl_ascii", NULL));
  LM_TRY(set_opt("-msh_binary", NULL));
  LM_TRY(IoTestVolume(0.7, &v0));
  LM_TRY(LmVolumeDuplicate(v0, &v));
  for (int k = 0; k < 4; k++) {
    snprintf(p, sizeof(p), "%s/vchain%d.%s", dir, k, vchain[k]);
    LM_TRY(set_opt("-msh_binary", k == 3 ? "1" : NULL));
    LM_TRY(LmVolumeWrite(v, p));
    LM_TRY(LmVolumeRead(p, &w));
    LM_EXPECT(IoTestSameVolume(v0, w, why, sizeof(why)), "volume after %s (step %d): %s", vchain[k], k, why);
    LM_TRY(LmVolumeDestroy(&v));
    v = w;
    w = NULL;
  }
  LM_TRY(set_opt("-msh_binary", NULL));
  /* a real segmentation: aorta2.stl (41176 triangles) through every surface format, each compared
     with the original bitwise */
  {
    const char *fmts[] = {"msh", "vtu", "vtp", "mesh", "obj", "ply", "stl"};
    LM_TRY(LmSurfaceDestroy(&s0));
    LM_TRY(LmSurfaceRead(LmTestSharedCase("aortic_arch/aorta2.stl"), &s0));
    for (int k = 0; k < 7; k++) {
      snprintf(p, sizeof(p), "%s/aorta2.%s", dir, fmts[k]);
      LM_TRY(LmSurfaceWrite(s0, p));
      LM_TRY(LmSurfaceRead(p, &r));
      LM_EXPECT(IoTestSameSurface(s0, r, why, sizeof(why)), "aorta2 through %s: %s", fmts[k], why);
      LM_TRY(LmSurfaceDestroy(&r));
    }
  }
  /* the command line: STL -> binary MSH -> VTP, then VTU volume -> .mesh -> STL boundary */
  if (exe) {
    char casep[PATH_MAX];
    if (!realpath(LmTestSharedCase("aortic_arch/aorta2.stl"), casep)) casep[0] = 0;
    snprintf(cmd, sizeof(cmd), "cd '%s' && '%s' convert '%s' -o c1.msh -msh_binary > c.log 2>&1 && '%s' convert c1.msh -o c2.vtp >> c.log 2>&1 && '%s' convert vchain1.vtu -o c4.stl >> c.log 2>&1", dir, exe, casep, exe, exe);
    LM_EXPECT(IoTestRun(cmd), "lumen convert chain runs");
    snprintf(p, sizeof(p), "%s/c2.vtp", dir);
    LM_TRY(LmSurfaceRead(p, &r));
    LM_EXPECT(IoTestSameSurface(s0, r, why, sizeof(why)), "aorta2 through lumen convert STL->MSH->VTP: %s", why);
    LM_TRY(LmSurfaceDestroy(&r));
    snprintf(p, sizeof(p), "%s/c4.stl", dir);
    LM_TRY(LmSurfaceRead(p, &r));
    {
      LmSurfaceTopology t;
      LM_TRY(LmSurfaceComputeTopology(r, &t));
      LM_EXPECT(r->ntri == v0->nbtri + 2 * v0->nbquad && t.nboundary_edges == 0 && t.ninconsistent_edges == 0 && PetscAbsReal(t.volume - 0.343) < 1e-6,
                "volume -> STL gives its closed boundary: %d triangles, %d boundary edges, volume %g", (int)r->ntri, (int)t.nboundary_edges, t.volume);
      LM_EXPECT(r->tag[0] == v0->btri_tag[0] && r->tags.n == 3, "boundary keeps its tags");
    }
    LM_TRY(LmSurfaceDestroy(&r));
  } else LM_EXPECT(exe != NULL, "LUMEN_EXE is not set");
  LM_TRY(LmSurfaceDestroy(&s0));
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmVolumeDestroy(&v0));
  LM_TRY(LmVolumeDestroy(&v));
  IoTestRemoveDir(dir);
  LM_TEST_END();
}
