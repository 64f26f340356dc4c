/* Private helpers shared by lumen's readers and writers (not part of the public API; see lmio.h). */
#ifndef LUMEN_IO_PRIVATE_H
#define LUMEN_IO_PRIVATE_H

#include "lmio.h"
#include <stdint.h>
#include <string.h>
#include <strings.h>

/* Error code of the volume readers when a file holds no tetrahedra or prisms (LmMeshRead then reads
   it as a surface). */
#define LM_IO_ERR_NOT_VOLUME PETSC_ERR_ARG_NOTSAMETYPE

/* LmIoReadFile - the whole file in one buffer (NUL-terminated, *len bytes without the NUL).
   Errors name the file (missing, unreadable, a folder).  Caller frees *buf with PetscFree. */
PETSC_INTERN PetscErrorCode LmIoReadFile(const char *path, char **buf, size_t *len);

/* LmIoWriteAtomic - open a temporary file beside path, run body(fp, ctx), commit on success;
   on any error remove the temporary file and return the error (nothing is left behind). */
typedef PetscErrorCode (*LmIoWriteBody)(FILE *fp, const char *path, void *ctx);
PETSC_INTERN PetscErrorCode LmIoWriteAtomic(const char *path, const char *mode, LmIoWriteBody body, void *ctx);

/* LmIoCheckWrite - error naming path when the stream has failed (disk full, I/O error). */
PETSC_INTERN PetscErrorCode LmIoCheckWrite(FILE *fp, const char *path);

/* Little- and big-endian loads/stores (unaligned safe). */
static inline int lm_host_big_endian(void)
{
  const uint16_t one = 1;
  unsigned char  c;
  memcpy(&c, &one, 1);
  return c == 0;
}
static inline uint32_t lm_bswap32(uint32_t v) { return (v >> 24) | ((v >> 8) & 0xff00u) | ((v << 8) & 0xff0000u) | (v << 24); }
static inline uint64_t lm_bswap64(uint64_t v) { return ((uint64_t)lm_bswap32((uint32_t)v) << 32) | lm_bswap32((uint32_t)(v >> 32)); }
static inline uint32_t lm_ld_u32(const void *p, int big)
{
  uint32_t v;
  memcpy(&v, p, 4);
  return big != lm_host_big_endian() ? lm_bswap32(v) : v;
}
static inline uint64_t lm_ld_u64(const void *p, int big)
{
  uint64_t v;
  memcpy(&v, p, 8);
  return big != lm_host_big_endian() ? lm_bswap64(v) : v;
}
static inline float lm_ld_f32(const void *p, int big)
{
  uint32_t u = lm_ld_u32(p, big);
  float    f;
  memcpy(&f, &u, 4);
  return f;
}
static inline double lm_ld_f64(const void *p, int big)
{
  uint64_t u = lm_ld_u64(p, big);
  double   d;
  memcpy(&d, &u, 8);
  return d;
}
static inline void lm_st_u32(void *p, uint32_t v, int big)
{
  if (big != lm_host_big_endian()) v = lm_bswap32(v);
  memcpy(p, &v, 4);
}
static inline void lm_st_f32(void *p, float f, int big)
{
  uint32_t u;
  memcpy(&u, &f, 4);
  lm_st_u32(p, u, big);
}

/* 64-bit finaliser of MurmurHash3 (a bijective mix), for hash tables. */
PETSC_INTERN uint64_t LmIoMix64(uint64_t h);

/* LmIoMapFile - map a whole file read-only (falls back to reading it); *len its size.  Not
   NUL-terminated: use LmIoReadFile for text.  Release with LmIoUnmapFile(buf, len, mapped). */
PETSC_INTERN PetscErrorCode LmIoMapFile(const char *path, char **buf, size_t *len, PetscBool *mapped);
PETSC_INTERN PetscErrorCode LmIoUnmapFile(char *buf, size_t len, PetscBool mapped);

/* A small text tokenizer over a NUL-terminated buffer, tracking the line for messages. */
typedef struct {
  const char *p, *end;
  const char *path;
  long        line;
} LmTok;
static inline void lm_tok_init(LmTok *t, const char *buf, size_t len, const char *path)
{
  t->p    = buf;
  t->end  = buf + len;
  t->path = path;
  t->line = 1;
}
/* skip blanks and newlines (counting lines); return 1 if a token follows */
static inline int lm_tok_skip(LmTok *t)
{
  while (t->p < t->end) {
    char c = *t->p;
    if (c == '\n') t->line++;
    else if (c != ' ' && c != '\t' && c != '\r' && c != '\f' && c != '\v') return 1;
    t->p++;
  }
  return 0;
}
/* skip blanks on the current line only; return 1 if a token follows on this line */
static inline int lm_tok_skip_line_blanks(LmTok *t)
{
  while (t->p < t->end && (*t->p == ' ' || *t->p == '\t' || *t->p == '\r')) t->p++;
  return t->p < t->end && *t->p != '\n';
}
/* next word into w (truncated to n-1 chars); returns 0 at end of input */
PETSC_INTERN int            lm_tok_word(LmTok *t, char *w, size_t n);
/* rest of the current line (trimmed) into w */
PETSC_INTERN void           lm_tok_rest_of_line(LmTok *t, char *w, size_t n);
/* next number; error naming file and line when missing, malformed, NaN or Inf (what = what it is) */
PETSC_INTERN PetscErrorCode lm_tok_double(LmTok *t, const char *what, double *x);
/* next integer in [lo, hi] */
PETSC_INTERN PetscErrorCode lm_tok_long(LmTok *t, const char *what, long lo, long hi, long *x);
/* expect keyword kw (case-insensitive) */
PETSC_INTERN PetscErrorCode lm_tok_expect(LmTok *t, const char *kw);

/* Tag helpers: number for a name by lumen's convention (wall 1, inlet 2, outlet_k 2+k, tag_N N,
   untagged 0), or -1 when the name is not a standard one. */
PETSC_INTERN LmInt LmIoStandardTagFromName(const char *name);
/* Tags for named groups (STL solids, OBJ groups): standard names map to their numbers, "" to 0, a
   lone non-standard name to 0, other names to LM_IO_TAG_CUSTOM0... (equal names share a tag).
   Output gtag[ngroups]; names are added to tags. */
PETSC_INTERN PetscErrorCode LmIoGroupTags(int ngroups, const char (*names)[LM_TAG_NAME_LEN], LmInt *gtag, LmTagTable *tags);
/* Name of tag id (table name, standard name, or "tag_N"; "untagged" for 0) into buf. */
PETSC_INTERN void LmIoTagName(const LmTagTable *t, LmInt id, char *buf, size_t n);

/* Format readers/writers (one file each). */
PETSC_INTERN PetscErrorCode LmSurfaceReadSTL(const char *path, LmSurface *s);
PETSC_INTERN PetscErrorCode LmSurfaceWriteSTL(LmSurface s, const char *path, PetscBool ascii);
PETSC_INTERN PetscErrorCode LmSurfaceReadMSH(const char *path, LmSurface *s);
PETSC_INTERN PetscErrorCode LmVolumeReadMSH(const char *path, LmVolume *v);
PETSC_INTERN PetscErrorCode LmSurfaceWriteMSH(LmSurface s, const char *path, PetscBool binary);
PETSC_INTERN PetscErrorCode LmVolumeWriteMSH(LmVolume v, const char *path, PetscBool binary);
PETSC_INTERN PetscErrorCode LmSurfaceReadOBJ(const char *path, LmSurface *s);
PETSC_INTERN PetscErrorCode LmSurfaceWriteOBJ(LmSurface s, const char *path);
PETSC_INTERN PetscErrorCode LmSurfaceReadPLY(const char *path, LmSurface *s);
PETSC_INTERN PetscErrorCode LmSurfaceWritePLY(LmSurface s, const char *path, PetscBool ascii);
PETSC_INTERN PetscErrorCode LmSurfaceWriteVTKXML(LmSurface s, const char *path, PetscInt nfields, const LmField *fields);
PETSC_INTERN PetscErrorCode LmSurfaceReadVTK(const char *path, LmSurface *s);
PETSC_INTERN PetscErrorCode LmVolumeReadVTK(const char *path, LmVolume *v);
PETSC_INTERN PetscErrorCode LmSurfaceReadMedit(const char *path, LmSurface *s);
PETSC_INTERN PetscErrorCode LmVolumeReadMedit(const char *path, LmVolume *v);
PETSC_INTERN PetscErrorCode LmSurfaceWriteMedit(LmSurface s, const char *path);
PETSC_INTERN PetscErrorCode LmVolumeWriteMedit(LmVolume v, const char *path);

#endif
