/* LmVolume: tetrahedra, prisms and tagged boundary faces. */
#include "lmmesh.h"
#include <math.h>

PetscErrorCode LmVolumeCreate(LmVolume *v)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(v));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeDestroy(LmVolume *v)
{
  PetscFunctionBegin;
  if (!*v) PetscFunctionReturn(0);
  PetscCall(PetscFree((*v)->xyz));
  PetscCall(PetscFree((*v)->tet));
  PetscCall(PetscFree((*v)->tet_region));
  PetscCall(PetscFree((*v)->prism));
  PetscCall(PetscFree((*v)->prism_region));
  PetscCall(PetscFree((*v)->btri));
  PetscCall(PetscFree((*v)->btri_tag));
  PetscCall(PetscFree((*v)->bquad));
  PetscCall(PetscFree((*v)->bquad_tag));
  PetscCall(LmTagTableClear(&(*v)->face_tags));
  PetscCall(LmTagTableClear(&(*v)->region_tags));
  PetscCall(PetscFree(*v));
  PetscFunctionReturn(0);
}

/* grow an array of n items of width w (entries) with companion tag array */
static PetscErrorCode grow_cells(LmInt n, LmInt *cap, LmInt newcap, int w, LmInt **cells, LmInt **tags)
{
  LmInt *c, *t;

  PetscFunctionBegin;
  if (newcap <= *cap) PetscFunctionReturn(0);
  PetscCall(PetscMalloc1((size_t)w * newcap, &c));
  if (n) PetscCall(PetscArraycpy(c, *cells, (size_t)w * n));
  PetscCall(PetscFree(*cells));
  *cells = c;
  if (tags) {
    PetscCall(PetscMalloc1((size_t)newcap, &t));
    if (n) PetscCall(PetscArraycpy(t, *tags, (size_t)n));
    PetscCall(PetscFree(*tags));
    *tags = t;
  }
  *cap = newcap;
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeReserve(LmVolume v, LmInt np, LmInt ntet, LmInt nprism, LmInt nbtri, LmInt nbquad)
{
  PetscFunctionBegin;
  if (np > v->pcap) {
    double *x;
    PetscCall(PetscMalloc1(3 * (size_t)np, &x));
    if (v->np) PetscCall(PetscArraycpy(x, v->xyz, 3 * (size_t)v->np));
    PetscCall(PetscFree(v->xyz));
    v->xyz  = x;
    v->pcap = np;
  }
  PetscCall(grow_cells(v->ntet, &v->tetcap, ntet, 4, &v->tet, &v->tet_region));
  PetscCall(grow_cells(v->nprism, &v->prismcap, nprism, 6, &v->prism, &v->prism_region));
  PetscCall(grow_cells(v->nbtri, &v->btricap, nbtri, 3, &v->btri, &v->btri_tag));
  PetscCall(grow_cells(v->nbquad, &v->bquadcap, nbquad, 4, &v->bquad, &v->bquad_tag));
  PetscFunctionReturn(0);
}

static LmInt grow(LmInt n) { return n < 16 ? 16 : (n > LM_INT_MAX / 2 ? LM_INT_MAX : 2 * n); }

PetscErrorCode LmVolumeAddPoint(LmVolume v, const double x[3], LmInt *id)
{
  PetscFunctionBegin;
  if (v->np == v->pcap) PetscCall(LmVolumeReserve(v, grow(v->pcap), 0, 0, 0, 0));
  PetscCall(PetscArraycpy(&v->xyz[3 * (size_t)v->np], x, 3));
  if (id) *id = v->np;
  v->np++;
  PetscFunctionReturn(0);
}

#define LM_ADD_CELL(N, CAP, W, CELLS, TAGS) \
  do { \
    if (v->N == v->CAP) PetscCall(grow_cells(v->N, &v->CAP, grow(v->CAP), W, &v->CELLS, &v->TAGS)); \
    for (int k = 0; k < W; k++) v->CELLS[(size_t)W * v->N + k] = c[k]; \
    v->TAGS[v->N] = tag; \
    if (id) *id = v->N; \
    v->N++; \
  } while (0)

PetscErrorCode LmVolumeAddTet(LmVolume v, const LmInt c[4], LmInt tag, LmInt *id)
{
  PetscFunctionBegin;
  LM_ADD_CELL(ntet, tetcap, 4, tet, tet_region);
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeAddPrism(LmVolume v, const LmInt c[6], LmInt tag, LmInt *id)
{
  PetscFunctionBegin;
  LM_ADD_CELL(nprism, prismcap, 6, prism, prism_region);
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeAddBoundaryTri(LmVolume v, const LmInt c[3], LmInt tag, LmInt *id)
{
  PetscFunctionBegin;
  LM_ADD_CELL(nbtri, btricap, 3, btri, btri_tag);
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeAddBoundaryQuad(LmVolume v, const LmInt c[4], LmInt tag, LmInt *id)
{
  PetscFunctionBegin;
  LM_ADD_CELL(nbquad, bquadcap, 4, bquad, bquad_tag);
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeDuplicate(LmVolume v, LmVolume *copy)
{
  LmVolume c;

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(&c));
  PetscCall(LmVolumeReserve(c, v->np, v->ntet, v->nprism, v->nbtri, v->nbquad));
  c->np     = v->np;
  c->ntet   = v->ntet;
  c->nprism = v->nprism;
  c->nbtri  = v->nbtri;
  c->nbquad = v->nbquad;
  if (v->np) PetscCall(PetscArraycpy(c->xyz, v->xyz, 3 * (size_t)v->np));
  if (v->ntet) PetscCall(PetscArraycpy(c->tet, v->tet, 4 * (size_t)v->ntet));
  if (v->ntet) PetscCall(PetscArraycpy(c->tet_region, v->tet_region, (size_t)v->ntet));
  if (v->nprism) PetscCall(PetscArraycpy(c->prism, v->prism, 6 * (size_t)v->nprism));
  if (v->nprism) PetscCall(PetscArraycpy(c->prism_region, v->prism_region, (size_t)v->nprism));
  if (v->nbtri) PetscCall(PetscArraycpy(c->btri, v->btri, 3 * (size_t)v->nbtri));
  if (v->nbtri) PetscCall(PetscArraycpy(c->btri_tag, v->btri_tag, (size_t)v->nbtri));
  if (v->nbquad) PetscCall(PetscArraycpy(c->bquad, v->bquad, 4 * (size_t)v->nbquad));
  if (v->nbquad) PetscCall(PetscArraycpy(c->bquad_tag, v->bquad_tag, (size_t)v->nbquad));
  PetscCall(LmTagTableCopy(&v->face_tags, &c->face_tags));
  PetscCall(LmTagTableCopy(&v->region_tags, &c->region_tags));
  PetscCall(PetscStrncpy(c->name, v->name, sizeof(c->name)));
  *copy = c;
  PetscFunctionReturn(0);
}

static PetscErrorCode check_cells(const char *name, const char *kind, LmInt n, int w, const LmInt *c, LmInt np)
{
  PetscFunctionBegin;
  for (size_t k = 0; k < (size_t)w * n; k++)
    PetscCheck(c[k] >= 0 && c[k] < np, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s %zu refers to point %d, out of range [0,%d)", name, kind, k / w, (int)c[k], (int)np);
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeCheck(LmVolume v)
{
  const char *name = v->name[0] ? v->name : "volume";

  PetscFunctionBegin;
  for (size_t i = 0; i < 3 * (size_t)v->np; i++) PetscCheck(isfinite(v->xyz[i]), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: point %zu has a non-finite coordinate", name, i / 3);
  PetscCall(check_cells(name, "tetrahedron", v->ntet, 4, v->tet, v->np));
  PetscCall(check_cells(name, "prism", v->nprism, 6, v->prism, v->np));
  PetscCall(check_cells(name, "boundary triangle", v->nbtri, 3, v->btri, v->np));
  PetscCall(check_cells(name, "boundary quad", v->nbquad, 4, v->bquad, v->np));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeBoundarySurface(LmVolume v, LmSurface *s)
{
  LmSurface b;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCreate(&b));
  PetscCall(LmSurfaceSetSize(b, v->np, v->nbtri));
  if (v->np) PetscCall(PetscArraycpy(b->xyz, v->xyz, 3 * (size_t)v->np));
  if (v->nbtri) {
    PetscCall(PetscArraycpy(b->tri, v->btri, 3 * (size_t)v->nbtri));
    PetscCall(PetscArraycpy(b->tag, v->btri_tag, (size_t)v->nbtri));
  }
  PetscCall(LmTagTableCopy(&v->face_tags, &b->tags));
  PetscCall(PetscStrncpy(b->name, v->name, sizeof(b->name)));
  *s = b;
  PetscFunctionReturn(0);
}
