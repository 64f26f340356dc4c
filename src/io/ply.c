/* Stanford PLY reader and writer.  Format: G. Turk, "The PLY Polygon File Format" (1994): a text
 * header ("ply", "format ascii|binary_little_endian|binary_big_endian 1.0", "element NAME COUNT",
 * "property TYPE NAME", "property list COUNT_TYPE ITEM_TYPE NAME", "comment ...", "end_header")
 * followed by the elements' records.  lumen reads vertex x, y, z (any numeric type) and face
 * vertex_indices (or vertex_index) lists, triangulating polygons as fans, plus an optional integer
 * face property "tag"; other elements and properties are skipped.  Tag names travel in comments
 * "comment lumen tag ID NAME".  lumen writes ASCII (binary_little_endian with -ply_binary), double
 * coordinates, "list uchar int vertex_indices" and, when any face is tagged, "int tag". */
#include "iopriv.h"
#include <ctype.h>
#include <math.h>
#include <stdlib.h>

typedef enum { T_NONE, T_I8, T_U8, T_I16, T_U16, T_I32, T_U32, T_F32, T_F64 } PlyType;

static PlyType type_of(const char *s)
{
  if (!strcmp(s, "char") || !strcmp(s, "int8")) return T_I8;
  if (!strcmp(s, "uchar") || !strcmp(s, "uint8")) return T_U8;
  if (!strcmp(s, "short") || !strcmp(s, "int16")) return T_I16;
  if (!strcmp(s, "ushort") || !strcmp(s, "uint16")) return T_U16;
  if (!strcmp(s, "int") || !strcmp(s, "int32")) return T_I32;
  if (!strcmp(s, "uint") || !strcmp(s, "uint32")) return T_U32;
  if (!strcmp(s, "float") || !strcmp(s, "float32")) return T_F32;
  if (!strcmp(s, "double") || !strcmp(s, "float64")) return T_F64;
  return T_NONE;
}
static const int type_size[] = {0, 1, 1, 2, 2, 4, 4, 4, 8};

typedef struct {
  char    name[64];
  PlyType type, count_type; /* count_type != T_NONE: a list */
} PlyProp;

typedef struct {
  char     name[64];
  size_t   n;
  PlyProp *prop;
  int      nprop, cap;
} PlyElem;

typedef struct {
  const char *path;
  int         format; /* 0 ascii, 1 little, 2 big */
  PlyElem    *el;
  int         nel, elcap;
  LmTok       t;     /* ASCII data */
  const char *p, *end; /* binary data */
} Ply;

static PetscErrorCode ply_free(Ply *y)
{
  PetscFunctionBegin;
  for (int i = 0; i < y->nel; i++) PetscCall(PetscFree(y->el[i].prop));
  PetscCall(PetscFree(y->el));
  PetscFunctionReturn(0);
}

/* one value as double (integers are exact up to 2^53) */
static PetscErrorCode rd_val(Ply *y, PlyType ty, const char *what, double *v)
{
  PetscFunctionBegin;
  if (y->format == 0) {
    char  w[64], *e;
    PetscCheck(lm_tok_word(&y->t, w, sizeof(w)), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the file ends where %s was expected (truncated?)", y->path, what);
    *v = strtod(w, &e);
    PetscCheck(e != w && !*e, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s expected, found \"%s\"", y->path, y->t.line, what, w);
    PetscCheck(ty == T_F32 || ty == T_F64 || *v == floor(*v), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: integer %s expected, found \"%s\"", y->path, y->t.line, what, w);
  } else {
    int big = y->format == 2, sz = type_size[ty];
    PetscCheck((size_t)(y->end - y->p) >= (size_t)sz, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the file ends where %s was expected (truncated?)", y->path, what);
    switch (ty) {
    case T_I8: *v = (signed char)y->p[0]; break;
    case T_U8: *v = (unsigned char)y->p[0]; break;
    case T_I16:
    case T_U16: {
      unsigned char b0 = (unsigned char)y->p[0], b1 = (unsigned char)y->p[1];
      unsigned      u  = big ? (b0 << 8 | b1) : (b1 << 8 | b0);
      *v               = ty == T_I16 ? (double)(int16_t)u : (double)u;
    } break;
    case T_I32: *v = (int32_t)lm_ld_u32(y->p, big); break;
    case T_U32: *v = lm_ld_u32(y->p, big); break;
    case T_F32: *v = lm_ld_f32(y->p, big); break;
    case T_F64: *v = lm_ld_f64(y->p, big); break;
    default: SETERRQ(PETSC_COMM_SELF, PETSC_ERR_PLIB, "bad type");
    }
    y->p += sz;
  }
  PetscFunctionReturn(0);
}

static size_t left(Ply *y) { return y->format == 0 ? (size_t)(y->t.end - y->t.p) : (size_t)(y->end - y->p); }

static PetscErrorCode parse_header(Ply *y, const char *buf, size_t len, LmTagTable *names, size_t *data_off)
{
  const char *p = buf, *end = buf + len;
  long        line = 0;
  int         ended = 0;

  PetscFunctionBegin;
  PetscCheck(len >= 4 && !strncmp(buf, "ply", 3) && (buf[3] == '\n' || buf[3] == '\r'), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: not a PLY file (it must start with the line \"ply\")", y->path);
  y->format = -1;
  while (p < end && !ended) {
    const char *eol = memchr(p, '\n', (size_t)(end - p));
    char        l[512], w[5][64];
    size_t      n;
    int         nw;
    PetscCheck(eol, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the PLY header has no end_header (truncated?)", y->path);
    line++;
    n = (size_t)(eol - p);
    if (n >= sizeof(l)) n = sizeof(l) - 1;
    memcpy(l, p, n);
    l[n] = 0;
    for (size_t i = 0; i < n; i++) PetscCheck(l[i] != 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: binary data in the PLY header", y->path, line);
    p  = eol + 1;
    nw = sscanf(l, "%63s %63s %63s %63s %63s", w[0], w[1], w[2], w[3], w[4]);
    if (nw <= 0) continue;
    if (line == 1) continue; /* "ply" */
    if (!strcmp(w[0], "format")) {
      PetscCheck(nw >= 3, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: format line needs a type and a version", y->path, line);
      if (!strcmp(w[1], "ascii")) y->format = 0;
      else if (!strcmp(w[1], "binary_little_endian")) y->format = 1;
      else if (!strcmp(w[1], "binary_big_endian")) y->format = 2;
      else SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: unknown PLY format \"%s\"", y->path, line, w[1]);
      PetscCheck(!strcmp(w[2], "1.0"), PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: header line %ld: PLY version %s not supported (1.0)", y->path, line, w[2]);
    } else if (!strcmp(w[0], "comment")) {
      long id;
      char nm[LM_TAG_NAME_LEN];
      if (sscanf(l, "comment lumen tag %ld %63s", &id, nm) == 2 && id > 0 && id < LM_INT_MAX) PetscCall(LmTagTableSet(names, (LmInt)id, nm));
    } else if (!strcmp(w[0], "obj_info")) {
    } else if (!strcmp(w[0], "element")) {
      char *e;
      long long cnt;
      PetscCheck(nw == 3, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: \"element NAME COUNT\" expected", y->path, line);
      cnt = strtoll(w[2], &e, 10);
      PetscCheck(!*e, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: element count \"%s\" is not an integer", y->path, line, w[2]);
      PetscCheck(cnt >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: negative element count %lld", y->path, line, cnt);
      if (y->nel == y->elcap) {
        PlyElem *ne;
        y->elcap = y->elcap ? 2 * y->elcap : 4;
        PetscCall(PetscCalloc1(y->elcap, &ne));
        if (y->nel) PetscCall(PetscArraycpy(ne, y->el, y->nel));
        PetscCall(PetscFree(y->el));
        y->el = ne;
      }
      snprintf(y->el[y->nel].name, 64, "%s", w[1]);
      y->el[y->nel].n = (size_t)cnt;
      y->nel++;
    } else if (!strcmp(w[0], "property")) {
      PlyElem *el;
      PlyProp  pr;
      PetscCheck(y->nel > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: property before any element", y->path, line);
      el = &y->el[y->nel - 1];
      PetscCall(PetscMemzero(&pr, sizeof(pr)));
      if (nw >= 2 && !strcmp(w[1], "list")) {
        PetscCheck(nw == 5, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: \"property list COUNT_TYPE ITEM_TYPE NAME\" expected", y->path, line);
        pr.count_type = type_of(w[2]);
        pr.type       = type_of(w[3]);
        snprintf(pr.name, 64, "%s", w[4]);
        PetscCheck(pr.count_type != T_NONE && pr.count_type != T_F32 && pr.count_type != T_F64, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: bad list count type \"%s\"", y->path, line, w[2]);
        PetscCheck(pr.type != T_NONE, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: unknown property type \"%s\"", y->path, line, w[3]);
      } else {
        PetscCheck(nw == 3, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: \"property TYPE NAME\" expected", y->path, line);
        pr.type = type_of(w[1]);
        PetscCheck(pr.type != T_NONE, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: unknown property type \"%s\"", y->path, line, w[1]);
        snprintf(pr.name, 64, "%s", w[2]);
      }
      if (el->nprop == el->cap) {
        PlyProp *np;
        el->cap = el->cap ? 2 * el->cap : 8;
        PetscCall(PetscMalloc1(el->cap, &np));
        if (el->nprop) PetscCall(PetscArraycpy(np, el->prop, el->nprop));
        PetscCall(PetscFree(el->prop));
        el->prop = np;
      }
      el->prop[el->nprop++] = pr;
    } else if (!strcmp(w[0], "end_header")) ended = 1;
    else SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: header line %ld: unknown PLY header keyword \"%s\"", y->path, line, w[0]);
  }
  PetscCheck(ended, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the PLY header has no end_header (truncated?)", y->path);
  PetscCheck(y->format >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the PLY header has no format line", y->path);
  *data_off = (size_t)(p - buf);
  PetscFunctionReturn(0);
}

static PetscErrorCode read_data(Ply *y, LmSurface s, LmInt **polyp)
{
  LmInt *poly = NULL;
  size_t pcap = 0;
  int    have_v = 0, have_f = 0;

  PetscFunctionBegin;
  for (int e = 0; e < y->nel; e++) {
    PlyElem *el = &y->el[e];
    int      isv = !strcmp(el->name, "vertex"), isf = !strcmp(el->name, "face");
    int      ix = -1, iy = -1, iz = -1, il = -1, it = -1;
    size_t   minb = 0;
    for (int k = 0; k < el->nprop; k++) {
      const PlyProp *pr = &el->prop[k];
      minb += y->format ? (size_t)type_size[pr->count_type ? pr->count_type : pr->type] : 2;
      if (isv && !pr->count_type) {
        if (!strcmp(pr->name, "x")) ix = k;
        if (!strcmp(pr->name, "y")) iy = k;
        if (!strcmp(pr->name, "z")) iz = k;
      }
      if (isf && pr->count_type && (!strcmp(pr->name, "vertex_indices") || !strcmp(pr->name, "vertex_index"))) il = k;
      if (isf && !pr->count_type && !strcmp(pr->name, "tag")) it = k;
    }
    PetscCheck(!minb || el->n <= left(y) / minb, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: element %s declares %zu records but only %zu bytes of data remain (corrupt or truncated)", y->path, el->name, el->n, left(y));
    if (isv) {
      PetscCheck(!have_v, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: two vertex elements", y->path);
      PetscCheck(ix >= 0 && iy >= 0 && iz >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the vertex element lacks an x, y or z property", y->path);
      PetscCheck(el->n < (size_t)LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: too many vertices", y->path);
      PetscCall(LmSurfaceSetSize(s, (LmInt)el->n, 0));
      have_v = 1;
    }
    if (isf) {
      PetscCheck(have_v, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the face element comes before the vertex element", y->path);
      PetscCheck(il >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the face element has no vertex_indices list", y->path);
      PetscCheck(el->n < (size_t)LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: too many faces", y->path);
      PetscCall(LmSurfaceReserve(s, s->np, (LmInt)el->n));
      have_f = 1;
    }
    for (size_t r = 0; r < el->n; r++) {
      double tag = 0;
      size_t nv  = 0;
      for (int k = 0; k < el->nprop; k++) {
        const PlyProp *pr = &el->prop[k];
        double         v;
        if (!pr->count_type) {
          PetscCall(rd_val(y, pr->type, pr->name, &v));
          if (isv && (k == ix || k == iy || k == iz)) {
            PetscCheck(isfinite(v), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: vertex %zu has a non-finite coordinate (NaN or Inf)", y->path, r);
            s->xyz[3 * r + (k == ix ? 0 : k == iy ? 1 : 2)] = v;
          }
          if (k == it) tag = v;
        } else {
          double c;
          PetscCall(rd_val(y, pr->count_type, "list count", &c));
          PetscCheck(c >= 0 && c <= (double)left(y), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s %zu: list of %.0f entries does not fit in the file", y->path, el->name, r, c);
          if (k == il) {
            PetscCheck(c >= 3, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: face %zu has %.0f vertices (at least 3 needed)", y->path, r, c);
            if ((size_t)c > pcap) {
              pcap = (size_t)c;
              PetscCall(PetscFree(poly));
              PetscCall(PetscMalloc1(pcap, &poly));
              *polyp = poly;
            }
            nv = (size_t)c;
          }
          for (size_t q = 0; q < (size_t)c; q++) {
            PetscCall(rd_val(y, pr->type, "list entry", &v));
            if (k == il) {
              PetscCheck(v >= 0 && v < s->np, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: face %zu refers to vertex %.0f, out of range [0,%d)", y->path, r, v, (int)s->np);
              poly[q] = (LmInt)v;
            }
          }
        }
      }
      if (isf) {
        PetscCheck(tag >= 0 && tag < LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: face %zu has tag %.0f, out of range", y->path, r, tag);
        for (size_t q = 1; q + 1 < nv; q++) PetscCall(LmSurfaceAddTriangle(s, poly[0], poly[q], poly[q + 1], (LmInt)tag, NULL));
      }
    }
  }
  PetscCheck(have_v && have_f, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no %s element in this PLY file", y->path, have_v ? "face" : "vertex");
  PetscCheck(s->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no faces in this PLY file", y->path);
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceReadPLY(const char *path, LmSurface *out)
{
  char          *buf;
  size_t         len, off = 0;
  Ply            y;
  LmSurface      s;
  LmInt         *poly = NULL;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(PetscMemzero(&y, sizeof(y)));
  y.path = path;
  PetscCall(LmIoReadFile(path, &buf, &len));
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(PetscStrncpy(s->name, path, sizeof(s->name)));
  if (!len) {
    ierr = PETSC_ERR_FILE_UNEXPECTED;
    (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: empty file", path);
  } else ierr = parse_header(&y, buf, len, &s->tags, &off);
  if (!ierr) {
    lm_tok_init(&y.t, buf + off, len - off, path);
    y.p   = buf + off;
    y.end = buf + len;
    ierr  = read_data(&y, s, &poly);
  }
  if (!ierr)
    for (LmInt t = 0; t < s->ntri && !ierr; t++)
      if (s->tag[t] > 0 && !LmTagTableName(&s->tags, s->tag[t])) {
        char nm[LM_TAG_NAME_LEN];
        LmIoTagName(NULL, s->tag[t], nm, sizeof(nm));
        ierr = LmTagTableSet(&s->tags, s->tag[t], nm);
      }
  PetscCall(PetscFree(poly));
  PetscCall(PetscFree(buf));
  PetscCall(ply_free(&y));
  if (ierr) {
    PetscCall(LmSurfaceDestroy(&s));
    PetscCall(ierr);
  }
  *out = s;
  PetscFunctionReturn(0);
}

typedef struct {
  LmSurface s;
  PetscBool ascii;
} PlyOut;

static PetscErrorCode ply_body(FILE *fp, const char *path, void *ctx)
{
  const PlyOut *o = (const PlyOut *)ctx;
  LmSurface     s = o->s;
  int           tagged = 0;

  PetscFunctionBegin;
  for (LmInt t = 0; t < s->ntri; t++) tagged |= s->tag[t] != 0;
  fprintf(fp, "ply\nformat %s 1.0\ncomment written by lumen\n", o->ascii ? "ascii" : "binary_little_endian");
  for (LmInt i = 0; i < s->tags.n; i++)
    if (!strpbrk(s->tags.name[i], " \t\r\n")) fprintf(fp, "comment lumen tag %d %s\n", (int)s->tags.id[i], s->tags.name[i]);
  fprintf(fp, "element vertex %d\nproperty double x\nproperty double y\nproperty double z\n", (int)s->np);
  fprintf(fp, "element face %d\nproperty list uchar int vertex_indices\n%send_header\n", (int)s->ntri, tagged ? "property int tag\n" : "");
  if (o->ascii) {
    for (LmInt i = 0; i < s->np; i++) fprintf(fp, "%.17g %.17g %.17g\n", s->xyz[3 * (size_t)i], s->xyz[3 * (size_t)i + 1], s->xyz[3 * (size_t)i + 2]);
    for (LmInt t = 0; t < s->ntri; t++) {
      fprintf(fp, "3 %d %d %d", (int)s->tri[3 * (size_t)t], (int)s->tri[3 * (size_t)t + 1], (int)s->tri[3 * (size_t)t + 2]);
      if (tagged) fprintf(fp, " %d", (int)s->tag[t]);
      fprintf(fp, "\n");
    }
  } else {
    for (LmInt i = 0; i < s->np; i++)
      for (int c = 0; c < 3; c++) {
        uint64_t u;
        char     b[8];
        memcpy(&u, &s->xyz[3 * (size_t)i + c], 8);
        if (lm_host_big_endian()) u = lm_bswap64(u);
        memcpy(b, &u, 8);
        fwrite(b, 1, 8, fp);
      }
    for (LmInt t = 0; t < s->ntri; t++) {
      char r[17];
      r[0] = 3;
      for (int c = 0; c < 3; c++) lm_st_u32(r + 1 + 4 * c, (uint32_t)s->tri[3 * (size_t)t + c], 0);
      lm_st_u32(r + 13, (uint32_t)s->tag[t], 0);
      fwrite(r, 1, tagged ? 17 : 13, fp);
    }
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceWritePLY(LmSurface s, const char *path, PetscBool ascii)
{
  PlyOut o = {s, ascii};

  PetscFunctionBegin;
  PetscCall(LmSurfaceCheck(s));
  PetscCall(LmIoWriteAtomic(path, ascii ? "w" : "wb", ply_body, &o));
  PetscFunctionReturn(0);
}
