/* Wavefront OBJ reader and writer (geometry only).  Format: Wavefront Technologies, "Object Files
 * (.obj)", Advanced Visualizer manual, appendix B1: "v x y z [w]" vertices, "f i j k ..." polygons
 * whose entries are "i", "i/t", "i//n" or "i/t/n", 1-based or negative (relative to the last vertex
 * read), "g NAME" groups.  Polygons are triangulated as fans (v0, vi, vi+1); groups become tags
 * (standard names keep their numbers, see lmio.h).  Other statements (vt, vn, o, s, usemtl, mtllib,
 * l, p, ...) are ignored. */
#include "iopriv.h"
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>

typedef struct {
  char (*name)[LM_TAG_NAME_LEN];
  int    n, cap;
} Groups;

static PetscErrorCode group_index(Groups *g, const char *name, int *k)
{
  PetscFunctionBegin;
  for (int i = 0; i < g->n; i++)
    if (!strcmp(g->name[i], name)) {
      *k = i;
      PetscFunctionReturn(0);
    }
  if (g->n == g->cap) {
    char (*nn)[LM_TAG_NAME_LEN];
    g->cap = g->cap ? 2 * g->cap : 8;
    PetscCall(PetscMalloc1(g->cap, &nn));
    if (g->n) PetscCall(PetscArraycpy(nn, g->name, g->n));
    PetscCall(PetscFree(g->name));
    g->name = nn;
  }
  snprintf(g->name[g->n], LM_TAG_NAME_LEN, "%s", name);
  *k = g->n++;
  PetscFunctionReturn(0);
}

static PetscErrorCode obj_parse(const char *path, const char *buf, size_t len, LmSurface s, Groups *g, LmInt **polyp)
{
  const char *p = buf, *end = buf + len;
  long        line = 0;
  int         cur = 0; /* group 0 = "" (no group) */
  LmInt      *poly = NULL; /* polygon being read (owned by the caller through *polyp) */
  size_t      pcap = 0;

  PetscFunctionBegin;
  {
    int k;
    PetscCall(group_index(g, "", &k));
  }
  for (size_t i = 0; i < len; i++) PetscCheck(buf[i] != 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: not an OBJ file (binary data at byte %zu)", path, i);
  while (p < end) {
    const char *eol = memchr(p, '\n', (size_t)(end - p));
    const char *q;
    if (!eol) eol = end;
    line++;
    while (p < eol && (*p == ' ' || *p == '\t' || *p == '\r')) p++;
    q = p;
    if (q + 1 < eol && q[0] == 'v' && (q[1] == ' ' || q[1] == '\t')) {
      double x[3];
      char  *e;
      q += 2;
      for (int c = 0; c < 3; c++) {
        x[c] = strtod(q, &e);
        PetscCheck(e != q && e <= eol, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: vertex needs 3 coordinates", path, line);
        PetscCheck(isfinite(x[c]), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: vertex coordinate is not finite (NaN or Inf)", path, line);
        q = e;
      }
      PetscCheck(s->np < LM_INT_MAX - 1, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: too many vertices", path);
      PetscCall(LmSurfaceAddPoint(s, x, NULL));
    } else if (q + 1 < eol && q[0] == 'f' && (q[1] == ' ' || q[1] == '\t')) {
      size_t nv = 0;
      q += 2;
      for (;;) {
        char *e;
        long  idx;
        while (q < eol && isspace((unsigned char)*q)) q++;
        if (q >= eol) break;
        errno = 0;
        idx   = strtol(q, &e, 10);
        PetscCheck(e != q, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: malformed face entry \"%.20s\"", path, line, q);
        PetscCheck(errno != ERANGE && idx != 0 && idx <= (long)s->np && idx >= -(long)s->np, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: face refers to vertex %ld, out of range (%d vertices so far; 1-based, or negative from the last)", path, line, idx, (int)s->np);
        if (nv == pcap) {
          LmInt *np2;
          pcap = pcap ? 2 * pcap : 16;
          PetscCall(PetscMalloc1(pcap, &np2));
          if (nv) PetscCall(PetscArraycpy(np2, poly, nv));
          PetscCall(PetscFree(poly));
          poly = *polyp = np2;
        }
        poly[nv++] = (LmInt)(idx > 0 ? idx - 1 : s->np + idx);
        q          = e;
        while (q < eol && !isspace((unsigned char)*q)) q++; /* /t/n */
      }
      PetscCheck(nv >= 3, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: face with %zu vertices (at least 3 needed)", path, line, nv);
      for (size_t k = 1; k + 1 < nv; k++) PetscCall(LmSurfaceAddTriangle(s, poly[0], poly[k], poly[k + 1], cur, NULL)); /* group index for now */
    } else if (q < eol && q[0] == 'g' && (q + 1 == eol || isspace((unsigned char)q[1]))) {
      char   name[LM_TAG_NAME_LEN];
      size_t k = 0;
      q++;
      while (q < eol && isspace((unsigned char)*q)) q++;
      while (q < eol && *q != '\r' && k + 1 < sizeof(name)) name[k++] = *q++;
      while (k > 0 && isspace((unsigned char)name[k - 1])) k--;
      name[k] = 0;
      if (!strcmp(name, "default")) name[0] = 0;
      PetscCall(group_index(g, name, &cur));
    }
    p = eol + (eol < end);
  }
  PetscCheck(s->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no faces in this OBJ file (%d vertices)", path, (int)s->np);
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceReadOBJ(const char *path, LmSurface *out)
{
  char          *buf;
  size_t         len;
  LmSurface      s;
  Groups         g = {NULL, 0, 0};
  PetscErrorCode ierr;
  LmInt         *gt = NULL, *poly = NULL;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(LmIoReadFile(path, &buf, &len));
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(PetscStrncpy(s->name, path, sizeof(s->name)));
  if (!len) {
    ierr = PETSC_ERR_FILE_UNEXPECTED;
    (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: empty file", path);
  } else ierr = obj_parse(path, buf, len, s, &g, &poly);
  PetscCall(PetscFree(buf));
  PetscCall(PetscFree(poly));
  if (!ierr) ierr = PetscMalloc1(g.n, &gt);
  if (!ierr) ierr = LmIoGroupTags(g.n, (const char(*)[LM_TAG_NAME_LEN])g.name, gt, &s->tags);
  if (!ierr)
    for (LmInt t = 0; t < s->ntri; t++) s->tag[t] = gt[s->tag[t]];
  PetscCall(PetscFree(gt));
  PetscCall(PetscFree(g.name));
  if (ierr) {
    PetscCall(LmSurfaceDestroy(&s));
    PetscCall(ierr);
  }
  *out = s;
  PetscFunctionReturn(0);
}

static PetscErrorCode obj_body(FILE *fp, const char *path, void *ctx)
{
  LmSurface s = (LmSurface)ctx;
  LmInt     ntags = 0, first = s->ntri ? s->tag[0] : 0, cur = -1;

  PetscFunctionBegin;
  for (LmInt t = 0; t < s->ntri; t++) ntags += s->tag[t] != first;
  fprintf(fp, "# written by lumen: %d vertices, %d triangles; groups are tags\n", (int)s->np, (int)s->ntri);
  for (LmInt i = 0; i < s->np; i++) fprintf(fp, "v %.17g %.17g %.17g\n", s->xyz[3 * (size_t)i], s->xyz[3 * (size_t)i + 1], s->xyz[3 * (size_t)i + 2]);
  for (LmInt t = 0; t < s->ntri; t++) {
    if (s->tag[t] != cur) { /* a new group whenever the tag changes (names map back to the tag) */
      char nm[LM_TAG_NAME_LEN];
      cur = s->tag[t];
      LmIoTagName(&s->tags, cur, nm, sizeof(nm));
      if (LmIoStandardTagFromName(nm) >= 0 && LmIoStandardTagFromName(nm) != cur) LmIoTagName(NULL, cur, nm, sizeof(nm));
      if (!ntags && cur >= LM_IO_TAG_CUSTOM0) LmIoTagName(NULL, cur, nm, sizeof(nm)); /* a lone custom name would read as untagged */
      fprintf(fp, "g %s\n", nm);
    }
    fprintf(fp, "f %d %d %d\n", (int)s->tri[3 * (size_t)t] + 1, (int)s->tri[3 * (size_t)t + 1] + 1, (int)s->tri[3 * (size_t)t + 2] + 1);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceWriteOBJ(LmSurface s, const char *path)
{
  PetscFunctionBegin;
  PetscCall(LmSurfaceCheck(s));
  PetscCall(LmIoWriteAtomic(path, "w", obj_body, s));
  PetscFunctionReturn(0);
}
