/* Shared reader helpers: a line-counting tokenizer with checked numbers, and lumen's tag naming. */
#include "iopriv.h"
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>

int lm_tok_word(LmTok *t, char *w, size_t n)
{
  size_t k = 0;

  if (!lm_tok_skip(t)) {
    if (n) w[0] = 0;
    return 0;
  }
  while (t->p < t->end && !isspace((unsigned char)*t->p)) {
    if (k + 1 < n) w[k++] = *t->p;
    t->p++;
  }
  if (n) w[k] = 0;
  return 1;
}

void lm_tok_rest_of_line(LmTok *t, char *w, size_t n)
{
  size_t k = 0;

  lm_tok_skip_line_blanks(t);
  while (t->p < t->end && *t->p != '\n') {
    if (k + 1 < n) w[k++] = *t->p;
    t->p++;
  }
  while (k > 0 && isspace((unsigned char)w[k - 1])) k--;
  if (n) w[k] = 0;
}

/* the token at p (up to 20 characters, up to whitespace) for messages */
static const char *tokstr(const LmTok *t, char buf[24])
{
  int j = 0;
  for (const char *q = t->p; j < 20 && q < t->end && !isspace((unsigned char)*q); q++) buf[j++] = *q;
  buf[j] = 0;
  return buf;
}

PetscErrorCode lm_tok_double(LmTok *t, const char *what, double *x)
{
  char *e, tb[24];

  PetscFunctionBegin;
  PetscCheck(lm_tok_skip(t), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: file ends where %s was expected (truncated?)", t->path, t->line, what);
  errno = 0;
  *x    = strtod(t->p, &e);
  PetscCheck(e != t->p, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s expected, found \"%s\"", t->path, t->line, what, tokstr(t, tb));
  PetscCheck(isfinite(*x), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s is not finite (%s)", t->path, t->line, what, tokstr(t, tb));
  PetscCheck(e >= t->end || isspace((unsigned char)*e), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: malformed %s \"%s\"", t->path, t->line, what, tokstr(t, tb));
  t->p = e;
  PetscFunctionReturn(0);
}

PetscErrorCode lm_tok_long(LmTok *t, const char *what, long lo, long hi, long *x)
{
  char *e, tb[24];

  PetscFunctionBegin;
  PetscCheck(lm_tok_skip(t), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: file ends where %s was expected (truncated?)", t->path, t->line, what);
  errno = 0;
  *x    = strtol(t->p, &e, 10);
  PetscCheck(e != t->p && (e >= t->end || isspace((unsigned char)*e)), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: integer %s expected, found \"%s\"", t->path, t->line, what, tokstr(t, tb));
  PetscCheck(errno != ERANGE && *x >= lo && *x <= hi, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: %s %s out of range [%ld, %ld]", t->path, t->line, what, tokstr(t, tb), lo, hi);
  t->p = e;
  PetscFunctionReturn(0);
}

PetscErrorCode lm_tok_expect(LmTok *t, const char *kw)
{
  char w[64];

  PetscFunctionBegin;
  PetscCheck(lm_tok_word(t, w, sizeof(w)), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: file ends where \"%s\" was expected (truncated?)", t->path, t->line, kw);
  PetscCheck(!strcasecmp(w, kw), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: line %ld: \"%s\" expected, found \"%s\"", t->path, t->line, kw, w);
  PetscFunctionReturn(0);
}

LmInt LmIoStandardTagFromName(const char *name)
{
  char *e;
  long  k;

  if (!strcmp(name, "wall")) return LM_TAG_WALL;
  if (!strcmp(name, "inlet")) return LM_TAG_INLET;
  if (!strcmp(name, "untagged")) return LM_TAG_NONE;
  if (!strncmp(name, "outlet_", 7) && name[7] >= '0' && name[7] <= '9') {
    k = strtol(name + 7, &e, 10);
    if (!*e && k >= 1 && k < 100000) return (LmInt)(LM_TAG_OUTLET0 + k);
  }
  if (!strncmp(name, "tag_", 4) && name[4] >= '0' && name[4] <= '9') {
    k = strtol(name + 4, &e, 10);
    if (!*e && k >= 1 && k < LM_INT_MAX) return (LmInt)k;
  }
  return -1;
}

void LmIoTagName(const LmTagTable *t, LmInt id, char *buf, size_t n)
{
  const char *nm = t ? LmTagTableName(t, id) : NULL;

  if (nm) snprintf(buf, n, "%s", nm);
  else if (id == LM_TAG_NONE) snprintf(buf, n, "untagged");
  else if (id == LM_TAG_WALL) snprintf(buf, n, "wall");
  else if (id == LM_TAG_INLET) snprintf(buf, n, "inlet");
  else if (id > LM_TAG_OUTLET0 && id < LM_IO_TAG_CUSTOM0) snprintf(buf, n, "outlet_%d", (int)(id - LM_TAG_OUTLET0));
  else snprintf(buf, n, "tag_%d", (int)id);
}

/* ---- exact duplicate merge ----------------------------------------------------------------- */
static inline uint64_t mix64(uint64_t h)
{
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdULL;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ULL;
  h ^= h >> 33;
  return h;
}

uint64_t LmIoMix64(uint64_t h) { return mix64(h); }

/* Same for doubles (slots hold indices; keys are compared in xyz). */
static inline void dkey(const double *v, uint64_t k[3])
{
  for (int d = 0; d < 3; d++) {
    double x = v[d] == 0.0 ? 0.0 : v[d];
    memcpy(&k[d], &x, 8);
  }
}

PetscErrorCode LmMergeExactPoints(LmInt n, double *xyz, LmInt *map, LmInt *nunique)
{
  size_t cap = 64, mask;
  LmInt *tab, nu = 0;

  PetscFunctionBegin;
  PetscCheck(n >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "negative point count %d", (int)n);
  while (cap < 2 * (size_t)n + 1) cap <<= 1;
  mask = cap - 1;
  PetscCall(PetscMalloc1(cap, &tab));
  for (size_t i = 0; i < cap; i++) tab[i] = -1;
  for (LmInt i = 0; i < n; i++) {
    uint64_t k[3], h;
    size_t   j;
    dkey(&xyz[3 * (size_t)i], k);
    h = mix64(k[0] * 0x9E3779B97F4A7C15ULL ^ mix64(k[1] + 0x632BE59BD9B4E019ULL) ^ (k[2] * 0xC2B2AE3D27D4EB4FULL));
    for (j = h & mask;; j = (j + 1) & mask) {
      LmInt u = tab[j];
      if (u < 0) {
        tab[j] = nu;
        if (nu != i)
          for (int d = 0; d < 3; d++) xyz[3 * (size_t)nu + d] = xyz[3 * (size_t)i + d];
        map[i] = nu++;
        break;
      }
      if (xyz[3 * (size_t)u] == xyz[3 * (size_t)i] && xyz[3 * (size_t)u + 1] == xyz[3 * (size_t)i + 1] && xyz[3 * (size_t)u + 2] == xyz[3 * (size_t)i + 2]) {
        map[i] = u;
        break;
      }
    }
  }
  PetscCall(PetscFree(tab));
  *nunique = nu;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceMergeExactPoints(LmSurface s, LmInt *nmerged)
{
  LmInt *map, nu;

  PetscFunctionBegin;
  for (size_t i = 0; i < 3 * (size_t)s->np; i++) PetscCheck(isfinite(s->xyz[i]), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: point %zu has a non-finite coordinate", s->name[0] ? s->name : "surface", i / 3);
  PetscCall(PetscMalloc1((size_t)s->np + 1, &map));
  PetscCall(LmMergeExactPoints(s->np, s->xyz, map, &nu));
  for (size_t k = 0; k < 3 * (size_t)s->ntri; k++) s->tri[k] = map[s->tri[k]];
  if (nmerged) *nmerged = s->np - nu;
  s->np = nu;
  PetscCall(PetscFree(map));
  PetscCall(LmSurfaceInvalidate(s));
  PetscFunctionReturn(0);
}

PetscErrorCode LmIoGroupTags(int ngroups, const char (*names)[LM_TAG_NAME_LEN], LmInt *gtag, LmTagTable *tags)
{
  LmInt next = LM_IO_TAG_CUSTOM0;
  int   nnamed = 0;

  PetscFunctionBegin;
  for (int k = 0; k < ngroups; k++) nnamed += names[k][0] != 0;
  for (int k = 0; k < ngroups; k++) {
    LmInt tag = names[k][0] ? LmIoStandardTagFromName(names[k]) : LM_TAG_NONE;
    if (tag < 0 && nnamed > 1) {
      tag = LmTagTableFind(tags, names[k]);
      if (tag < 0) {
        tag = next++;
        PetscCall(LmTagTableSet(tags, tag, names[k]));
      }
    }
    if (tag < 0) tag = LM_TAG_NONE;
    if (tag > 0 && !LmTagTableName(tags, tag)) PetscCall(LmTagTableSet(tags, tag, names[k]));
    gtag[k] = tag;
  }
  PetscFunctionReturn(0);
}
