/* LmSurface: creation, growth, validation. */
#include "lmmesh.h"
#include <math.h>
#include <string.h>

PetscErrorCode LmSurfaceCreate(LmSurface *s)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(s));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceDestroy(LmSurface *s)
{
  PetscFunctionBegin;
  if (!*s) PetscFunctionReturn(0);
  PetscCall(PetscFree((*s)->xyz));
  PetscCall(PetscFree((*s)->tri));
  PetscCall(PetscFree((*s)->tag));
  PetscCall(PetscFree((*s)->nbr));
  PetscCall(LmTagTableClear(&(*s)->tags));
  PetscCall(PetscFree(*s));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceReserve(LmSurface s, LmInt np, LmInt ntri)
{
  PetscFunctionBegin;
  PetscCheck(np >= 0 && ntri >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "negative size");
  if (np > s->pcap) {
    double *x;
    PetscCall(PetscMalloc1(3 * (size_t)np, &x));
    if (s->np) PetscCall(PetscArraycpy(x, s->xyz, 3 * (size_t)s->np));
    PetscCall(PetscFree(s->xyz));
    s->xyz  = x;
    s->pcap = np;
  }
  if (ntri > s->tcap) {
    LmInt *t, *g;
    PetscCall(PetscMalloc1(3 * (size_t)ntri, &t));
    PetscCall(PetscMalloc1((size_t)ntri, &g));
    if (s->ntri) {
      PetscCall(PetscArraycpy(t, s->tri, 3 * (size_t)s->ntri));
      PetscCall(PetscArraycpy(g, s->tag, (size_t)s->ntri));
    }
    PetscCall(PetscFree(s->tri));
    PetscCall(PetscFree(s->tag));
    s->tri  = t;
    s->tag  = g;
    s->tcap = ntri;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceSetSize(LmSurface s, LmInt np, LmInt ntri)
{
  PetscFunctionBegin;
  PetscCall(LmSurfaceReserve(s, np, ntri));
  for (LmInt t = s->ntri; t < ntri; t++) s->tag[t] = 0;
  s->np   = np;
  s->ntri = ntri;
  PetscCall(LmSurfaceInvalidate(s));
  PetscFunctionReturn(0);
}

static LmInt grow(LmInt n) { return n < 16 ? 16 : (n > LM_INT_MAX / 2 ? LM_INT_MAX : 2 * n); }

PetscErrorCode LmSurfaceAddPoint(LmSurface s, const double x[3], LmInt *id)
{
  PetscFunctionBegin;
  if (s->np == s->pcap) PetscCall(LmSurfaceReserve(s, grow(s->pcap), s->tcap));
  PetscCall(PetscArraycpy(&s->xyz[3 * (size_t)s->np], x, 3));
  if (id) *id = s->np;
  s->np++;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceAddTriangle(LmSurface s, LmInt a, LmInt b, LmInt c, LmInt tag, LmInt *id)
{
  PetscFunctionBegin;
  if (s->ntri == s->tcap) PetscCall(LmSurfaceReserve(s, s->pcap, grow(s->tcap)));
  s->tri[3 * (size_t)s->ntri + 0] = a;
  s->tri[3 * (size_t)s->ntri + 1] = b;
  s->tri[3 * (size_t)s->ntri + 2] = c;
  s->tag[s->ntri]                 = tag;
  if (id) *id = s->ntri;
  s->ntri++;
  s->adjacency = PETSC_FALSE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceInvalidate(LmSurface s)
{
  PetscFunctionBegin;
  s->adjacency = PETSC_FALSE;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceDuplicate(LmSurface s, LmSurface *copy)
{
  LmSurface c;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(&c));
  PetscCall(LmSurfaceSetSize(c, s->np, s->ntri));
  if (s->np) PetscCall(PetscArraycpy(c->xyz, s->xyz, 3 * (size_t)s->np));
  if (s->ntri) {
    PetscCall(PetscArraycpy(c->tri, s->tri, 3 * (size_t)s->ntri));
    PetscCall(PetscArraycpy(c->tag, s->tag, (size_t)s->ntri));
  }
  PetscCall(LmTagTableCopy(&s->tags, &c->tags));
  PetscCall(PetscStrncpy(c->name, s->name, sizeof(c->name)));
  *copy = c;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceRemoveUnusedPoints(LmSurface s, LmInt *nremoved)
{
  LmInt *map, n = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1((size_t)s->np + 1, &map));
  for (LmInt i = 0; i < s->np; i++) map[i] = -1;
  for (size_t k = 0; k < 3 * (size_t)s->ntri; k++) map[s->tri[k]] = 0;
  for (LmInt i = 0; i < s->np; i++)
    if (map[i] == 0) {
      map[i] = n;
      if (n != i) PetscCall(PetscArraycpy(&s->xyz[3 * (size_t)n], &s->xyz[3 * (size_t)i], 3));
      n++;
    }
  for (size_t k = 0; k < 3 * (size_t)s->ntri; k++) s->tri[k] = map[s->tri[k]];
  if (nremoved) *nremoved = s->np - n;
  s->np = n;
  PetscCall(PetscFree(map));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceCheck(LmSurface s)
{
  PetscFunctionBegin;
  for (size_t i = 0; i < 3 * (size_t)s->np; i++)
    PetscCheck(isfinite(s->xyz[i]), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: point %zu has a non-finite coordinate", s->name[0] ? s->name : "surface", i / 3);
  for (size_t k = 0; k < 3 * (size_t)s->ntri; k++)
    PetscCheck(s->tri[k] >= 0 && s->tri[k] < s->np, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: triangle %zu refers to point %d, out of range [0,%d)", s->name[0] ? s->name : "surface", k / 3, (int)s->tri[k], (int)s->np);
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceBoundingBox(LmSurface s, double bbox[6], double *diag)
{
  PetscFunctionBegin;
  for (int d = 0; d < 3; d++) {
    bbox[d]     = PETSC_MAX_REAL;
    bbox[d + 3] = -PETSC_MAX_REAL;
  }
  for (LmInt i = 0; i < s->np; i++)
    for (int d = 0; d < 3; d++) {
      double x = s->xyz[3 * (size_t)i + d];
      if (x < bbox[d]) bbox[d] = x;
      if (x > bbox[d + 3]) bbox[d + 3] = x;
    }
  if (s->np == 0)
    for (int d = 0; d < 6; d++) bbox[d] = 0;
  if (diag) *diag = sqrt(PetscSqr(bbox[3] - bbox[0]) + PetscSqr(bbox[4] - bbox[1]) + PetscSqr(bbox[5] - bbox[2]));
  PetscFunctionReturn(0);
}
