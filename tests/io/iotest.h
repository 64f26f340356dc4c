/* Helpers shared by the I/O tests: small tagged meshes, exact comparisons, temporary folders. */
#ifndef LUMEN_IOTEST_H
#define LUMEN_IOTEST_H

#include "lmio.h"
#include "lmtest.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

/* A closed tagged surface: an octahedron subdivided once (18 points, 32 triangles) with tags wall
   (upper half), inlet and outlet_1 (lower half split), points in order of first use so that
   readers that renumber by first appearance give the same numbering.  scale lets tests use values
   that are (or are not) exact floats. */
static inline PetscErrorCode IoTestSurface(double scale, LmSurface *out)
{
  const double p[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  const LmInt  t[8][3] = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}};
  LmSurface    s, r;
  LmInt       *map, nu;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(&s));
  for (int f = 0; f < 8; f++) {
    double m[6][3];
    LmInt  b = s->np;
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++) m[k][d] = scale * p[t[f][k]][d];
    for (int k = 0; k < 3; k++)
      for (int d = 0; d < 3; d++) m[3 + k][d] = 0.5 * (m[k][d] + m[(k + 1) % 3][d]);
    for (int k = 0; k < 6; k++) PetscCall(LmSurfaceAddPoint(s, m[k], NULL));
    {
      LmInt tag = f < 4 ? LM_TAG_WALL : (f < 6 ? LM_TAG_INLET : LM_TAG_OUTLET0 + 1);
      PetscCall(LmSurfaceAddTriangle(s, b + 0, b + 3, b + 5, tag, NULL));
      PetscCall(LmSurfaceAddTriangle(s, b + 3, b + 1, b + 4, tag, NULL));
      PetscCall(LmSurfaceAddTriangle(s, b + 5, b + 4, b + 2, tag, NULL));
      PetscCall(LmSurfaceAddTriangle(s, b + 3, b + 4, b + 5, tag, NULL));
    }
  }
  PetscCall(LmSurfaceMergeExactPoints(s, NULL));
  /* renumber points by first use */
  PetscCall(PetscMalloc1(s->np, &map));
  for (LmInt i = 0; i < s->np; i++) map[i] = -1;
  nu = 0;
  PetscCall(LmSurfaceCreate(&r));
  for (LmInt k = 0; k < 3 * s->ntri; k++)
    if (map[s->tri[k]] < 0) {
      map[s->tri[k]] = nu++;
      PetscCall(LmSurfaceAddPoint(r, &s->xyz[3 * s->tri[k]], NULL));
    }
  for (LmInt i = 0; i < s->ntri; i++) PetscCall(LmSurfaceAddTriangle(r, map[s->tri[3 * i]], map[s->tri[3 * i + 1]], map[s->tri[3 * i + 2]], s->tag[i], NULL));
  PetscCall(LmTagTableSetStandard(&r->tags, LM_TAG_WALL));
  PetscCall(LmTagTableSetStandard(&r->tags, LM_TAG_INLET));
  PetscCall(LmTagTableSetStandard(&r->tags, LM_TAG_OUTLET0 + 1));
  PetscCall(PetscFree(map));
  PetscCall(LmSurfaceDestroy(&s));
  *out = r;
  PetscFunctionReturn(0);
}

/* 1 when a and b have bitwise equal points, triangles, tags and tag names */
static inline int IoTestSameSurface(LmSurface a, LmSurface b, char *why, size_t n)
{
  if (a->np != b->np || a->ntri != b->ntri) return snprintf(why, n, "sizes %d/%d vs %d/%d", (int)a->np, (int)a->ntri, (int)b->np, (int)b->ntri), 0;
  if (memcmp(a->xyz, b->xyz, 3 * sizeof(double) * a->np)) return snprintf(why, n, "coordinates differ"), 0;
  if (memcmp(a->tri, b->tri, 3 * sizeof(LmInt) * a->ntri)) return snprintf(why, n, "triangles differ"), 0;
  if (memcmp(a->tag, b->tag, sizeof(LmInt) * a->ntri)) return snprintf(why, n, "tags differ"), 0;
  for (LmInt i = 0; i < a->tags.n; i++) {
    const char *nm = LmTagTableName(&b->tags, a->tags.id[i]);
    if (!nm || strcmp(nm, a->tags.name[i])) return snprintf(why, n, "tag %d named %s vs %s", (int)a->tags.id[i], a->tags.name[i], nm ? nm : "(none)"), 0;
  }
  return snprintf(why, n, "same"), 1;
}

/* a fresh temporary folder (static buffer) */
static inline const char *IoTestTmpDir(void)
{
  static char dir[256];
  const char *base = getenv("TMPDIR");
  snprintf(dir, sizeof(dir), "%s/lumen_io_XXXXXX", base && base[0] ? base : "/tmp");
  if (!mkdtemp(dir)) return NULL;
  return dir;
}

/* number of entries in a folder (to check no temporaries are left) */
#include <dirent.h>
static inline int IoTestCountFiles(const char *dir)
{
  DIR           *d = opendir(dir);
  struct dirent *e;
  int            n = 0;
  if (!d) return -1;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) n++;
  closedir(d);
  return n;
}

static inline void IoTestRemoveDir(const char *dir)
{
  DIR           *d = opendir(dir);
  struct dirent *e;
  char           p[512];
  if (!d) return;
  while ((e = readdir(d)))
    if (strcmp(e->d_name, ".") && strcmp(e->d_name, "..")) {
      snprintf(p, sizeof(p), "%s/%s", dir, e->d_name);
      unlink(p);
    }
  closedir(d);
  rmdir(dir);
}

/* write bytes to a file */
static inline int IoTestWriteBytes(const char *path, const void *b, size_t n)
{
  FILE *f = fopen(path, "wb");
  if (!f) return 0;
  if (n && fwrite(b, 1, n, f) != n) {
    fclose(f);
    return 0;
  }
  return fclose(f) == 0;
}

/* Expected errors: a handler that keeps the first message quietly, so tests can check it names the
   file and the problem. */
static char io_test_errmsg[2048];
static PetscErrorCode IoTestKeepError(MPI_Comm comm, int line, const char *func, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  if (p == PETSC_ERROR_INITIAL) snprintf(io_test_errmsg, sizeof(io_test_errmsg), "%s", mess ? mess : "");
  return n;
}
/* run call expecting an error whose message contains s1 and s2 */
#define IO_EXPECT_FAIL(call, s1, s2) \
  do { \
    PetscErrorCode e_; \
    io_test_errmsg[0] = 0; \
    PetscPushErrorHandler(IoTestKeepError, NULL); \
    e_ = (call); \
    PetscPopErrorHandler(); \
    LM_EXPECT(e_ != 0 && strstr(io_test_errmsg, (s1)) && strstr(io_test_errmsg, (s2)), "%s: expected an error mentioning '%s' and '%s', got %d: %s", #call, (s1), (s2), (int)e_, io_test_errmsg); \
  } while (0)
#endif
