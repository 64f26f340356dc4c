/* Gmsh MSH 4.1 reader and writer, ASCII and binary.  Format: the Gmsh reference manual, section
 * "MSH file format" (version 4.1): $MeshFormat, $PhysicalNames, $Entities, $Nodes, $Elements; in
 * binary files the numbers of $Entities/$Nodes/$Elements are raw int (4 bytes), size_t (8 bytes) and
 * double (8 bytes) values in the writer's byte order (detected from the int 1 after the header).
 *
 * lumen's layout: one surface entity per face tag (physical group of dimension 2 = the tag, named
 * wall/inlet/outlet_k...), one volume entity per region tag (physical group of dimension 3 = the
 * region, named from region_tags, "fluid" by default), each volume entity bounded by all surface
 * entities (tag 0 = untagged gets a free number and the physical name "untagged", read back as 0).
 * Nodes are classified on the first surface entity (boundary nodes) or volume entity
 * (interior nodes) using them.  Element tags number triangles, quads, tetrahedra, prisms in this
 * order from 1, so reading sorts elements back into lumen's order.  The reader takes any MSH 4.1
 * file (as written by Gmsh 4.x): tags = first physical tag of the element's entity (or the entity
 * tag when the file has no physical groups of that dimension); points and lines are skipped.
 * ASCII MSH 2.2 is read too (element tag = its physical tag, else its elementary tag). */
#include "iopriv.h"
#include <math.h>
#include <stdlib.h>

/* ---- reader ------------------------------------------------------------------------------- */
typedef struct {
  LmTok  t;       /* position (t.p) and line for messages */
  int    binary;  /* binary payloads in $Entities/$Nodes/$Elements */
  int    big;     /* file byte order is big-endian */
  size_t nodes_max; /* bytes left / minimal bytes per item, to reject absurd counts early */
} Msh;

typedef struct {
  int   dim, tag, phys; /* first physical tag, 0 when none */
} MshEntity;

typedef struct {
  /* entities */
  MshEntity *ent;
  size_t     nent, entcap;
  int        nphys_dim[4]; /* physical names per dimension */
  /* physical names */
  int       *pn_dim, *pn_tag;
  char     (*pn_name)[LM_TAG_NAME_LEN];
  size_t     npn;
  /* nodes */
  size_t    nn;
  uint64_t *ntag;
  double   *xyz;
  /* elements per kind: 0 tri, 1 quad, 2 tet, 3 prism */
  size_t    ne[4], ecap[4];
  uint64_t *etag[4];
  uint64_t *enode[4];
  int      *eent[4], *edim[4];
  int       have_format, have_nodes, have_elements;
  int       v2; /* MSH 2.2 (ASCII): eent holds the element's tag directly */
} MshData;

static const int kind_nv[4] = {3, 4, 4, 6};
static const char *kind_name[4] = {"triangle", "quadrangle", "tetrahedron", "prism"};

static PetscErrorCode msh_free(MshData *d)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(d->ent));
  PetscCall(PetscFree(d->pn_dim));
  PetscCall(PetscFree(d->pn_tag));
  PetscCall(PetscFree(d->pn_name));
  PetscCall(PetscFree(d->ntag));
  PetscCall(PetscFree(d->xyz));
  for (int k = 0; k < 4; k++) {
    PetscCall(PetscFree(d->etag[k]));
    PetscCall(PetscFree(d->enode[k]));
    PetscCall(PetscFree(d->eent[k]));
    PetscCall(PetscFree(d->edim[k]));
  }
  PetscFunctionReturn(0);
}

static size_t left(Msh *m) { return (size_t)(m->t.end - m->t.p); }

static PetscErrorCode need(Msh *m, size_t n, const char *sec)
{
  PetscFunctionBegin;
  PetscCheck(left(m) >= n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the file ends inside %s (truncated?)", m->t.path, sec);
  PetscFunctionReturn(0);
}

/* a count (size_t in binary) */
static PetscErrorCode rd_size(Msh *m, const char *sec, const char *what, size_t *v)
{
  PetscFunctionBegin;
  if (m->binary) {
    uint64_t u;
    PetscCall(need(m, 8, sec));
    u = lm_ld_u64(m->t.p, m->big);
    m->t.p += 8;
    PetscCheck(u < ((uint64_t)1 << 62), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s: absurd %s %llu", m->t.path, sec, what, (unsigned long long)u);
    *v = (size_t)u;
  } else {
    long x;
    PetscCall(lm_tok_long(&m->t, what, 0, LONG_MAX, &x));
    *v = (size_t)x;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode rd_int(Msh *m, const char *sec, const char *what, long lo, long hi, int *v)
{
  PetscFunctionBegin;
  if (m->binary) {
    int32_t x;
    PetscCall(need(m, 4, sec));
    x = (int32_t)lm_ld_u32(m->t.p, m->big);
    m->t.p += 4;
    PetscCheck(x >= lo && x <= hi, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s: %s %d out of range [%ld, %ld]", m->t.path, sec, what, (int)x, lo, hi);
    *v = x;
  } else {
    long x;
    PetscCall(lm_tok_long(&m->t, what, lo, hi, &x));
    *v = (int)x;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode rd_dbl(Msh *m, const char *sec, const char *what, int finite, double *v)
{
  PetscFunctionBegin;
  if (m->binary) {
    PetscCall(need(m, 8, sec));
    *v = lm_ld_f64(m->t.p, m->big);
    m->t.p += 8;
    PetscCheck(!finite || isfinite(*v), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s: %s is not finite (NaN or Inf)", m->t.path, sec, what);
  } else if (finite) PetscCall(lm_tok_double(&m->t, what, v));
  else {
    char w[64];
    PetscCheck(lm_tok_word(&m->t, w, sizeof(w)), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the file ends inside %s (truncated?)", m->t.path, sec);
    *v = strtod(w, NULL);
  }
  PetscFunctionReturn(0);
}

/* element/node tag (size_t in binary), must be >= 1 */
static PetscErrorCode rd_tag(Msh *m, const char *sec, const char *what, uint64_t *v)
{
  PetscFunctionBegin;
  if (m->binary) {
    PetscCall(need(m, 8, sec));
    *v = lm_ld_u64(m->t.p, m->big);
    m->t.p += 8;
    PetscCheck(*v >= 1 && *v < ((uint64_t)1 << 62), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s: %s %llu out of range", m->t.path, sec, what, (unsigned long long)*v);
  } else {
    long x;
    PetscCall(lm_tok_long(&m->t, what, 1, LONG_MAX, &x));
    *v = (uint64_t)x;
  }
  PetscFunctionReturn(0);
}

/* the count n of items of at least minbytes each must fit in what is left of the file */
static PetscErrorCode check_count(Msh *m, size_t n, size_t minbytes, const char *sec, const char *what)
{
  PetscFunctionBegin;
  PetscCheck(n <= left(m) / minbytes, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s declares %zu %s but only %zu bytes remain (corrupt or truncated)", m->t.path, sec, n, what, left(m));
  PetscFunctionReturn(0);
}

static PetscErrorCode expect_end(Msh *m, const char *sec)
{
  char w[64], e[160];

  PetscFunctionBegin;
  snprintf(e, sizeof(e), "$End%s", sec + 1);
  PetscCheck(lm_tok_word(&m->t, w, sizeof(w)), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the file ends inside %s: %s missing (truncated?)", m->t.path, sec, e);
  PetscCheck(!strcmp(w, e), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s expected, found \"%.40s\" (counts in %s do not match its content)", m->t.path, m->t.line, e, w, sec);
  PetscFunctionReturn(0);
}

static PetscErrorCode skip_section(Msh *m, const char *sec)
{
  char        e[160];
  size_t      n;
  const char *p;

  PetscFunctionBegin;
  snprintf(e, sizeof(e), "$End%s", sec + 1);
  n = strlen(e);
  for (p = m->t.p; p + n <= m->t.end; p++)
    if (*p == '$' && !memcmp(p, e, n)) break;
  PetscCheck(p + n <= m->t.end, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: section %s has no %s (truncated?)", m->t.path, sec, e);
  for (const char *q = m->t.p; q < p; q++) m->t.line += *q == '\n';
  m->t.p = p + n;
  PetscFunctionReturn(0);
}

static PetscErrorCode rd_format(Msh *m, MshData *d)
{
  char   w[64];
  long   ft, ds;
  double ver;

  PetscFunctionBegin;
  PetscCheck(lm_tok_word(&m->t, w, sizeof(w)), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: $MeshFormat is empty", m->t.path);
  ver = strtod(w, NULL);
  d->v2 = !strcmp(w, "2.2") || !strcmp(w, "2.1") || !strcmp(w, "2") || !strcmp(w, "2.0");
  PetscCheck(d->v2 || !strcmp(w, "4.1"), PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: MSH version %s is not supported: lumen reads MSH 4.1 and ASCII 2.2 (convert with: gmsh FILE -save -format msh41 -o NEW.msh)", m->t.path, isfinite(ver) && ver > 0 ? w : "(unreadable)");
  PetscCall(lm_tok_long(&m->t, "file type", 0, 1, &ft));
  PetscCheck(!(d->v2 && ft), PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: binary MSH %s is not supported: lumen reads binary MSH 4.1 and ASCII 2.2 (convert with: gmsh FILE -save -format msh41 -o NEW.msh)", m->t.path, w);
  PetscCall(lm_tok_long(&m->t, "data size", 0, 64, &ds));
  PetscCheck(ds == 8, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: data size %ld is not supported (8 expected)", m->t.path, ds);
  m->binary = (int)ft;
  if (ft == 1) {
    uint32_t one;
    while (m->t.p < m->t.end && *m->t.p != '\n') m->t.p++;
    PetscCheck(m->t.p < m->t.end, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: the file ends inside $MeshFormat", m->t.path);
    m->t.p++;
    m->t.line++;
    PetscCall(need(m, 4, "$MeshFormat"));
    memcpy(&one, m->t.p, 4);
    m->t.p += 4;
    if (one == 1) m->big = lm_host_big_endian();
    else if (lm_bswap32(one) == 1) m->big = !lm_host_big_endian();
    else SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: binary MSH: the byte-order mark after $MeshFormat is not the integer 1", m->t.path);
  }
  PetscCall(expect_end(m, "$MeshFormat"));
  d->have_format = 1;
  PetscFunctionReturn(0);
}

static PetscErrorCode rd_physical_names(Msh *m, MshData *d)
{
  long n;

  PetscFunctionBegin;
  PetscCall(lm_tok_long(&m->t, "number of physical names", 0, LONG_MAX, &n));
  PetscCall(check_count(m, (size_t)n, 6, "$PhysicalNames", "names"));
  PetscCall(PetscMalloc1(n + 1, &d->pn_dim));
  PetscCall(PetscMalloc1(n + 1, &d->pn_tag));
  PetscCall(PetscMalloc1(n + 1, &d->pn_name));
  for (long i = 0; i < n; i++) {
    long        dim, tag;
    const char *q;
    size_t      k = 0;
    PetscCall(lm_tok_long(&m->t, "physical dimension", 0, 3, &dim));
    PetscCall(lm_tok_long(&m->t, "physical tag", 1, INT32_MAX, &tag));
    PetscCheck(lm_tok_skip_line_blanks(&m->t) && *m->t.p == '"', PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: quoted physical name expected", m->t.path, m->t.line);
    for (q = m->t.p + 1; q < m->t.end && *q != '"' && *q != '\n'; q++)
      if (k + 1 < LM_TAG_NAME_LEN) d->pn_name[i][k++] = *q;
    PetscCheck(q < m->t.end && *q == '"', PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: unterminated physical name", m->t.path, m->t.line);
    d->pn_name[i][k] = 0;
    m->t.p           = q + 1;
    d->pn_dim[i]     = (int)dim;
    d->pn_tag[i]     = (int)tag;
    d->nphys_dim[dim]++;
  }
  d->npn = (size_t)n;
  PetscCall(expect_end(m, "$PhysicalNames"));
  PetscFunctionReturn(0);
}

static PetscErrorCode rd_entities(Msh *m, MshData *d)
{
  size_t cnt[4], tot;
  const char *sec = "$Entities";

  PetscFunctionBegin;
  for (int k = 0; k < 4; k++) PetscCall(rd_size(m, sec, "number of entities", &cnt[k]));
  tot = cnt[0] + cnt[1] + cnt[2] + cnt[3];
  PetscCall(check_count(m, tot, 8, sec, "entities"));
  PetscCall(PetscMalloc1(tot + 1, &d->ent));
  d->nent = 0;
  for (int dim = 0; dim < 4; dim++)
    for (size_t i = 0; i < cnt[dim]; i++) {
      int    tag, ph0 = 0;
      size_t nph, nb;
      double x;
      PetscCall(rd_int(m, sec, "entity tag", 0, INT32_MAX, &tag));
      for (int k = 0; k < (dim ? 6 : 3); k++) PetscCall(rd_dbl(m, sec, "bounding box", 0, &x));
      PetscCall(rd_size(m, sec, "number of physical tags", &nph));
      PetscCall(check_count(m, nph, m->binary ? 4 : 2, sec, "physical tags"));
      for (size_t k = 0; k < nph; k++) {
        int ph = 0;
        PetscCall(rd_int(m, sec, "physical tag", INT32_MIN + 1, INT32_MAX, &ph));
        if (k == 0) ph0 = ph < 0 ? -ph : ph;
      }
      if (dim) {
        PetscCall(rd_size(m, sec, "number of bounding entities", &nb));
        PetscCall(check_count(m, nb, m->binary ? 4 : 2, sec, "bounding entities"));
        for (size_t k = 0; k < nb; k++) {
          int b;
          PetscCall(rd_int(m, sec, "bounding entity", INT32_MIN + 1, INT32_MAX, &b));
        }
      }
      d->ent[d->nent].dim  = dim;
      d->ent[d->nent].tag  = tag;
      d->ent[d->nent].phys = ph0;
      d->nent++;
    }
  PetscCall(expect_end(m, sec));
  PetscFunctionReturn(0);
}

static PetscErrorCode rd_nodes(Msh *m, MshData *d)
{
  size_t      nb, nn, mn, mx, k = 0;
  const char *sec = "$Nodes";

  PetscFunctionBegin;
  PetscCheck(!d->have_nodes, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: two $Nodes sections", m->t.path);
  PetscCall(rd_size(m, sec, "number of blocks", &nb));
  PetscCall(rd_size(m, sec, "number of nodes", &nn));
  PetscCall(rd_size(m, sec, "minimum node tag", &mn));
  PetscCall(rd_size(m, sec, "maximum node tag", &mx));
  PetscCall(check_count(m, nn, m->binary ? 32 : 8, sec, "nodes"));
  PetscCall(check_count(m, nb, m->binary ? 20 : 8, sec, "node blocks"));
  PetscCheck(nn < (size_t)LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %zu nodes are more than 32-bit indices allow", m->t.path, nn);
  PetscCall(PetscMalloc1(nn + 1, &d->ntag));
  PetscCall(PetscMalloc1(3 * nn + 3, &d->xyz));
  for (size_t b = 0; b < nb; b++) {
    int    edim, etag, par;
    size_t n, w;
    PetscCall(rd_int(m, sec, "entity dimension", 0, 3, &edim));
    PetscCall(rd_int(m, sec, "entity tag", INT32_MIN + 1, INT32_MAX, &etag));
    PetscCall(rd_int(m, sec, "parametric flag", 0, 1, &par));
    PetscCall(rd_size(m, sec, "nodes in block", &n));
    PetscCheck(n <= nn - k, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: $Nodes: block %zu has %zu nodes, more than the %zu declared in all", m->t.path, b, n, nn);
    w = 3 + (par ? (size_t)edim : 0);
    if (m->binary) PetscCall(need(m, n * (8 + 8 * w), sec));
    for (size_t i = 0; i < n; i++) PetscCall(rd_tag(m, sec, "node tag", &d->ntag[k + i]));
    for (size_t i = 0; i < n; i++)
      for (size_t c = 0; c < w; c++) {
        double x;
        PetscCall(rd_dbl(m, sec, "node coordinate", 1, &x));
        if (c < 3) d->xyz[3 * (k + i) + c] = x;
      }
    k += n;
  }
  PetscCheck(k == nn, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: $Nodes declares %zu nodes but its blocks hold %zu", m->t.path, nn, k);
  d->nn = nn;
  PetscCall(expect_end(m, sec));
  d->have_nodes = 1;
  PetscFunctionReturn(0);
}

static int type_kind(int type)
{
  switch (type) {
  case 2: return 0;
  case 3: return 1;
  case 4: return 2;
  case 6: return 3;
  default: return -1;
  }
}

static int type_nodes(int type)
{
  switch (type) {
  case 15: return 1;
  case 1: return 2;
  case 8: return 3;
  case 2: return 3;
  case 3: return 4;
  case 4: return 4;
  case 6: return 6;
  case 5: return 8;
  case 7: return 5;
  case 9: return 6;
  case 10: return 9;
  case 11: return 10;
  case 12: return 27;
  case 13: return 18;
  case 14: return 14;
  case 16: return 8;
  case 17: return 20;
  case 18: return 15;
  case 19: return 13;
  case 26: return 4;
  case 27: return 5;
  case 28: return 6;
  case 29: return 20;
  case 30: return 35;
  case 31: return 56;
  default: return -1;
  }
}

/* room for need elements of a kind */
static PetscErrorCode grow_kind(MshData *d, int kind, size_t need)
{
  PetscFunctionBegin;
  if (need > d->ecap[kind]) {
    size_t    cap = PetscMax(2 * d->ecap[kind], need);
    uint64_t *t, *v;
    int      *e, *dm;
    PetscCall(PetscMalloc1(cap, &t));
    PetscCall(PetscMalloc1(cap * kind_nv[kind], &v));
    PetscCall(PetscMalloc1(cap, &e));
    PetscCall(PetscMalloc1(cap, &dm));
    if (d->ne[kind]) {
      PetscCall(PetscArraycpy(t, d->etag[kind], d->ne[kind]));
      PetscCall(PetscArraycpy(v, d->enode[kind], d->ne[kind] * kind_nv[kind]));
      PetscCall(PetscArraycpy(e, d->eent[kind], d->ne[kind]));
      PetscCall(PetscArraycpy(dm, d->edim[kind], d->ne[kind]));
    }
    PetscCall(PetscFree(d->etag[kind]));
    PetscCall(PetscFree(d->enode[kind]));
    PetscCall(PetscFree(d->eent[kind]));
    PetscCall(PetscFree(d->edim[kind]));
    d->etag[kind]  = t;
    d->enode[kind] = v;
    d->eent[kind]  = e;
    d->edim[kind]  = dm;
    d->ecap[kind]  = cap;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode rd_elements(Msh *m, MshData *d)
{
  size_t      nb, ne, mn, mx, seen = 0;
  const char *sec = "$Elements";

  PetscFunctionBegin;
  PetscCheck(!d->have_elements, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: two $Elements sections", m->t.path);
  PetscCall(rd_size(m, sec, "number of blocks", &nb));
  PetscCall(rd_size(m, sec, "number of elements", &ne));
  PetscCall(rd_size(m, sec, "minimum element tag", &mn));
  PetscCall(rd_size(m, sec, "maximum element tag", &mx));
  PetscCall(check_count(m, ne, m->binary ? 16 : 4, sec, "elements"));
  PetscCall(check_count(m, nb, m->binary ? 20 : 8, sec, "element blocks"));
  for (size_t b = 0; b < nb; b++) {
    int    edim, etag, type, nv, kind;
    size_t n;
    PetscCall(rd_int(m, sec, "entity dimension", 0, 3, &edim));
    PetscCall(rd_int(m, sec, "entity tag", INT32_MIN + 1, INT32_MAX, &etag));
    PetscCall(rd_int(m, sec, "element type", 1, 1000, &type));
    PetscCall(rd_size(m, sec, "elements in block", &n));
    PetscCheck(n <= ne - seen, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: $Elements: block %zu has %zu elements, more than the %zu declared in all", m->t.path, b, n, ne);
    nv = type_nodes(type);
    PetscCheck(nv > 0, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: $Elements: unknown element type %d", m->t.path, type);
    kind = type_kind(type);
    PetscCheck(kind >= 0 || type == 15 || type == 1 || type == 8, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: $Elements: element type %d (%d nodes) is not supported: lumen takes linear triangles, quadrangles, tetrahedra and prisms", m->t.path, type, nv);
    if (m->binary) PetscCall(need(m, n * 8 * (size_t)(1 + nv), sec));
    else PetscCall(check_count(m, n, 2 * (size_t)(1 + nv), sec, "elements"));
    if (kind >= 0) PetscCall(grow_kind(d, kind, d->ne[kind] + n));
    for (size_t i = 0; i < n; i++) {
      uint64_t tg = 0, v = 0;
      PetscCall(rd_tag(m, sec, "element tag", &tg));
      for (int c = 0; c < nv; c++) {
        PetscCall(rd_tag(m, sec, "node tag", &v));
        if (kind >= 0) d->enode[kind][kind_nv[kind] * (d->ne[kind] + i) + c] = v;
      }
      if (kind >= 0) {
        d->etag[kind][d->ne[kind] + i] = tg;
        d->eent[kind][d->ne[kind] + i] = etag;
        d->edim[kind][d->ne[kind] + i] = edim;
      }
    }
    if (kind >= 0) d->ne[kind] += n;
    seen += n;
  }
  PetscCheck(seen == ne, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: $Elements declares %zu elements but its blocks hold %zu", m->t.path, ne, seen);
  PetscCall(expect_end(m, sec));
  d->have_elements = 1;
  PetscFunctionReturn(0);
}

/* MSH 2.2 ASCII: "$Nodes n / id x y z", "$Elements n / id type ntags tags... nodes"; the element's
   tag is its physical tag (first tag), or its elementary tag (second) when that is 0. */
static PetscErrorCode rd_nodes_v2(Msh *m, MshData *d)
{
  size_t      nn;
  const char *sec = "$Nodes";

  PetscFunctionBegin;
  PetscCheck(!d->have_nodes, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: two $Nodes sections", m->t.path);
  PetscCall(rd_size(m, sec, "number of nodes", &nn));
  PetscCall(check_count(m, nn, 8, sec, "nodes"));
  PetscCheck(nn < (size_t)LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %zu nodes are more than 32-bit indices allow", m->t.path, nn);
  PetscCall(PetscMalloc1(nn + 1, &d->ntag));
  PetscCall(PetscMalloc1(3 * nn + 3, &d->xyz));
  for (size_t i = 0; i < nn; i++) {
    PetscCall(rd_tag(m, sec, "node tag", &d->ntag[i]));
    for (int c = 0; c < 3; c++) PetscCall(rd_dbl(m, sec, "node coordinate", 1, &d->xyz[3 * i + c]));
  }
  d->nn = nn;
  PetscCall(expect_end(m, sec));
  d->have_nodes = 1;
  PetscFunctionReturn(0);
}

static PetscErrorCode rd_elements_v2(Msh *m, MshData *d)
{
  size_t      ne;
  const char *sec = "$Elements";

  PetscFunctionBegin;
  PetscCheck(!d->have_elements, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: two $Elements sections", m->t.path);
  PetscCall(rd_size(m, sec, "number of elements", &ne));
  PetscCall(check_count(m, ne, 8, sec, "elements"));
  for (size_t i = 0; i < ne; i++) {
    uint64_t tg = 0, v = 0;
    int      type, ntags, nv, kind, tags[2] = {0, 0};
    PetscCall(rd_tag(m, sec, "element tag", &tg));
    PetscCall(rd_int(m, sec, "element type", 1, 1000, &type));
    PetscCall(rd_int(m, sec, "number of tags", 0, 1000, &ntags));
    for (int k = 0; k < ntags; k++) {
      int x;
      PetscCall(rd_int(m, sec, "element tag value", INT32_MIN + 1, INT32_MAX, &x));
      if (k < 2) tags[k] = x < 0 ? -x : x;
    }
    nv = type_nodes(type);
    PetscCheck(nv > 0, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: line %ld: unknown element type %d", m->t.path, m->t.line, type);
    kind = type_kind(type);
    PetscCheck(kind >= 0 || type == 15 || type == 1 || type == 8, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: line %ld: element type %d (%d nodes) is not supported: lumen takes linear triangles, quadrangles, tetrahedra and prisms", m->t.path, m->t.line, type, nv);
    if (kind >= 0) PetscCall(grow_kind(d, kind, d->ne[kind] + 1));
    for (int c = 0; c < nv; c++) {
      PetscCall(rd_tag(m, sec, "node tag", &v));
      if (kind >= 0) d->enode[kind][kind_nv[kind] * d->ne[kind] + c] = v;
    }
    if (kind >= 0) {
      d->etag[kind][d->ne[kind]] = tg;
      d->eent[kind][d->ne[kind]] = tags[0] ? tags[0] : tags[1];
      d->edim[kind][d->ne[kind]] = kind < 2 ? 2 : 3;
      d->ne[kind]++;
    }
  }
  PetscCall(expect_end(m, sec));
  d->have_elements = 1;
  PetscFunctionReturn(0);
}

static PetscErrorCode msh_parse(const char *path, const char *buf, size_t len, MshData *d)
{
  Msh  m;
  char w[64];

  PetscFunctionBegin;
  PetscCall(PetscMemzero(&m, sizeof(m)));
  lm_tok_init(&m.t, buf, len, path);
  while (lm_tok_word(&m.t, w, sizeof(w))) {
    if (!d->have_format) PetscCheck(!strcmp(w, "$MeshFormat"), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: not a Gmsh MSH file (it must start with $MeshFormat, found \"%.20s\")", path, w);
    PetscCheck(w[0] == '$', PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: a section ($Name) expected, found \"%.40s\"", path, m.t.line, w);
    if (m.binary && (!strcmp(w, "$Entities") || !strcmp(w, "$Nodes") || !strcmp(w, "$Elements"))) {
      /* the binary payload starts right after the end of this line */
      while (m.t.p < m.t.end && *m.t.p != '\n') m.t.p++;
      if (m.t.p < m.t.end) m.t.p++;
    }
    if (!strcmp(w, "$MeshFormat")) {
      PetscCheck(!d->have_format, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: two $MeshFormat sections", path);
      PetscCall(rd_format(&m, d));
    } else if (!strcmp(w, "$PhysicalNames")) PetscCall(rd_physical_names(&m, d));
    else if (!strcmp(w, "$Entities")) PetscCall(rd_entities(&m, d));
    else if (!strcmp(w, "$Nodes")) PetscCall(d->v2 ? rd_nodes_v2(&m, d) : rd_nodes(&m, d));
    else if (!strcmp(w, "$Elements")) PetscCall(d->v2 ? rd_elements_v2(&m, d) : rd_elements(&m, d));
    else if (!strncmp(w, "$End", 4)) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s without its section", path, m.t.line, w);
    else PetscCall(skip_section(&m, w));
  }
  PetscCheck(d->have_format, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: empty file", path);
  PetscCheck(d->have_nodes, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no $Nodes section", path);
  PetscCheck(d->have_elements, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no $Elements section", path);
  PetscFunctionReturn(0);
}

/* node tag -> index: sorted order of the tags (identity for tags 1..n in order) */
typedef struct {
  uint64_t *tag; /* sorted tags (NULL when dense 1..n in file order) */
  LmInt    *idx; /* index of sorted tag k */
  size_t    n;
} NodeMap;

static int cmp_u64pair(const void *a, const void *b)
{
  const uint64_t *x = (const uint64_t *)a, *y = (const uint64_t *)b;
  return x[0] < y[0] ? -1 : x[0] > y[0];
}

/* Builds the map and the point order: out_order[i] = file node of point i (points sorted by tag). */
static PetscErrorCode nodemap_build(const char *path, MshData *d, NodeMap *nm, LmInt **order)
{
  int       dense = 1;
  uint64_t *pr;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(nm, sizeof(*nm)));
  nm->n = d->nn;
  PetscCall(PetscMalloc1(d->nn + 1, order));
  for (size_t i = 0; i < d->nn; i++) dense &= d->ntag[i] == i + 1;
  if (dense) {
    for (size_t i = 0; i < d->nn; i++) (*order)[i] = (LmInt)i;
    PetscFunctionReturn(0);
  }
  PetscCall(PetscMalloc1(2 * d->nn + 2, &pr));
  for (size_t i = 0; i < d->nn; i++) pr[2 * i] = d->ntag[i], pr[2 * i + 1] = i;
  qsort(pr, d->nn, 2 * sizeof(uint64_t), cmp_u64pair);
  PetscCall(PetscMalloc1(d->nn + 1, &nm->tag));
  for (size_t i = 0; i < d->nn; i++) {
    if (i > 0 && pr[2 * i] == pr[2 * i - 2]) {
      unsigned long long dup = (unsigned long long)pr[2 * i];
      PetscCall(PetscFree(pr));
      PetscCall(PetscFree(nm->tag));
      PetscCall(PetscFree(*order));
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: node tag %llu appears twice", path, dup);
    }
    nm->tag[i]  = pr[2 * i];
    (*order)[i] = (LmInt)pr[2 * i + 1];
  }
  PetscCall(PetscFree(pr));
  PetscFunctionReturn(0);
}

static PetscErrorCode nodemap_find(const char *path, const NodeMap *nm, uint64_t tag, const char *what, size_t e, LmInt *idx)
{
  PetscFunctionBegin;
  if (!nm->tag) {
    PetscCheck(tag >= 1 && tag <= nm->n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s %zu refers to node %llu, which does not exist (nodes 1..%zu)", path, what, e, (unsigned long long)tag, nm->n);
    *idx = (LmInt)(tag - 1);
  } else {
    size_t lo = 0, hi = nm->n;
    while (lo < hi) {
      size_t mid = (lo + hi) / 2;
      if (nm->tag[mid] < tag) lo = mid + 1;
      else hi = mid;
    }
    PetscCheck(lo < nm->n && nm->tag[lo] == tag, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s %zu refers to node %llu, which does not exist", path, what, e, (unsigned long long)tag);
    *idx = (LmInt)lo;
  }
  PetscFunctionReturn(0);
}

/* lumen tag of an element on entity (dim, etag) */
static int elem_tag(const MshData *d, int dim, int etag)
{
  for (size_t i = 0; i < d->nent; i++)
    if (d->ent[i].dim == dim && d->ent[i].tag == etag) {
      if (d->ent[i].phys) return d->ent[i].phys;
      break;
    }
  /* no physical group: the entity tag, unless the file has physical groups of this dimension */
  for (size_t i = 0; i < d->nent; i++)
    if (d->ent[i].dim == dim && d->ent[i].phys) return 0;
  return etag > 0 ? etag : -etag;
}

/* element order: by element tag (stable), as lumen's writer numbers them */
static int cmp_u64idx(const void *a, const void *b) { return cmp_u64pair(a, b); }

static PetscErrorCode elem_order(MshData *d, int kind, size_t **ord)
{
  int       sorted = 1;
  uint64_t *pr;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(d->ne[kind] + 1, ord));
  for (size_t i = 1; i < d->ne[kind]; i++) sorted &= d->etag[kind][i - 1] < d->etag[kind][i];
  if (sorted) {
    for (size_t i = 0; i < d->ne[kind]; i++) (*ord)[i] = i;
    PetscFunctionReturn(0);
  }
  PetscCall(PetscMalloc1(2 * d->ne[kind] + 2, &pr));
  for (size_t i = 0; i < d->ne[kind]; i++) pr[2 * i] = d->etag[kind][i], pr[2 * i + 1] = i;
  qsort(pr, d->ne[kind], 2 * sizeof(uint64_t), cmp_u64idx);
  for (size_t i = 0; i < d->ne[kind]; i++) (*ord)[i] = (size_t)pr[2 * i + 1];
  PetscCall(PetscFree(pr));
  PetscFunctionReturn(0);
}

static PetscErrorCode names_into(const MshData *d, int dim, LmTagTable *t)
{
  PetscFunctionBegin;
  for (size_t i = 0; i < d->npn; i++)
    if (d->pn_dim[i] == dim && d->pn_name[i][0] && strcmp(d->pn_name[i], "untagged")) PetscCall(LmTagTableSet(t, d->pn_tag[i], d->pn_name[i]));
  PetscFunctionReturn(0);
}

static PetscErrorCode msh_load(const char *path, MshData *d, NodeMap *nm, LmInt **order)
{
  char  *buf;
  size_t len;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(d, sizeof(*d)));
  PetscCall(LmIoReadFile(path, &buf, &len));
  if (len == 0) {
    PetscCall(PetscFree(buf));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: empty file", path);
  }
  ierr = msh_parse(path, buf, len, d);
  PetscCall(PetscFree(buf));
  if (!ierr) ierr = nodemap_build(path, d, nm, order);
  if (ierr) {
    PetscCall(msh_free(d));
    PetscCall(ierr);
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode fill_cells(const char *path, MshData *d, const NodeMap *nm, int kind, LmInt *cells, LmInt *tags, int dim)
{
  size_t        *ord;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  PetscCall(elem_order(d, kind, &ord));
  for (size_t i = 0; i < d->ne[kind] && !ierr; i++) {
    size_t e = ord[i];
    for (int c = 0; c < kind_nv[kind] && !ierr; c++) ierr = nodemap_find(path, nm, d->enode[kind][kind_nv[kind] * e + c], kind_name[kind], (size_t)d->etag[kind][e], &cells[kind_nv[kind] * i + c]);
    tags[i] = d->v2 ? d->eent[kind][e] : elem_tag(d, d->edim[kind][e] ? d->edim[kind][e] : dim, d->eent[kind][e]);
  }
  /* the physical group lumen names "untagged" holds tag 0 */
  for (size_t k = 0; k < d->npn; k++)
    if (d->pn_dim[k] == dim && !strcmp(d->pn_name[k], "untagged"))
      for (size_t i = 0; i < d->ne[kind]; i++)
        if (tags[i] == d->pn_tag[k]) tags[i] = 0;
  PetscCall(PetscFree(ord));
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

static PetscErrorCode free_map(NodeMap *nm, LmInt **order)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(nm->tag));
  PetscCall(PetscFree(nm->idx));
  PetscCall(PetscFree(*order));
  PetscFunctionReturn(0);
}

static PetscErrorCode surface_from(const char *path, MshData *d, NodeMap *nm, LmInt *order, LmSurface s)
{
  LmInt  *q, *qt;
  size_t  nt = d->ne[0], nq = d->ne[1];

  PetscFunctionBegin;
  PetscCheck(nt + nq > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no triangles or quadrangles in this MSH file (%zu tetrahedra, %zu prisms)", path, d->ne[2], d->ne[3]);
  PetscCheck(nt + 2 * nq < (size_t)LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: too many triangles", path);
  PetscCall(LmSurfaceSetSize(s, (LmInt)d->nn, (LmInt)(nt + 2 * nq)));
  for (size_t i = 0; i < d->nn; i++)
    for (int c = 0; c < 3; c++) s->xyz[3 * i + c] = d->xyz[3 * (size_t)order[i] + c];
  if (nt) PetscCall(fill_cells(path, d, nm, 0, s->tri, s->tag, 2));
  if (nq) { /* quadrangles (prism sides, quad meshes): two triangles each */
    PetscErrorCode ierr;
    PetscCall(PetscMalloc1(4 * nq, &q));
    PetscCall(PetscMalloc1(nq, &qt));
    ierr = fill_cells(path, d, nm, 1, q, qt, 2);
    for (size_t i = 0; i < nq && !ierr; i++) {
      LmInt *t = &s->tri[3 * (nt + 2 * i)];
      t[0] = q[4 * i], t[1] = q[4 * i + 1], t[2] = q[4 * i + 2];
      t[3] = q[4 * i], t[4] = q[4 * i + 2], t[5] = q[4 * i + 3];
      s->tag[nt + 2 * i] = s->tag[nt + 2 * i + 1] = qt[i];
    }
    PetscCall(PetscFree(q));
    PetscCall(PetscFree(qt));
    PetscCall(ierr);
  }
  PetscCall(names_into(d, 2, &s->tags));
  if (d->ne[2] || d->ne[3]) PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL)); /* a volume file: its boundary */
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceReadMSH(const char *path, LmSurface *out)
{
  MshData        d;
  NodeMap        nm;
  LmInt         *order;
  LmSurface      s;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(msh_load(path, &d, &nm, &order));
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(PetscStrncpy(s->name, path, sizeof(s->name)));
  ierr = surface_from(path, &d, &nm, order, s);
  PetscCall(free_map(&nm, &order));
  PetscCall(msh_free(&d));
  if (ierr) {
    PetscCall(LmSurfaceDestroy(&s));
    PetscCall(ierr);
  }
  *out = s;
  PetscFunctionReturn(0);
}

static PetscErrorCode volume_from(const char *path, MshData *d, NodeMap *nm, LmInt *order, LmVolume v)
{
  PetscFunctionBegin;
  PetscCheck(d->ne[2] + d->ne[3] > 0, PETSC_COMM_SELF, LM_IO_ERR_NOT_VOLUME, "%s: no tetrahedra or prisms in this MSH file (a surface mesh? %zu triangles)", path, d->ne[0]);
  for (int k = 0; k < 4; k++) PetscCheck(d->ne[k] < (size_t)LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: too many elements", path);
  PetscCall(LmVolumeReserve(v, (LmInt)d->nn, (LmInt)d->ne[2], (LmInt)d->ne[3], (LmInt)d->ne[0], (LmInt)d->ne[1]));
  for (size_t i = 0; i < d->nn; i++)
    for (int c = 0; c < 3; c++) v->xyz[3 * i + c] = d->xyz[3 * (size_t)order[i] + c];
  v->np = (LmInt)d->nn;
  PetscCall(fill_cells(path, d, nm, 0, v->btri, v->btri_tag, 2));
  PetscCall(fill_cells(path, d, nm, 1, v->bquad, v->bquad_tag, 2));
  PetscCall(fill_cells(path, d, nm, 2, v->tet, v->tet_region, 3));
  PetscCall(fill_cells(path, d, nm, 3, v->prism, v->prism_region, 3));
  v->nbtri  = (LmInt)d->ne[0];
  v->nbquad = (LmInt)d->ne[1];
  v->ntet   = (LmInt)d->ne[2];
  v->nprism = (LmInt)d->ne[3];
  PetscCall(names_into(d, 2, &v->face_tags));
  PetscCall(names_into(d, 3, &v->region_tags));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeReadMSH(const char *path, LmVolume *out)
{
  MshData        d;
  NodeMap        nm;
  LmInt         *order;
  LmVolume       v;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(msh_load(path, &d, &nm, &order));
  PetscCall(LmVolumeCreate(&v));
  PetscCall(PetscStrncpy(v->name, path, sizeof(v->name)));
  ierr = volume_from(path, &d, &nm, order, v);
  PetscCall(free_map(&nm, &order));
  PetscCall(msh_free(&d));
  if (ierr) {
    PetscCall(LmVolumeDestroy(&v));
    PetscCall(ierr);
  }
  *out = v;
  PetscFunctionReturn(0);
}

/* ---- writer ------------------------------------------------------------------------------- */
/* A mesh to write, as element kinds over points (surface or volume). */
typedef struct {
  LmInt             np;
  const double     *xyz;
  LmInt             n[4];
  const LmInt      *c[4], *t[4]; /* cells and their tags per kind */
  const LmTagTable *face_names, *region_names;
  PetscBool         binary;
} MshOut;

typedef struct {
  int    dim, etag, ltag; /* entity dimension, entity tag, lumen tag (physical when > 0) */
  double box[6];
} OutEnt;

/* distinct tags of kinds k0..k1 (sorted) */
static PetscErrorCode distinct_tags(const MshOut *o, int k0, int k1, LmInt **tags, LmInt *n)
{
  LmInt tot = 0, *a, m = 0;

  PetscFunctionBegin;
  for (int k = k0; k <= k1; k++) tot += o->n[k];
  PetscCall(PetscMalloc1(tot + 1, &a));
  tot = 0;
  for (int k = k0; k <= k1; k++)
    for (LmInt i = 0; i < o->n[k]; i++) a[tot++] = o->t[k][i];
  PetscCall(LmSortInt(tot, a));
  for (LmInt i = 0; i < tot; i++)
    if (!m || a[m - 1] != a[i]) a[m++] = a[i];
  *tags = a;
  *n    = m;
  PetscFunctionReturn(0);
}

static void region_name(const LmTagTable *t, LmInt id, char *buf, size_t n)
{
  const char *nm = t ? LmTagTableName(t, id) : NULL;
  if (nm) snprintf(buf, n, "%s", nm);
  else if (id == LM_REGION_FLUID_CORE) snprintf(buf, n, "fluid");
  else if (id == LM_REGION_FLUID_LAYER) snprintf(buf, n, "fluid_layer");
  else if (id == LM_REGION_WALL_SOLID) snprintf(buf, n, "wall_solid");
  else snprintf(buf, n, "region_%d", (int)id);
}

static void put_i32(FILE *fp, int32_t v) { fwrite(&v, 4, 1, fp); }
static void put_u64(FILE *fp, uint64_t v) { fwrite(&v, 8, 1, fp); }
static void put_f64(FILE *fp, double v) { fwrite(&v, 8, 1, fp); }

static PetscErrorCode msh_write_body(FILE *fp, const char *path, void *ctx)
{
  const MshOut *o = (const MshOut *)ctx;
  LmInt        *ft = NULL, nft = 0, *rt = NULL, nrt = 0, nent, *pent, maxf = 0, maxr = 0;
  OutEnt       *ent;
  int           bin = o->binary;
  uint64_t      eoff[4];

  PetscFunctionBegin;
  PetscCall(distinct_tags(o, 0, 1, &ft, &nft));
  PetscCall(distinct_tags(o, 2, 3, &rt, &nrt));
  for (LmInt i = 0; i < nft; i++) maxf = PetscMax(maxf, ft[i]);
  for (LmInt i = 0; i < nrt; i++) maxr = PetscMax(maxr, rt[i]);
  nent = nft + nrt;
  PetscCall(PetscMalloc1(nent + 1, &ent));
  for (LmInt i = 0; i < nent; i++) {
    int vol       = i >= nft;
    LmInt tg      = vol ? rt[i - nft] : ft[i];
    ent[i].dim    = vol ? 3 : 2;
    ent[i].ltag   = tg;
    ent[i].etag   = tg > 0 ? tg : (vol ? maxr : maxf) + 1;
    for (int c = 0; c < 3; c++) ent[i].box[c] = PETSC_MAX_REAL, ent[i].box[c + 3] = -PETSC_MAX_REAL;
  }
  /* classify points: first surface entity, else first volume entity using them */
  PetscCall(PetscMalloc1(o->np + 1, &pent));
  for (LmInt i = 0; i < o->np; i++) pent[i] = -1;
  for (int k = 0; k < 4; k++) {
    int nv = kind_nv[k];
    for (LmInt e = 0; e < o->n[k]; e++) {
      LmInt en = -1;
      if (k < 2) {
        for (LmInt j = 0; j < nft; j++)
          if (ft[j] == o->t[k][e]) en = j;
      } else
        for (LmInt j = 0; j < nrt; j++)
          if (rt[j] == o->t[k][e]) en = nft + j;
      for (int c = 0; c < nv; c++) {
        LmInt p = o->c[k][(size_t)nv * e + c];
        PetscCheck(p >= 0 && p < o->np, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: %s %d refers to point %d, out of range [0,%d)", path, kind_name[k], (int)e, (int)p, (int)o->np);
        if (pent[p] < 0) pent[p] = en;
        for (int dd = 0; dd < 3; dd++) {
          double x = o->xyz[3 * (size_t)p + dd];
          if (x < ent[en].box[dd]) ent[en].box[dd] = x;
          if (x > ent[en].box[dd + 3]) ent[en].box[dd + 3] = x;
        }
      }
    }
  }
  for (LmInt i = 0; i < o->np; i++)
    if (pent[i] < 0) pent[i] = nent ? nent - 1 : 0; /* unused points: the last entity */
  for (LmInt i = 0; i < nent; i++)
    if (ent[i].box[0] > ent[i].box[3])
      for (int c = 0; c < 6; c++) ent[i].box[c] = 0;
  if (!nent && o->np) { /* points only: not writable as a mesh */
    PetscCall(PetscFree(ft));
    PetscCall(PetscFree(rt));
    PetscCall(PetscFree(ent));
    PetscCall(PetscFree(pent));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: the mesh has no cells to write", path);
  }

  /* header and names */
  fprintf(fp, "$MeshFormat\n4.1 %d 8\n", bin);
  if (bin) {
    put_i32(fp, 1);
    fprintf(fp, "\n");
  }
  fprintf(fp, "$EndMeshFormat\n");
  {
    /* every entity gets a physical group; tag 0 (untagged) gets a free number named "untagged" */
    fprintf(fp, "$PhysicalNames\n%d\n", (int)nent);
    for (LmInt i = 0; i < nent; i++) {
      char nm[LM_TAG_NAME_LEN];
      if (ent[i].ltag <= 0) snprintf(nm, sizeof(nm), "untagged");
      else if (ent[i].dim == 2) LmIoTagName(o->face_names, ent[i].ltag, nm, sizeof(nm));
      else region_name(o->region_names, ent[i].ltag, nm, sizeof(nm));
      for (char *q = nm; *q; q++)
        if (*q == '"') *q = '\'';
      fprintf(fp, "%d %d \"%s\"\n", ent[i].dim, (int)ent[i].etag, nm);
    }
    fprintf(fp, "$EndPhysicalNames\n");
  }
  /* entities */
  fprintf(fp, "$Entities\n");
  if (bin) {
    put_u64(fp, 0), put_u64(fp, 0), put_u64(fp, (uint64_t)nft), put_u64(fp, (uint64_t)nrt);
  } else fprintf(fp, "0 0 %d %d\n", (int)nft, (int)nrt);
  for (LmInt i = 0; i < nent; i++) {
    int haveph = 1;
    if (bin) {
      put_i32(fp, ent[i].etag);
      for (int c = 0; c < 6; c++) put_f64(fp, ent[i].box[c]);
      put_u64(fp, (uint64_t)haveph);
      if (haveph) put_i32(fp, ent[i].etag);
      if (ent[i].dim == 2) put_u64(fp, 0);
      else {
        put_u64(fp, (uint64_t)nft);
        for (LmInt j = 0; j < nft; j++) put_i32(fp, ent[j].etag);
      }
    } else {
      fprintf(fp, "%d %.17g %.17g %.17g %.17g %.17g %.17g %d", ent[i].etag, ent[i].box[0], ent[i].box[1], ent[i].box[2], ent[i].box[3], ent[i].box[4], ent[i].box[5], haveph);
      if (haveph) fprintf(fp, " %d", (int)ent[i].etag);
      if (ent[i].dim == 2) fprintf(fp, " 0\n");
      else {
        fprintf(fp, " %d", (int)nft);
        for (LmInt j = 0; j < nft; j++) fprintf(fp, " %d", ent[j].etag);
        fprintf(fp, "\n");
      }
    }
  }
  if (bin) fprintf(fp, "\n");
  fprintf(fp, "$EndEntities\n");
  /* nodes, one block per entity holding any */
  {
    LmInt *cnt, nb = 0;
    PetscCall(PetscCalloc1(nent + 1, &cnt));
    for (LmInt i = 0; i < o->np; i++) cnt[pent[i]]++;
    for (LmInt i = 0; i < nent; i++) nb += cnt[i] > 0;
    fprintf(fp, "$Nodes\n");
    if (bin) put_u64(fp, (uint64_t)nb), put_u64(fp, (uint64_t)o->np), put_u64(fp, o->np ? 1 : 0), put_u64(fp, (uint64_t)o->np);
    else fprintf(fp, "%d %d %d %d\n", (int)nb, (int)o->np, o->np ? 1 : 0, (int)o->np);
    for (LmInt en = 0; en < nent; en++) {
      if (!cnt[en]) continue;
      if (bin) {
        put_i32(fp, ent[en].dim), put_i32(fp, ent[en].etag), put_i32(fp, 0), put_u64(fp, (uint64_t)cnt[en]);
        for (LmInt i = 0; i < o->np; i++)
          if (pent[i] == en) put_u64(fp, (uint64_t)i + 1);
        for (LmInt i = 0; i < o->np; i++)
          if (pent[i] == en) fwrite(&o->xyz[3 * (size_t)i], 8, 3, fp);
      } else {
        fprintf(fp, "%d %d 0 %d\n", ent[en].dim, ent[en].etag, (int)cnt[en]);
        for (LmInt i = 0; i < o->np; i++)
          if (pent[i] == en) fprintf(fp, "%d\n", (int)i + 1);
        for (LmInt i = 0; i < o->np; i++)
          if (pent[i] == en) fprintf(fp, "%.17g %.17g %.17g\n", o->xyz[3 * (size_t)i], o->xyz[3 * (size_t)i + 1], o->xyz[3 * (size_t)i + 2]);
      }
    }
    if (bin) fprintf(fp, "\n");
    fprintf(fp, "$EndNodes\n");
    PetscCall(PetscFree(cnt));
  }
  /* elements: one block per (entity, kind); element tags number kinds in order */
  {
    static const int gtype[4] = {2, 3, 4, 6};
    uint64_t         tot = 0, nb = 0;
    eoff[0] = 1;
    for (int k = 1; k < 4; k++) eoff[k] = eoff[k - 1] + (uint64_t)o->n[k - 1];
    for (int k = 0; k < 4; k++) tot += (uint64_t)o->n[k];
    for (int k = 0; k < 4; k++)
      for (LmInt en = 0; en < nent; en++) {
        int has = 0;
        if ((k < 2) != (ent[en].dim == 2)) continue;
        for (LmInt e = 0; e < o->n[k] && !has; e++) has = o->t[k][e] == ent[en].ltag;
        nb += has;
      }
    fprintf(fp, "$Elements\n");
    if (bin) put_u64(fp, nb), put_u64(fp, tot), put_u64(fp, tot ? 1 : 0), put_u64(fp, tot);
    else fprintf(fp, "%llu %llu %d %llu\n", (unsigned long long)nb, (unsigned long long)tot, tot ? 1 : 0, (unsigned long long)tot);
    for (int k = 0; k < 4; k++)
      for (LmInt en = 0; en < nent; en++) {
        LmInt m = 0;
        int   nv = kind_nv[k];
        if ((k < 2) != (ent[en].dim == 2)) continue;
        for (LmInt e = 0; e < o->n[k]; e++) m += o->t[k][e] == ent[en].ltag;
        if (!m) continue;
        if (bin) put_i32(fp, ent[en].dim), put_i32(fp, ent[en].etag), put_i32(fp, gtype[k]), put_u64(fp, (uint64_t)m);
        else fprintf(fp, "%d %d %d %d\n", ent[en].dim, ent[en].etag, gtype[k], (int)m);
        for (LmInt e = 0; e < o->n[k]; e++) {
          if (o->t[k][e] != ent[en].ltag) continue;
          if (bin) {
            uint64_t r[7];
            r[0] = eoff[k] + (uint64_t)e;
            for (int c = 0; c < nv; c++) r[1 + c] = (uint64_t)o->c[k][(size_t)nv * e + c] + 1;
            fwrite(r, 8, (size_t)(1 + nv), fp);
          } else {
            fprintf(fp, "%llu", (unsigned long long)(eoff[k] + (uint64_t)e));
            for (int c = 0; c < nv; c++) fprintf(fp, " %d", (int)o->c[k][(size_t)nv * e + c] + 1);
            fprintf(fp, "\n");
          }
        }
      }
    if (bin) fprintf(fp, "\n");
    fprintf(fp, "$EndElements\n");
  }
  PetscCall(PetscFree(ft));
  PetscCall(PetscFree(rt));
  PetscCall(PetscFree(ent));
  PetscCall(PetscFree(pent));
  PetscFunctionReturn(0);
}

static PetscErrorCode msh_write(MshOut *o, const char *path)
{
  PetscFunctionBegin;
  PetscCheck(!o->binary || !lm_host_big_endian(), PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: binary MSH output on a big-endian machine is not supported; write ASCII", path);
  PetscCall(LmIoWriteAtomic(path, o->binary ? "wb" : "w", msh_write_body, o));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceWriteMSH(LmSurface s, const char *path, PetscBool binary)
{
  MshOut o;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCheck(s));
  PetscCall(PetscMemzero(&o, sizeof(o)));
  o.np         = s->np;
  o.xyz        = s->xyz;
  o.n[0]       = s->ntri;
  o.c[0]       = s->tri;
  o.t[0]       = s->tag;
  o.face_names = &s->tags;
  o.binary     = binary;
  PetscCall(msh_write(&o, path));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeWriteMSH(LmVolume v, const char *path, PetscBool binary)
{
  MshOut o;

  PetscFunctionBegin;
  PetscCall(LmVolumeCheck(v));
  PetscCall(PetscMemzero(&o, sizeof(o)));
  o.np           = v->np;
  o.xyz          = v->xyz;
  o.n[0]         = v->nbtri;
  o.c[0]         = v->btri;
  o.t[0]         = v->btri_tag;
  o.n[1]         = v->nbquad;
  o.c[1]         = v->bquad;
  o.t[1]         = v->bquad_tag;
  o.n[2]         = v->ntet;
  o.c[2]         = v->tet;
  o.t[2]         = v->tet_region;
  o.n[3]         = v->nprism;
  o.c[3]         = v->prism;
  o.t[3]         = v->prism_region;
  o.face_names   = &v->face_tags;
  o.region_names = &v->region_tags;
  o.binary       = binary;
  PetscCall(msh_write(&o, path));
  PetscFunctionReturn(0);
}
