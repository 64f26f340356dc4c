/* STL reader and writer (binary and ASCII).  Format: 3D Systems' StereoLithography Interface
 * Specification (1989): binary = 80-byte header, uint32 triangle count n, then n records of 50 bytes
 * (float32 normal, 3 float32 vertices, uint16 attribute), little-endian; ASCII = "solid NAME"
 * { "facet normal nx ny nz" "outer loop" 3 x "vertex x y z" "endloop" "endfacet" } "endsolid NAME",
 * possibly several solids per file.  See lmio.h for how lumen carries tags. */
#include "iopriv.h"
#include <ctype.h>
#include <math.h>
#include <stdlib.h>

/* true when the buffer is plain text (no control bytes other than whitespace) */
static int is_text(const char *b, size_t n)
{
  for (size_t i = 0; i < n; i++) {
    unsigned char c = (unsigned char)b[i];
    if (c < 32 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') return 0;
    if (c == 127) return 0;
  }
  return 1;
}

static int starts_with_solid(const char *b, size_t n)
{
  size_t i = 0;
  while (i < n && isspace((unsigned char)b[i])) i++;
  return n - i >= 5 && !strncasecmp(b + i, "solid", 5) && (n - i == 5 || isspace((unsigned char)b[i + 5]));
}

/* tags from a lumen binary header "lumen tags: 1=wall 2=inlet ..." */
static PetscErrorCode parse_lumen_header(const char *hdr, LmTagTable *tags)
{
  char        h[81], *p;

  PetscFunctionBegin;
  memcpy(h, hdr, 80);
  h[80] = 0;
  p     = strstr(h, "tags:");
  if (!p) PetscFunctionReturn(0);
  p += 5;
  while (*p) {
    char *e;
    long  id;
    char  name[LM_TAG_NAME_LEN];
    int   k = 0;
    while (*p == ' ') p++;
    if (!*p) break;
    id = strtol(p, &e, 10);
    if (e == p || *e != '=') break;
    p = e + 1;
    while (*p && *p != ' ' && k < LM_TAG_NAME_LEN - 1) name[k++] = *p++;
    name[k] = 0;
    if (id > 0 && id <= 65535 && k > 0) PetscCall(LmTagTableSet(tags, (LmInt)id, name));
    while (*p && *p != ' ') p++;
  }
  PetscFunctionReturn(0);
}

/* Exact merge of the 3n corners of the binary records: open addressing (linear probing) over a table
   of point indices, keys = the three float bit patterns (-0 folded onto +0) kept in a compact array
   in order of first appearance.  The slot of the corner PF ahead is prefetched, which hides most of
   the memory latency of the random table accesses.  The table doubles when half full. */
static inline uint64_t key_hash(const uint32_t k[3]) { return LmIoMix64(((uint64_t)k[0] * 0x9E3779B97F4A7C15ULL) ^ ((uint64_t)k[1] * 0xC2B2AE3D27D4EB4FULL) ^ ((uint64_t)k[2] + ((uint64_t)k[2] << 29))); }

static inline void corner_key(const char *buf, size_t i, uint32_t k[3])
{
  const char *r = buf + 84 + 50 * (i / 3) + 12 + 12 * (i % 3);
  for (int d = 0; d < 3; d++) {
    k[d] = lm_ld_u32(r + 4 * d, 0);
    if (k[d] == 0x80000000u) k[d] = 0; /* -0 -> +0 */
  }
}

static PetscErrorCode merge_binary(const char *path, const char *buf, uint32_t n, PetscBool merge, LmSurface s)
{
  enum { PF = 16 };
  size_t    nc = 3 * (size_t)n, cap = 1024, mask, ucap = (size_t)n / 2 + 64, nu = 0;
  LmInt    *tab = NULL;
  uint32_t *u = NULL;
  uint64_t  hq[PF];

  PetscFunctionBegin;
  /* finite coordinates first (a NaN/Inf is a clear error whatever the merging) */
  for (size_t i = 0; i < nc; i++) {
    uint32_t k[3];
    corner_key(buf, i, k);
    for (int d = 0; d < 3; d++) PetscCheck((k[d] & 0x7f800000u) != 0x7f800000u, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: triangle %zu vertex %d has a non-finite coordinate (NaN or Inf)", path, i / 3, (int)(i % 3));
  }
  PetscCall(LmSurfaceSetSize(s, 0, (LmInt)n));
  if (!merge) {
    PetscCall(LmSurfaceSetSize(s, (LmInt)nc, (LmInt)n));
    for (size_t i = 0; i < nc; i++) {
      const char *r = buf + 84 + 50 * (i / 3) + 12 + 12 * (i % 3);
      for (int d = 0; d < 3; d++) s->xyz[3 * i + d] = lm_ld_f32(r + 4 * d, 0);
      s->tri[i] = (LmInt)i;
    }
    PetscFunctionReturn(0);
  }
  while (cap < (size_t)n + 16) cap <<= 1; /* a closed surface has about n/2 points: load ~1/4 */
  mask = cap - 1;
  PetscCall(PetscCalloc1(cap, &tab));
  PetscCall(PetscMalloc1(3 * ucap, &u));
  for (size_t i = 0; i < nc && i < PF; i++) {
    uint32_t k[3];
    corner_key(buf, i, k);
    hq[i % PF] = key_hash(k);
  }
  for (size_t i = 0; i < nc; i++) {
    uint32_t k[3];
    uint64_t h = hq[i % PF];
    size_t   j;
    if (i + PF < nc) {
      uint32_t k2[3];
      corner_key(buf, i + PF, k2);
      hq[i % PF] = key_hash(k2);
      __builtin_prefetch(&tab[hq[i % PF] & mask]);
    }
    corner_key(buf, i, k);
    for (j = h & mask;; j = (j + 1) & mask) {
      LmInt e = tab[j];
      if (!e) break;
      if (u[3 * (size_t)(e - 1)] == k[0] && u[3 * (size_t)(e - 1) + 1] == k[1] && u[3 * (size_t)(e - 1) + 2] == k[2]) break;
    }
    if (tab[j]) {
      s->tri[i] = tab[j] - 1;
      continue;
    }
    if (nu == ucap) { /* more points than expected: grow the key array */
      uint32_t *nuk;
      ucap *= 2;
      PetscCall(PetscMalloc1(3 * ucap, &nuk));
      PetscCall(PetscArraycpy(nuk, u, 3 * nu));
      PetscCall(PetscFree(u));
      u = nuk;
    }
    u[3 * nu] = k[0], u[3 * nu + 1] = k[1], u[3 * nu + 2] = k[2];
    tab[j]    = (LmInt)(nu + 1);
    s->tri[i] = (LmInt)nu++;
    if (2 * nu > cap) { /* half full: double the table and reinsert */
      PetscCall(PetscFree(tab));
      cap *= 2;
      mask = cap - 1;
      PetscCall(PetscCalloc1(cap, &tab));
      for (size_t q = 0; q < nu; q++) {
        for (j = key_hash(&u[3 * q]) & mask; tab[j]; j = (j + 1) & mask) {}
        tab[j] = (LmInt)(q + 1);
      }
    }
  }
  PetscCall(PetscFree(tab));
  PetscCall(LmSurfaceReserve(s, (LmInt)nu, (LmInt)n));
  for (size_t q = 0; q < 3 * nu; q++) {
    float f;
    memcpy(&f, &u[q], 4);
    s->xyz[q] = f;
  }
  s->np = (LmInt)nu;
  PetscCall(PetscFree(u));
  PetscFunctionReturn(0);
}

static PetscErrorCode read_binary(const char *path, const char *buf, size_t len, LmSurface s)
{
  uint32_t  n     = lm_ld_u32(buf + 80, 0);
  int       lumen = !strncmp(buf, "lumen", 5);
  PetscBool merge = PETSC_TRUE;

  PetscFunctionBegin;
  PetscCheck(3 * (uint64_t)n < (uint64_t)LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %u triangles is more than lumen's 32-bit indices allow", path, n);
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-stl_merge", &merge, NULL));
  PetscCall(merge_binary(path, buf, n, merge, s));
  if (lumen) {
    PetscCall(parse_lumen_header(buf, &s->tags));
    for (size_t t = 0; t < n; t++) {
      uint16_t a;
      memcpy(&a, buf + 84 + 50 * t + 48, 2);
      if (lm_host_big_endian()) a = (uint16_t)((a >> 8) | (a << 8));
      s->tag[t] = a;
      if (a && !LmTagTableName(&s->tags, a)) {
        char nm[LM_TAG_NAME_LEN];
        LmIoTagName(NULL, a, nm, sizeof(nm));
        PetscCall(LmTagTableSet(&s->tags, a, nm));
      }
    }
  }
  PetscFunctionReturn(0);
}

typedef struct {
  char  name[LM_TAG_NAME_LEN];
  LmInt start, end;
} Solid;

static PetscErrorCode read_ascii(const char *path, const char *buf, size_t len, LmSurface s)
{
  LmTok     t;
  char      w[64], name[256];
  double   *c    = NULL;
  size_t    ncap = 0, nt = 0;
  Solid    *sol  = NULL;
  int       nsol = 0, solcap = 0;
  PetscBool merge = PETSC_TRUE;
  PetscErrorCode ierr = 0;

  PetscFunctionBegin;
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-stl_merge", &merge, NULL));
  lm_tok_init(&t, buf, len, path);
  while (lm_tok_word(&t, w, sizeof(w))) {
    long solid_line = t.line;
    if (strcasecmp(w, "solid")) {
      ierr = PETSC_ERR_FILE_UNEXPECTED;
      (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: line %ld: \"solid\" expected, found \"%s\"", path, t.line, w);
      goto fail;
    }
    lm_tok_rest_of_line(&t, name, sizeof(name));
    if (nsol == solcap) {
      Solid *ns;
      solcap = solcap ? 2 * solcap : 8;
      ierr   = PetscMalloc1(solcap, &ns);
      if (ierr) goto fail;
      if (nsol) memcpy(ns, sol, nsol * sizeof(*sol));
      PetscFree(sol);
      sol = ns;
    }
    name[LM_TAG_NAME_LEN - 1] = 0; /* long names are cut */
    memcpy(sol[nsol].name, name, LM_TAG_NAME_LEN);
    sol[nsol].start = (LmInt)nt;
    for (;;) {
      if (!lm_tok_word(&t, w, sizeof(w))) {
        ierr = PETSC_ERR_FILE_UNEXPECTED;
        (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: unterminated solid \"%s\" (line %ld): the file ends before \"endsolid\" (truncated?)", path, name, solid_line);
        goto fail;
      }
      if (!strcasecmp(w, "endsolid")) {
        lm_tok_rest_of_line(&t, name, sizeof(name));
        break;
      }
      if (strcasecmp(w, "facet")) {
        ierr = PETSC_ERR_FILE_UNEXPECTED;
        (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: line %ld: \"facet\" or \"endsolid\" expected, found \"%s\"", path, t.line, w);
        goto fail;
      }
      if (nt == ncap) {
        double *nc;
        ncap = ncap ? 2 * ncap : 1024;
        if (3 * ncap >= (size_t)LM_INT_MAX) {
          ierr = PETSC_ERR_FILE_UNEXPECTED;
          (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: too many triangles for 32-bit indices", path);
          goto fail;
        }
        ierr = PetscMalloc1(9 * ncap, &nc);
        if (ierr) goto fail;
        if (nt) memcpy(nc, c, 9 * nt * sizeof(double));
        PetscFree(c);
        c = nc;
      }
      /* "normal nx ny nz": the normal is recomputed from the vertices, so its value is not checked
         (some writers put "nan" there for degenerate facets) */
      ierr = lm_tok_expect(&t, "normal");
      for (int k = 0; k < 3 && !ierr; k++) {
        if (!lm_tok_word(&t, w, sizeof(w))) ierr = lm_tok_expect(&t, "normal component");
      }
      if (!ierr) ierr = lm_tok_expect(&t, "outer");
      if (!ierr) ierr = lm_tok_expect(&t, "loop");
      for (int v = 0; v < 3 && !ierr; v++) {
        ierr = lm_tok_expect(&t, "vertex");
        for (int d = 0; d < 3 && !ierr; d++) ierr = lm_tok_double(&t, "vertex coordinate", &c[9 * nt + 3 * v + d]);
      }
      if (!ierr) {
        lm_tok_word(&t, w, sizeof(w));
        if (!strcasecmp(w, "vertex")) {
          ierr = PETSC_ERR_FILE_UNEXPECTED;
          (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: line %ld: facet with more than 3 vertices", path, t.line);
          goto fail;
        }
        if (strcasecmp(w, "endloop")) {
          ierr = PETSC_ERR_FILE_UNEXPECTED;
          (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: line %ld: \"endloop\" expected, found \"%s\"", path, t.line, w[0] ? w : "end of file");
          goto fail;
        }
      }
      if (!ierr) ierr = lm_tok_expect(&t, "endfacet");
      if (ierr) goto fail;
      nt++;
    }
    sol[nsol].end = (LmInt)nt;
    nsol++;
  }
  if (!nsol) {
    ierr = PETSC_ERR_FILE_UNEXPECTED;
    (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: no \"solid\" in this ASCII STL", path);
    goto fail;
  }
  /* geometry */
  ierr = LmSurfaceSetSize(s, 0, (LmInt)nt);
  if (ierr) goto fail;
  if (merge) {
    LmInt nu;
    ierr = LmMergeExactPoints((LmInt)(3 * nt), c, s->tri, &nu);
    if (ierr) goto fail;
    PetscFree(s->xyz);
    s->xyz  = c;
    s->pcap = (LmInt)(3 * ncap);
    s->np   = nu;
    c       = NULL;
  } else {
    PetscFree(s->xyz);
    s->xyz  = c;
    s->pcap = (LmInt)(3 * ncap);
    s->np   = (LmInt)(3 * nt);
    c       = NULL;
    for (size_t i = 0; i < 3 * nt; i++) s->tri[i] = (LmInt)i;
  }
  /* tags from the solid names */
  {
    LmInt next = LM_IO_TAG_CUSTOM0;
    for (int k = 0; k < nsol; k++) {
      LmInt tag = LmIoStandardTagFromName(sol[k].name);
      if (tag < 0 && nsol > 1 && sol[k].name[0]) {
        tag = LmTagTableFind(&s->tags, sol[k].name);
        if (tag < 0) {
          tag  = next++;
          ierr = LmTagTableSet(&s->tags, tag, sol[k].name);
          if (ierr) goto fail;
        }
      }
      if (tag < 0) tag = LM_TAG_NONE;
      if (tag > 0 && !LmTagTableName(&s->tags, tag)) {
        ierr = LmTagTableSet(&s->tags, tag, sol[k].name);
        if (ierr) goto fail;
      }
      for (LmInt i = sol[k].start; i < sol[k].end; i++) s->tag[i] = tag;
    }
  }
fail:
  PetscFree(c);
  PetscFree(sol);
  PetscCall(ierr);
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceReadSTL(const char *path, LmSurface *out)
{
  char          *buf;
  size_t         len;
  LmSurface      s;
  PetscErrorCode ierr;
  int            binary;
  PetscBool      mapped;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(LmIoMapFile(path, &buf, &len, &mapped));
  if (len == 0) {
    PetscCall(LmIoUnmapFile(buf, len, mapped));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: empty file", path);
  }
  {
    int size_ok = len >= 84 && 84 + 50 * (uint64_t)lm_ld_u32(buf + 80, 0) == (uint64_t)len;
    int solid   = starts_with_solid(buf, len);
    if (size_ok) binary = !(solid && is_text(buf, len));
    else if (solid && is_text(buf, len < 4096 ? len : 4096)) binary = 0;
    else {
      uint64_t need = len >= 84 ? 84 + 50 * (uint64_t)lm_ld_u32(buf + 80, 0) : 84;
      PetscCall(LmIoUnmapFile(buf, len, mapped));
      if (len < 84) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: not an STL file: %zu bytes, too short for a binary STL (at least 84) and not ASCII STL text starting with \"solid\"", path, len);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: not a valid STL file: as binary STL its header declares %u triangles (%llu bytes) but the file has %zu bytes (truncated or wrong count), and it is not ASCII STL text starting with \"solid\"", path, (unsigned)((need - 84) / 50), (unsigned long long)need, len);
    }
  }
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(PetscStrncpy(s->name, path, sizeof(s->name)));
  if (binary) {
    ierr = read_binary(path, buf, len, s);
    PetscCall(LmIoUnmapFile(buf, len, mapped));
  } else { /* the tokenizer wants a NUL-terminated copy */
    PetscCall(LmIoUnmapFile(buf, len, mapped));
    PetscCall(LmIoReadFile(path, &buf, &len));
    ierr = read_ascii(path, buf, len, s);
    PetscCall(PetscFree(buf));
  }
  if (ierr) {
    PetscCall(LmSurfaceDestroy(&s));
    PetscCall(ierr);
  }
  *out = s;
  PetscFunctionReturn(0);
}

/* ---- writer -------------------------------------------------------------------------------- */
typedef struct {
  LmSurface s;
  PetscBool ascii;
} StlCtx;

static void normal_of(LmSurface s, LmInt t, double n[3])
{
  const double *a = &s->xyz[3 * (size_t)s->tri[3 * (size_t)t]], *b = &s->xyz[3 * (size_t)s->tri[3 * (size_t)t + 1]], *c = &s->xyz[3 * (size_t)s->tri[3 * (size_t)t + 2]];
  double        u[3], v[3], l;
  LmSub3(b, a, u);
  LmSub3(c, a, v);
  LmCross3(u, v, n);
  l = LmNorm3(n);
  if (l > 0 && isfinite(l)) n[0] /= l, n[1] /= l, n[2] /= l;
  else n[0] = n[1] = n[2] = 0;
}

static PetscErrorCode write_binary(FILE *fp, const char *path, LmSurface s)
{
  char   hdr[84], *rec;
  size_t hl;
  enum { CHUNK = 65536 };

  PetscFunctionBegin;
  for (LmInt t = 0; t < s->ntri; t++) PetscCheck(s->tag[t] >= 0 && s->tag[t] <= 65535, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: triangle %d has tag %d, which a binary STL attribute (0..65535) cannot hold; write ASCII STL (-stl_ascii) or another format", path, (int)t, (int)s->tag[t]);
  memset(hdr, ' ', 80);
  hl = (size_t)snprintf(hdr, 80, "lumen tags:");
  for (LmInt i = 0; i < s->tags.n; i++) {
    char e[LM_TAG_NAME_LEN + 16];
    int  k = snprintf(e, sizeof(e), " %d=%s", (int)s->tags.id[i], s->tags.name[i]);
    if (s->tags.id[i] > 65535 || strchr(s->tags.name[i], ' ')) continue;
    if (hl + (size_t)k > 80) break;
    memcpy(hdr + hl, e, (size_t)k);
    hl += (size_t)k;
  }
  for (size_t i = hl; i < 80; i++) hdr[i] = ' ';
  lm_st_u32(hdr + 80, (uint32_t)s->ntri, 0);
  fwrite(hdr, 1, 84, fp);
  PetscCall(PetscMalloc1(50 * (size_t)CHUNK, &rec));
  for (LmInt t0 = 0; t0 < s->ntri; t0 += CHUNK) {
    LmInt t1 = t0 + CHUNK < s->ntri ? t0 + CHUNK : s->ntri;
    for (LmInt t = t0; t < t1; t++) {
      char    *r = rec + 50 * (size_t)(t - t0);
      double   n[3];
      uint16_t a = (uint16_t)s->tag[t];
      normal_of(s, t, n);
      for (int d = 0; d < 3; d++) lm_st_f32(r + 4 * d, (float)n[d], 0);
      for (int v = 0; v < 3; v++)
        for (int d = 0; d < 3; d++) lm_st_f32(r + 12 + 12 * v + 4 * d, (float)s->xyz[3 * (size_t)s->tri[3 * (size_t)t + v] + d], 0);
      if (lm_host_big_endian()) a = (uint16_t)((a >> 8) | (a << 8));
      memcpy(r + 48, &a, 2);
    }
    fwrite(rec, 50, (size_t)(t1 - t0), fp);
  }
  PetscCall(PetscFree(rec));
  PetscFunctionReturn(0);
}

static PetscErrorCode write_ascii(FILE *fp, const char *path, LmSurface s)
{
  LmInt *tags, nt = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &tags));
  if (s->ntri) PetscCall(PetscArraycpy(tags, s->tag, s->ntri));
  PetscCall(LmSortInt(s->ntri, tags));
  for (LmInt i = 0; i < s->ntri; i++)
    if (!nt || tags[nt - 1] != tags[i]) tags[nt++] = tags[i];
  if (!nt) tags[nt++] = 0;
  for (LmInt k = 0; k < nt; k++) {
    char nm[LM_TAG_NAME_LEN];
    LmIoTagName(&s->tags, tags[k], nm, sizeof(nm));
    /* a name that would not map back to this tag when read: use the canonical tag_N/standard name */
    if (strchr(nm, ' ') || (LmIoStandardTagFromName(nm) >= 0 && LmIoStandardTagFromName(nm) != tags[k])) LmIoTagName(NULL, tags[k], nm, sizeof(nm));
    if (nt == 1 && tags[k] >= LM_IO_TAG_CUSTOM0) LmIoTagName(NULL, tags[k], nm, sizeof(nm)); /* single custom solid */
    fprintf(fp, "solid %s\n", nm);
    for (LmInt t = 0; t < s->ntri; t++) {
      double n[3];
      if (s->tag[t] != tags[k]) continue;
      normal_of(s, t, n);
      fprintf(fp, "  facet normal %.9g %.9g %.9g\n    outer loop\n", n[0], n[1], n[2]);
      for (int v = 0; v < 3; v++) {
        const double *x = &s->xyz[3 * (size_t)s->tri[3 * (size_t)t + v]];
        fprintf(fp, "      vertex %.17g %.17g %.17g\n", x[0], x[1], x[2]);
      }
      fprintf(fp, "    endloop\n  endfacet\n");
    }
    fprintf(fp, "endsolid %s\n", nm);
    PetscCall(LmIoCheckWrite(fp, path));
  }
  PetscCall(PetscFree(tags));
  PetscFunctionReturn(0);
}

static PetscErrorCode stl_body(FILE *fp, const char *path, void *ctx)
{
  StlCtx *c = (StlCtx *)ctx;

  PetscFunctionBegin;
  if (c->ascii) PetscCall(write_ascii(fp, path, c->s));
  else PetscCall(write_binary(fp, path, c->s));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceWriteSTL(LmSurface s, const char *path, PetscBool ascii)
{
  StlCtx c = {s, ascii};

  PetscFunctionBegin;
  PetscCall(LmSurfaceCheck(s));
  PetscCall(LmIoWriteAtomic(path, ascii ? "w" : "wb", stl_body, &c));
  PetscFunctionReturn(0);
}
