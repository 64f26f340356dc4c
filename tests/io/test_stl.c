/* STL I/O and atomic output: binary/ASCII round trips (bitwise), tags as solids and attribute words,
   binary files whose header starts with "solid", exact-duplicate merging, the real cases. */
#include "iotest.h"
#include "iopriv.h"

static PetscErrorCode roundtrip(LmSurface s, const char *path, PetscBool ascii, LmSurface *r)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-stl_ascii", ascii ? "1" : "0"));
  PetscCall(LmSurfaceWrite(s, path));
  PetscCall(PetscOptionsClearValue(NULL, "-stl_ascii"));
  PetscCall(LmSurfaceRead(path, r));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmSurface   s = NULL, r = NULL;
  char        why[256], p[512];
  const char *dir;

  LM_TEST_BEGIN(argc, argv);
  dir = IoTestTmpDir();
  LM_EXPECT(dir != NULL, "temporary folder");
  if (!dir) goto lm_test_end;

  /* exact floats: binary round trip is bitwise */
  LM_TRY(IoTestSurface(2.0, &s));
  snprintf(p, sizeof(p), "%s/a.stl", dir);
  LM_TRY(roundtrip(s, p, PETSC_FALSE, &r));
  LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "binary STL round trip: %s", why);
  LM_EXPECT(r->tags.n == 3 && !strcmp(LmTagTableName(&r->tags, 3), "outlet_1"), "tag names from the binary header");
  LM_TRY(LmSurfaceDestroy(&r));
  /* ASCII round trip with doubles that are not floats (%.17g) */
  for (LmInt i = 0; i < 3 * s->np; i++) s->xyz[i] *= 0.1;
  LM_TRY(roundtrip(s, p, PETSC_TRUE, &r));
  LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "ASCII STL round trip: %s", why);
  LM_TRY(LmSurfaceDestroy(&r));
  {
    char  *b;
    size_t n;
    LM_TRY(LmIoReadFile(p, &b, &n));
    LM_EXPECT(strstr(b, "solid wall\n") && strstr(b, "endsolid inlet\n") && strstr(b, "solid outlet_1\n"), "one solid per tag");
    PetscFree(b);
  }
  /* a binary file whose header starts with "solid" is binary */
  {
    FILE *f = fopen(p, "wb");
    char  h[84] = "solid but binary";
    float tri[12] = {0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0};
    unsigned short a = 0;
    unsigned int   one = 1;
    memcpy(h + 80, &one, 4);
    fwrite(h, 1, 84, f);
    fwrite(tri, 4, 12, f);
    fwrite(&a, 2, 1, f);
    fclose(f);
    LM_TRY(LmSurfaceRead(p, &r));
    LM_EXPECT(r->ntri == 1 && r->np == 3 && r->xyz[3] == 1.0 && r->tag[0] == 0, "binary STL with a 'solid' header: %d triangles", (int)r->ntri);
    LM_TRY(LmSurfaceDestroy(&r));
  }
  /* several named solids: standard names keep their numbers, others get new ones */
  {
    const char *txt = "solid inlet\n facet normal 0 0 0\n outer loop\n vertex 0 0 0\n vertex 1 0 0\n vertex 0 1 0\n endloop\n endfacet\nendsolid inlet\n"
                      "solid Branch A\n facet normal nan nan nan\n outer loop\n vertex 0 0 0\n vertex 0 1 0\n vertex 0 0 1\n endloop\n endfacet\nendsolid\n"
                      "solid outlet_4\nfacet normal 0 0 0\nouter loop\nvertex 1 0 0\nvertex 0 1 0\nvertex 0 0 1\nendloop\nendfacet\nendsolid outlet_4\n";
    LM_EXPECT(IoTestWriteBytes(p, txt, strlen(txt)), "write");
    LM_TRY(LmSurfaceRead(p, &r));
    LM_EXPECT(r->ntri == 3 && r->np == 4, "3 triangles on 4 merged points, got %d on %d", (int)r->ntri, (int)r->np);
    LM_EXPECT(r->tag[0] == LM_TAG_INLET && r->tag[1] == LM_IO_TAG_CUSTOM0 && r->tag[2] == LM_TAG_OUTLET0 + 4, "tags %d %d %d", (int)r->tag[0], (int)r->tag[1], (int)r->tag[2]);
    LM_EXPECT(!strcmp(LmTagTableName(&r->tags, LM_IO_TAG_CUSTOM0), "Branch A"), "custom name");
    LM_TRY(LmSurfaceDestroy(&r));
    LM_TRY(PetscOptionsSetValue(NULL, "-stl_merge", "0"));
    LM_TRY(LmSurfaceRead(p, &r));
    LM_TRY(PetscOptionsClearValue(NULL, "-stl_merge"));
    LM_EXPECT(r->np == 9, "-stl_merge 0 keeps the soup: %d points", (int)r->np);
    LM_TRY(LmSurfaceDestroy(&r));
  }
  /* atomic output: abort leaves nothing, commit leaves exactly the file */
  {
    LmOutFile f;
    int       n0 = IoTestCountFiles(dir);
    snprintf(p, sizeof(p), "%s/atomic.txt", dir);
    LM_TRY(LmFileOpenAtomic(p, "w", &f));
    fprintf(f.fp, "half");
    LM_TRY(LmFileAbort(&f));
    LM_EXPECT(IoTestCountFiles(dir) == n0 && access(p, F_OK) != 0, "abort leaves no file");
    LM_TRY(LmFileOpenAtomic(p, "w", &f));
    fprintf(f.fp, "whole");
    LM_EXPECT(access(p, F_OK) != 0, "destination appears only at commit");
    LM_TRY(LmFileCommit(&f));
    LM_EXPECT(IoTestCountFiles(dir) == n0 + 1 && access(p, R_OK) == 0, "commit leaves exactly the file");
    snprintf(p, sizeof(p), "%s/no/such/dir/x.stl", dir);
    IO_EXPECT_FAIL(LmSurfaceWrite(s, p), p, "cannot create");
  }
  LM_TRY(LmSurfaceDestroy(&s));

  /* the real cases: triangle and point counts from PROVENANCE.md (its 1e-6 rounding merge and the
     exact merge agree on these files) */
  {
    const struct {
      const char *f;
      LmInt       np, nt;
    } c[] = {{"airway_tree_raw/airways.stl", 11514, 23064},           {"aorta_vmtk_raw/aorta-surface.stl", 6468, 12932},
             {"aorta_vmtk_raw/aorta-surface-open-ends.stl", 6068, 11887}, {"aortic_arch/aorta2.stl", 20730, 41176},
             {"aortic_arch/aorta2_smoothed.stl", 6278, 12455},        {"carotid_bifurcation/bifurcation.stl", 8274, 16448},
             {"cerebral_aneurysm/aneurysm.stl", 10204, 20294},         {"coronary_tree/m1_fluid.stl", 7170, 14336},
             {"thoracic_aorta_raw/aorta.stl", 16273, 32466},          {"coronary_tree/BC0.stl", -1, 58},
             {"coronary_tree/BC1.stl", -1, 16}};
    for (size_t k = 0; k < sizeof(c) / sizeof(c[0]); k++) {
      LM_TRY(LmSurfaceRead(LmTestSharedCase(c[k].f), &r));
      LM_EXPECT(r->ntri == c[k].nt, "%s: %d triangles, expected %d", c[k].f, (int)r->ntri, (int)c[k].nt);
      LM_EXPECT(c[k].np < 0 || r->np == c[k].np, "%s: %d points, expected %d", c[k].f, (int)r->np, (int)c[k].np);
      printf("%s: %d points (PROVENANCE %d), %d triangles\n", c[k].f, (int)r->np, (int)c[k].np, (int)r->ntri);
      LM_TRY(LmSurfaceCheck(r));
      LM_TRY(LmSurfaceDestroy(&r));
    }
  }
  IoTestRemoveDir(dir);
  LM_TEST_END();
}
