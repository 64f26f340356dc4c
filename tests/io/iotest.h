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

static inline double IoTestTetVol(const double *a, const double *b, const double *c, const double *d)
{
  double u[3], v[3], w[3], x[3];
  LmSub3(b, a, u);
  LmSub3(c, a, v);
  LmSub3(d, a, w);
  LmCross3(v, w, x);
  return LmDot3(u, x);
}

/* A small mixed volume: the box [0,1]^2 x [0,1] (times scale) with a layer of 2 prisms (z < 0.5,
   region 2 "fluid_layer") under 6 Kuhn tetrahedra (region 1 "fluid"); boundary: bottom = inlet
   (2 triangles), top = outlet_1 (2 triangles), sides = wall (4 quads + 8 triangles), all outward. */
static inline PetscErrorCode IoTestVolume(double scale, LmVolume *out)
{
  LmVolume v;
  double   ctr[3] = {0.5 * scale, 0.5 * scale, 0.5 * scale};
  LmInt    P[3][2][2];

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(&v));
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 2; j++)
      for (int i = 0; i < 2; i++) {
        double x[3] = {scale * i, scale * j, scale * 0.5 * k};
        PetscCall(LmVolumeAddPoint(v, x, &P[k][j][i]));
      }
  for (int t = 0; t < 2; t++) { /* prisms: bottom triangles (00,10,11) and (00,11,01) */
    LmInt b[2][3] = {{P[0][0][0], P[0][0][1], P[0][1][1]}, {P[0][0][0], P[0][1][1], P[0][1][0]}};
    LmInt c[6]    = {b[t][0], b[t][1], b[t][2], b[t][0] + 4, b[t][1] + 4, b[t][2] + 4};
    PetscCall(LmVolumeAddPrism(v, c, LM_REGION_FLUID_LAYER, NULL));
  }
  {
    const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
    for (int q = 0; q < 6; q++) {
      int   a[3] = {0, 0, 0};
      LmInt c[4];
      c[0] = P[1][0][0];
      for (int s = 0; s < 3; s++) {
        a[perm[q][s]] = 1;
        c[s + 1]      = P[1 + a[2]][a[1]][a[0]];
      }
      if (IoTestTetVol(&v->xyz[3 * c[0]], &v->xyz[3 * c[1]], &v->xyz[3 * c[2]], &v->xyz[3 * c[3]]) < 0) {
        LmInt t = c[2];
        c[2] = c[3], c[3] = t;
      }
      PetscCall(LmVolumeAddTet(v, c, LM_REGION_FLUID_CORE, NULL));
    }
  }
  /* boundary: bottom, top, then side triangles of the tet part and side quads of the prisms */
  {
    LmInt tris[12][4], nt = 0;
    for (int k = 0; k <= 2; k += 2) {
      LmInt tag = k ? LM_TAG_OUTLET0 + 1 : LM_TAG_INLET;
      tris[nt][0] = P[k][0][0], tris[nt][1] = P[k][0][1], tris[nt][2] = P[k][1][1], tris[nt++][3] = tag;
      tris[nt][0] = P[k][0][0], tris[nt][1] = P[k][1][1], tris[nt][2] = P[k][1][0], tris[nt++][3] = tag;
    }
    /* sides of the tet box: each side split along the diagonal through P[1][0][0] or P[2][1][1] */
    {
      LmInt s4[4][4] = {{P[1][0][0], P[1][0][1], P[2][0][1], P[2][0][0]}, {P[1][0][1], P[1][1][1], P[2][1][1], P[2][0][1]},
                        {P[1][1][1], P[1][1][0], P[2][1][0], P[2][1][1]}, {P[1][1][0], P[1][0][0], P[2][0][0], P[2][1][0]}};
      for (int f = 0; f < 4; f++) {
        /* the Kuhn diagonal of this side joins its corner nearest to P[1][0][0] with the one nearest to P[2][1][1] */
        LmInt q0 = s4[f][0], q1 = s4[f][1], q2 = s4[f][2], q3 = s4[f][3];
        if (q0 == P[1][0][0] || q2 == P[2][1][1]) { /* diagonal q0-q2, else q1-q3 */
          tris[nt][0] = q0, tris[nt][1] = q1, tris[nt][2] = q2, tris[nt++][3] = LM_TAG_WALL;
          tris[nt][0] = q0, tris[nt][1] = q2, tris[nt][2] = q3, tris[nt++][3] = LM_TAG_WALL;
        } else {
          tris[nt][0] = q0, tris[nt][1] = q1, tris[nt][2] = q3, tris[nt++][3] = LM_TAG_WALL;
          tris[nt][0] = q1, tris[nt][1] = q2, tris[nt][2] = q3, tris[nt++][3] = LM_TAG_WALL;
        }
      }
    }
    for (LmInt i = 0; i < nt; i++) {
      double *a = &v->xyz[3 * tris[i][0]], *b = &v->xyz[3 * tris[i][1]], *c = &v->xyz[3 * tris[i][2]];
      if (IoTestTetVol(ctr, a, b, c) < 0) {
        LmInt t = tris[i][1];
        tris[i][1] = tris[i][2], tris[i][2] = t;
      }
      PetscCall(LmVolumeAddBoundaryTri(v, tris[i], tris[i][3], NULL));
    }
    {
      LmInt s4[4][4] = {{P[0][0][0], P[0][0][1], P[1][0][1], P[1][0][0]}, {P[0][0][1], P[0][1][1], P[1][1][1], P[1][0][1]},
                        {P[0][1][1], P[0][1][0], P[1][1][0], P[1][1][1]}, {P[0][1][0], P[0][0][0], P[1][0][0], P[1][1][0]}};
      for (int f = 0; f < 4; f++) PetscCall(LmVolumeAddBoundaryQuad(v, s4[f], LM_TAG_WALL, NULL));
    }
  }
  PetscCall(LmTagTableSetStandard(&v->face_tags, LM_TAG_WALL));
  PetscCall(LmTagTableSetStandard(&v->face_tags, LM_TAG_INLET));
  PetscCall(LmTagTableSetStandard(&v->face_tags, LM_TAG_OUTLET0 + 1));
  PetscCall(LmTagTableSet(&v->region_tags, LM_REGION_FLUID_CORE, "fluid"));
  PetscCall(LmTagTableSet(&v->region_tags, LM_REGION_FLUID_LAYER, "fluid_layer"));
  *out = v;
  PetscFunctionReturn(0);
}

static inline int io_same_cells(LmInt n, LmInt m, int w, const LmInt *a, const LmInt *b, const LmInt *ta, const LmInt *tb)
{
  return n == m && (!n || (!memcmp(a, b, sizeof(LmInt) * w * n) && !memcmp(ta, tb, sizeof(LmInt) * n)));
}

/* 1 when volumes a and b are bitwise equal (points, cells, tags, names) */
static inline int IoTestSameVolume(LmVolume a, LmVolume b, char *why, size_t n)
{
  if (a->np != b->np || memcmp(a->xyz, b->xyz, 3 * sizeof(double) * a->np)) return snprintf(why, n, "points differ (%d vs %d)", (int)a->np, (int)b->np), 0;
  if (!io_same_cells(a->ntet, b->ntet, 4, a->tet, b->tet, a->tet_region, b->tet_region)) return snprintf(why, n, "tets differ (%d vs %d)", (int)a->ntet, (int)b->ntet), 0;
  if (!io_same_cells(a->nprism, b->nprism, 6, a->prism, b->prism, a->prism_region, b->prism_region)) return snprintf(why, n, "prisms differ (%d vs %d)", (int)a->nprism, (int)b->nprism), 0;
  if (!io_same_cells(a->nbtri, b->nbtri, 3, a->btri, b->btri, a->btri_tag, b->btri_tag)) return snprintf(why, n, "boundary triangles differ (%d vs %d)", (int)a->nbtri, (int)b->nbtri), 0;
  if (!io_same_cells(a->nbquad, b->nbquad, 4, a->bquad, b->bquad, a->bquad_tag, b->bquad_tag)) return snprintf(why, n, "boundary quads differ (%d vs %d)", (int)a->nbquad, (int)b->nbquad), 0;
  for (LmInt i = 0; i < a->face_tags.n; i++) {
    const char *nm = LmTagTableName(&b->face_tags, a->face_tags.id[i]);
    if (!nm || strcmp(nm, a->face_tags.name[i])) return snprintf(why, n, "face tag %d: %s vs %s", (int)a->face_tags.id[i], a->face_tags.name[i], nm ? nm : "(none)"), 0;
  }
  for (LmInt i = 0; i < a->region_tags.n; i++) {
    const char *nm = LmTagTableName(&b->region_tags, a->region_tags.id[i]);
    if (!nm || strcmp(nm, a->region_tags.name[i])) return snprintf(why, n, "region %d: %s vs %s", (int)a->region_tags.id[i], a->region_tags.name[i], nm ? nm : "(none)"), 0;
  }
  return snprintf(why, n, "same"), 1;
}

/* run a shell command, 1 when it exits 0 */
static inline int IoTestRun(const char *cmd)
{
  int r = system(cmd);
  return r == 0;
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
static inline PetscErrorCode IoTestKeepError(MPI_Comm comm, int line, const char *func, const char *file, PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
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
