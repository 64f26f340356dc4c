/* medit .mesh (ASCII) and .sol reader and writer.  Format: P. J. Frey, "MEDIT: an interactive mesh
 * visualization software", INRIA RT-0253 (2001), and the libMeshb/GMF keyword list as used by mmg:
 * keywords (MeshVersionFormatted, Dimension, Vertices, Triangles, Quadrilaterals, Tetrahedra, Prisms,
 * ..., End) each followed by a count and that many records; indices 1-based; each element ends with
 * its reference, which lumen uses as the tag (faces) or region (cells).  .sol: SolAtVertices, count,
 * number of fields and their types (1 scalar, 2 vector, 3 symmetric tensor), then the values; a
 * symmetric tensor is written in medit order m11 m12 m22 m13 m23 m33 (mmg reads it so). */
#include "iopriv.h"
#include <math.h>
#include <stdlib.h>

/* keywords lumen reads (kind >= 0: cells) or skips (kind -1: words per record) */
typedef struct {
  const char *kw;
  int         kind; /* 0 vertices, 1 triangles, 2 quads, 3 tets, 4 prisms, -1 skipped */
  int         words;
} MeditKw;

static const MeditKw kws[] = {
  {"Vertices", 0, 4},           {"Triangles", 1, 4},          {"Quadrilaterals", 2, 5},         {"Tetrahedra", 3, 5},
  {"Prisms", 4, 7},             {"Edges", -1, 3},             {"Hexahedra", -1, 9},             {"Corners", -1, 1},
  {"Ridges", -1, 1},            {"RequiredVertices", -1, 1},  {"RequiredEdges", -1, 1},         {"RequiredTriangles", -1, 1},
  {"RequiredQuadrilaterals", -1, 1}, {"RequiredTetrahedra", -1, 1}, {"Normals", -1, 3},         {"NormalAtVertices", -1, 2},
  {"Tangents", -1, 3},          {"TangentAtVertices", -1, 2}, {"TangentAtEdges", -1, 3},        {"NormalAtTriangleVertices", -1, 3},
  {"NormalAtQuadrilateralVertices", -1, 3}, {"ParallelVertices", -1, 1}, {"ParallelTriangles", -1, 1}, {NULL, 0, 0}};

static const int kind_nv[5] = {3, 3, 4, 4, 6};
static const char *kind_name[5] = {"vertex", "triangle", "quadrilateral", "tetrahedron", "prism"};

typedef struct {
  LmInt   n[5];
  double *xyz;
  LmInt  *cell[5], *ref[5];
} MeditData;

static PetscErrorCode medit_free(MeditData *d)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(d->xyz));
  for (int k = 0; k < 5; k++) {
    PetscCall(PetscFree(d->cell[k]));
    PetscCall(PetscFree(d->ref[k]));
  }
  PetscFunctionReturn(0);
}

/* skip '#' comments and blanks; next word */
static int next_word(LmTok *t, char *w, size_t n)
{
  for (;;) {
    if (!lm_tok_skip(t)) return 0;
    if (*t->p != '#') break;
    while (t->p < t->end && *t->p != '\n') t->p++;
  }
  return lm_tok_word(t, w, n);
}

static PetscErrorCode medit_parse(const char *path, const char *buf, size_t len, MeditData *d)
{
  LmTok t;
  char  w[64];
  int   have_dim = 0, have_ver = 0, ended = 0, seen[5] = {0};

  PetscFunctionBegin;
  lm_tok_init(&t, buf, len, path);
  while (!ended && next_word(&t, w, sizeof(w))) {
    const MeditKw *k;
    long           n, x;
    if (!strcmp(w, "MeshVersionFormatted")) {
      PetscCall(lm_tok_long(&t, "mesh version", 1, 4, &x));
      have_ver = 1;
      continue;
    }
    PetscCheck(have_ver, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: not a medit .mesh file (it must start with MeshVersionFormatted, found \"%.20s\")", path, w);
    if (!strcmp(w, "Dimension")) {
      PetscCall(lm_tok_long(&t, "dimension", 2, 3, &x));
      PetscCheck(x == 3, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: line %ld: dimension %ld: lumen reads 3-D meshes only", path, t.line, x);
      have_dim = 1;
      continue;
    }
    if (!strcmp(w, "End")) {
      ended = 1;
      break;
    }
    for (k = kws; k->kw; k++)
      if (!strcmp(k->kw, w)) break;
    PetscCheck(k->kw, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: unknown or unsupported medit keyword \"%.40s\"", path, t.line, w);
    PetscCheck(have_dim, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s before Dimension", path, t.line, w);
    PetscCall(lm_tok_long(&t, "count", LONG_MIN, LONG_MAX, &n));
    PetscCheck(n >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: negative count %ld for %s", path, t.line, n, w);
    PetscCheck((size_t)n <= (size_t)(t.end - t.p) / (2 * (size_t)k->words), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s declares %ld records but the file has only %zu bytes left (corrupt or truncated)", path, t.line, w, n, (size_t)(t.end - t.p));
    PetscCheck(n < LM_INT_MAX / 6, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: too many %s (%ld)", path, t.line, w, n);
    if (k->kind < 0) {
      for (long i = 0; i < n * k->words; i++) {
        double v;
        PetscCall(lm_tok_double(&t, w, &v));
      }
      continue;
    }
    PetscCheck(!seen[k->kind], PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: second %s section", path, t.line, w);
    seen[k->kind] = 1;
    d->n[k->kind] = (LmInt)n;
    if (k->kind == 0) {
      PetscCall(PetscMalloc1(3 * (size_t)n + 3, &d->xyz));
      for (long i = 0; i < n; i++) {
        for (int c = 0; c < 3; c++) PetscCall(lm_tok_double(&t, "vertex coordinate", &d->xyz[3 * i + c]));
        PetscCall(lm_tok_long(&t, "vertex reference", INT32_MIN, INT32_MAX, &x));
      }
    } else {
      int nv = kind_nv[k->kind];
      PetscCall(PetscMalloc1((size_t)nv * n + 1, &d->cell[k->kind]));
      PetscCall(PetscMalloc1((size_t)n + 1, &d->ref[k->kind]));
      for (long i = 0; i < n; i++) {
        for (int c = 0; c < nv; c++) {
          PetscCall(lm_tok_long(&t, "vertex index", LONG_MIN, LONG_MAX, &x));
          PetscCheck(x >= 1 && x <= INT32_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s %ld refers to vertex %ld, out of range", path, t.line, kind_name[k->kind], i + 1, x);
          d->cell[k->kind][(size_t)nv * i + c] = (LmInt)(x - 1);
        }
        PetscCall(lm_tok_long(&t, "reference", INT32_MIN, INT32_MAX, &x));
        d->ref[k->kind][i] = (LmInt)(x < 0 ? -x : x);
      }
    }
  }
  PetscCheck(have_ver, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: empty medit file", path);
  PetscCheck(ended, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no End keyword (truncated?)", path);
  PetscCheck(seen[0], PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no Vertices section", path);
  for (int k = 1; k < 5; k++)
    for (size_t i = 0; i < (size_t)kind_nv[k] * d->n[k]; i++)
      PetscCheck(d->cell[k][i] < d->n[0], PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s %zu refers to vertex %d, out of range [1,%d]", path, kind_name[k], i / kind_nv[k] + 1, (int)d->cell[k][i] + 1, (int)d->n[0]);
  PetscFunctionReturn(0);
}

static PetscErrorCode medit_load(const char *path, MeditData *d)
{
  char          *buf;
  size_t         len;
  PetscErrorCode ierr;
  size_t         n = strlen(path);

  PetscFunctionBegin;
  PetscCall(PetscMemzero(d, sizeof(*d)));
  PetscCheck(!(n > 6 && !strcasecmp(path + n - 6, ".meshb")), PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: binary medit (.meshb) is not supported; use ASCII .mesh", path);
  PetscCall(LmIoReadFile(path, &buf, &len));
  if (!len) {
    PetscCall(PetscFree(buf));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: empty file", path);
  }
  ierr = medit_parse(path, buf, len, d);
  PetscCall(PetscFree(buf));
  if (ierr) {
    PetscCall(medit_free(d));
    PetscCall(ierr);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode standard_face_names(LmTagTable *t, const LmInt *tag, LmInt n)
{
  PetscFunctionBegin;
  for (LmInt i = 0; i < n; i++)
    if (tag[i] > 0 && !LmTagTableName(t, tag[i])) {
      char nm[LM_TAG_NAME_LEN];
      LmIoTagName(NULL, tag[i], nm, sizeof(nm));
      PetscCall(LmTagTableSet(t, tag[i], nm));
    }
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceReadMedit(const char *path, LmSurface *out)
{
  MeditData      d;
  LmSurface      s;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(medit_load(path, &d));
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(PetscStrncpy(s->name, path, sizeof(s->name)));
  if (!d.n[1] && !d.n[2]) {
    ierr = PETSC_ERR_FILE_UNEXPECTED;
    (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: no triangles or quadrilaterals in this medit file", path);
  }
  if (!ierr) ierr = LmSurfaceSetSize(s, d.n[0], d.n[1] + 2 * d.n[2]);
  if (!ierr) {
    if (d.n[0]) PetscCall(PetscArraycpy(s->xyz, d.xyz, 3 * (size_t)d.n[0]));
    if (d.n[1]) PetscCall(PetscArraycpy(s->tri, d.cell[1], 3 * (size_t)d.n[1]));
    if (d.n[1]) PetscCall(PetscArraycpy(s->tag, d.ref[1], (size_t)d.n[1]));
    for (LmInt i = 0; i < d.n[2]; i++) { /* quadrilaterals: two triangles each */
      const LmInt *q = &d.cell[2][4 * (size_t)i];
      LmInt       *t = &s->tri[3 * ((size_t)d.n[1] + 2 * (size_t)i)];
      t[0] = q[0], t[1] = q[1], t[2] = q[2], t[3] = q[0], t[4] = q[2], t[5] = q[3];
      s->tag[d.n[1] + 2 * i] = s->tag[d.n[1] + 2 * i + 1] = d.ref[2][i];
    }
    ierr = standard_face_names(&s->tags, s->tag, s->ntri);
    if (!ierr && (d.n[3] || d.n[4])) ierr = LmSurfaceRemoveUnusedPoints(s, NULL);
  }
  PetscCall(medit_free(&d));
  if (ierr) {
    PetscCall(LmSurfaceDestroy(&s));
    PetscCall(ierr);
  }
  *out = s;
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeReadMedit(const char *path, LmVolume *out)
{
  MeditData      d;
  LmVolume       v;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(medit_load(path, &d));
  PetscCall(LmVolumeCreate(&v));
  PetscCall(PetscStrncpy(v->name, path, sizeof(v->name)));
  if (!d.n[3] && !d.n[4]) {
    ierr = LM_IO_ERR_NOT_VOLUME;
    (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: no tetrahedra or prisms in this medit file (a surface mesh? %d triangles)", path, (int)d.n[1]);
  }
  if (!ierr) ierr = LmVolumeReserve(v, d.n[0], d.n[3], d.n[4], d.n[1], d.n[2]);
  if (!ierr) {
    v->np = d.n[0], v->nbtri = d.n[1], v->nbquad = d.n[2], v->ntet = d.n[3], v->nprism = d.n[4];
    if (d.n[0]) PetscCall(PetscArraycpy(v->xyz, d.xyz, 3 * (size_t)d.n[0]));
    if (d.n[1]) PetscCall(PetscArraycpy(v->btri, d.cell[1], 3 * (size_t)d.n[1]));
    if (d.n[1]) PetscCall(PetscArraycpy(v->btri_tag, d.ref[1], (size_t)d.n[1]));
    if (d.n[2]) PetscCall(PetscArraycpy(v->bquad, d.cell[2], 4 * (size_t)d.n[2]));
    if (d.n[2]) PetscCall(PetscArraycpy(v->bquad_tag, d.ref[2], (size_t)d.n[2]));
    if (d.n[3]) PetscCall(PetscArraycpy(v->tet, d.cell[3], 4 * (size_t)d.n[3]));
    if (d.n[3]) PetscCall(PetscArraycpy(v->tet_region, d.ref[3], (size_t)d.n[3]));
    if (d.n[4]) PetscCall(PetscArraycpy(v->prism, d.cell[4], 6 * (size_t)d.n[4]));
    if (d.n[4]) PetscCall(PetscArraycpy(v->prism_region, d.ref[4], (size_t)d.n[4]));
    ierr = standard_face_names(&v->face_tags, v->btri_tag, v->nbtri);
    if (!ierr) ierr = standard_face_names(&v->face_tags, v->bquad_tag, v->nbquad);
    for (int k = 3; k <= 4 && !ierr; k++)
      for (LmInt i = 0; i < d.n[k] && !ierr; i++) {
        LmInt       r  = d.ref[k][i];
        const char *nm = r == LM_REGION_FLUID_CORE ? "fluid" : r == LM_REGION_FLUID_LAYER ? "fluid_layer" : r == LM_REGION_WALL_SOLID ? "wall_solid" : NULL;
        if (nm && !LmTagTableName(&v->region_tags, r)) ierr = LmTagTableSet(&v->region_tags, r, nm);
      }
  }
  PetscCall(medit_free(&d));
  if (ierr) {
    PetscCall(LmVolumeDestroy(&v));
    PetscCall(ierr);
  }
  *out = v;
  PetscFunctionReturn(0);
}

/* ---- writer ------------------------------------------------------------------------------- */
typedef struct {
  LmInt         np;
  const double *xyz;
  LmInt         n[5];
  const LmInt  *cell[5], *ref[5];
} MeditOut;

static const char *kind_kw[5] = {"Vertices", "Triangles", "Quadrilaterals", "Tetrahedra", "Prisms"};

static PetscErrorCode medit_body(FILE *fp, const char *path, void *ctx)
{
  const MeditOut *o = (const MeditOut *)ctx;

  PetscFunctionBegin;
  fprintf(fp, "MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n%d\n", (int)o->np);
  for (LmInt i = 0; i < o->np; i++) fprintf(fp, "%.17g %.17g %.17g 0\n", o->xyz[3 * (size_t)i], o->xyz[3 * (size_t)i + 1], o->xyz[3 * (size_t)i + 2]);
  for (int k = 1; k < 5; k++) {
    int nv = kind_nv[k];
    if (!o->n[k]) continue;
    fprintf(fp, "\n%s\n%d\n", kind_kw[k], (int)o->n[k]);
    for (LmInt i = 0; i < o->n[k]; i++) {
      for (int c = 0; c < nv; c++) fprintf(fp, "%d ", (int)o->cell[k][(size_t)nv * i + c] + 1);
      fprintf(fp, "%d\n", (int)o->ref[k][i]);
    }
    PetscCall(LmIoCheckWrite(fp, path));
  }
  fprintf(fp, "\nEnd\n");
  PetscFunctionReturn(0);
}

static PetscErrorCode medit_check_ext(const char *path)
{
  size_t n = strlen(path);

  PetscFunctionBegin;
  PetscCheck(!(n > 6 && !strcasecmp(path + n - 6, ".meshb")), PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: binary medit (.meshb) output is not supported; use ASCII .mesh", path);
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceWriteMedit(LmSurface s, const char *path)
{
  MeditOut o;

  PetscFunctionBegin;
  PetscCall(medit_check_ext(path));
  PetscCall(LmSurfaceCheck(s));
  PetscCall(PetscMemzero(&o, sizeof(o)));
  o.np = s->np, o.xyz = s->xyz, o.n[1] = s->ntri, o.cell[1] = s->tri, o.ref[1] = s->tag;
  PetscCall(LmIoWriteAtomic(path, "w", medit_body, &o));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeWriteMedit(LmVolume v, const char *path)
{
  MeditOut o;

  PetscFunctionBegin;
  PetscCall(medit_check_ext(path));
  PetscCall(LmVolumeCheck(v));
  PetscCall(PetscMemzero(&o, sizeof(o)));
  o.np = v->np, o.xyz = v->xyz;
  o.n[1] = v->nbtri, o.cell[1] = v->btri, o.ref[1] = v->btri_tag;
  o.n[2] = v->nbquad, o.cell[2] = v->bquad, o.ref[2] = v->bquad_tag;
  o.n[3] = v->ntet, o.cell[3] = v->tet, o.ref[3] = v->tet_region;
  o.n[4] = v->nprism, o.cell[4] = v->prism, o.ref[4] = v->prism_region;
  PetscCall(LmIoWriteAtomic(path, "w", medit_body, &o));
  PetscFunctionReturn(0);
}

/* ---- .sol --------------------------------------------------------------------------------- */
typedef struct {
  LmInt         np;
  int           ncomp;
  const double *data;
} SolOut;

static PetscErrorCode sol_body(FILE *fp, const char *path, void *ctx)
{
  const SolOut *o = (const SolOut *)ctx;
  /* memory xx xy xz yy yz zz -> file (medit) xx xy yy xz yz zz */
  static const int perm6[6] = {0, 1, 3, 2, 4, 5};

  PetscFunctionBegin;
  fprintf(fp, "MeshVersionFormatted 2\n\nDimension 3\n\nSolAtVertices\n%d\n1 %d\n", (int)o->np, o->ncomp == 1 ? 1 : o->ncomp == 3 ? 2 : 3);
  for (LmInt i = 0; i < o->np; i++) {
    const double *x = &o->data[(size_t)o->ncomp * i];
    for (int c = 0; c < o->ncomp; c++) fprintf(fp, c ? " %.17g" : "%.17g", x[o->ncomp == 6 ? perm6[c] : c]);
    fprintf(fp, "\n");
  }
  fprintf(fp, "\nEnd\n");
  PetscFunctionReturn(0);
}

PetscErrorCode LmSolWrite(const char *path, LmInt np, int ncomp, const double *data)
{
  SolOut o = {np, ncomp, data};

  PetscFunctionBegin;
  PetscCheck(ncomp == 1 || ncomp == 3 || ncomp == 6, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: a .sol holds 1 (scalar), 3 (vector) or 6 (symmetric tensor) values per vertex, not %d", path, ncomp);
  PetscCheck(np >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: negative vertex count", path);
  for (size_t i = 0; i < (size_t)np * ncomp; i++) PetscCheck(isfinite(data[i]), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: value %zu of vertex %zu is not finite", path, i % ncomp, i / ncomp);
  PetscCall(LmIoWriteAtomic(path, "w", sol_body, &o));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSolRead(const char *path, LmInt *np, int *ncomp, double **data)
{
  char          *buf;
  size_t         len;
  LmTok          t;
  char           w[64];
  long           n = -1, nf, ty, x;
  int            nc = 0, have_ver = 0, ended = 0;
  double        *v = NULL;
  static const int perm6[6] = {0, 1, 3, 2, 4, 5};
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  *np    = 0;
  *ncomp = 0;
  *data  = NULL;
  PetscCall(LmIoReadFile(path, &buf, &len));
  lm_tok_init(&t, buf, len, path);
#define SOLTRY(call) \
  do { \
    ierr = (call); \
    if (ierr) goto done; \
  } while (0)
#define SOLFAIL(...) \
  do { \
    ierr = PETSC_ERR_FILE_UNEXPECTED; \
    (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, __VA_ARGS__); \
    goto done; \
  } while (0)
  if (!len) SOLFAIL("%s: empty file", path);
  while (next_word(&t, w, sizeof(w))) {
    if (!strcmp(w, "MeshVersionFormatted")) {
      SOLTRY(lm_tok_long(&t, "version", 1, 4, &x));
      have_ver = 1;
    } else if (!have_ver) SOLFAIL("%s: not a medit .sol file (it must start with MeshVersionFormatted, found \"%.20s\")", path, w);
    else if (!strcmp(w, "Dimension")) {
      SOLTRY(lm_tok_long(&t, "dimension", 2, 3, &x));
      if (x != 3) SOLFAIL("%s: dimension %ld: lumen reads 3-D solutions only", path, x);
    } else if (!strcmp(w, "SolAtVertices")) {
      if (v) SOLFAIL("%s: line %ld: second SolAtVertices", path, t.line);
      SOLTRY(lm_tok_long(&t, "number of vertices", 0, LM_INT_MAX, &n));
      SOLTRY(lm_tok_long(&t, "number of fields", 1, 1000, &nf));
      if (nf != 1) SOLFAIL("%s: line %ld: %ld fields per vertex; lumen reads files with one field", path, t.line, nf);
      SOLTRY(lm_tok_long(&t, "field type", 1, 3, &ty));
      nc = ty == 1 ? 1 : ty == 2 ? 3 : 6;
      if ((size_t)n > (size_t)(t.end - t.p) / (2 * (size_t)nc)) SOLFAIL("%s: line %ld: SolAtVertices declares %ld vertices but the file has only %zu bytes left (corrupt or truncated)", path, t.line, n, (size_t)(t.end - t.p));
      SOLTRY(PetscMalloc1((size_t)n * nc + 1, &v));
      for (long i = 0; i < n; i++) {
        double y[6];
        for (int c = 0; c < nc; c++) SOLTRY(lm_tok_double(&t, "solution value", &y[c]));
        for (int c = 0; c < nc; c++) v[(size_t)nc * i + (nc == 6 ? perm6[c] : c)] = y[c];
      }
    } else if (!strcmp(w, "End")) {
      ended = 1;
      break;
    } else SOLFAIL("%s: line %ld: unsupported keyword \"%.40s\" in a .sol file", path, t.line, w);
  }
  if (!v) SOLFAIL("%s: no SolAtVertices section", path);
  if (!ended) SOLFAIL("%s: no End keyword (truncated?)", path);
done:
#undef SOLTRY
#undef SOLFAIL
  PetscCall(PetscFree(buf));
  if (ierr) {
    PetscCall(PetscFree(v));
    PetscCall(ierr);
  }
  *np    = (LmInt)n;
  *ncomp = nc;
  *data  = v;
  PetscFunctionReturn(0);
}
