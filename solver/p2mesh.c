/* The P2 mesh: edges (mid-edge nodes), boundary faces with their tetrahedra, node-to-element adjacency.
 * Edges are found by sorting the 6 edges of every tet by (min, max) vertex key; boundary faces by sorting
 * the 4 faces of every tet, a face met once being on the boundary.  Every boundary face must carry a tag. */
#include "nsimpl.h"
#include <stdlib.h>
#include <string.h>

typedef struct {
  uint64_t key;
  LmInt    id;
} KeyId;

static int cmp_keyid(const void *a, const void *b)
{
  const KeyId *x = a, *y = b;
  return x->key < y->key ? -1 : (x->key > y->key ? 1 : (x->id < y->id ? -1 : x->id > y->id));
}

typedef struct {
  LmInt v[3];
  LmInt id; /* 4*tet + local face, or -1-btri */
} FaceKey;

static int cmp_face(const void *a, const void *b)
{
  const FaceKey *x = a, *y = b;
  for (int k = 0; k < 3; k++)
    if (x->v[k] != y->v[k]) return x->v[k] < y->v[k] ? -1 : 1;
  return x->id < y->id ? -1 : x->id > y->id;
}

static void sort3(LmInt v[3])
{
  LmInt t;
  if (v[0] > v[1]) { t = v[0]; v[0] = v[1]; v[1] = t; }
  if (v[1] > v[2]) { t = v[1]; v[1] = v[2]; v[2] = t; }
  if (v[0] > v[1]) { t = v[0]; v[0] = v[1]; v[1] = t; }
}

static uint64_t edge_key(LmInt a, LmInt b)
{
  if (a > b) { LmInt t = a; a = b; b = t; }
  return ((uint64_t)(uint32_t)a << 32) | (uint32_t)b;
}

static LmInt find_edge(const uint64_t *ekey, LmInt ne, uint64_t k)
{
  LmInt lo = 0, hi = ne - 1;
  while (lo <= hi) {
    LmInt mid = lo + (hi - lo) / 2;
    if (ekey[mid] == k) return mid;
    if (ekey[mid] < k) lo = mid + 1;
    else hi = mid - 1;
  }
  return -1;
}

PetscErrorCode LmP2MeshBuild(LmVolume v, double unit, LmP2Mesh *m)
{
  KeyId    *ek;
  uint64_t *ekey;
  FaceKey  *fk;
  LmInt     ne = 0, nfk;
  const int tetface[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

  PetscFunctionBegin;
  PetscCall(PetscMemzero(m, sizeof(*m)));
  PetscCall(LmVolumeCheck(v));
  PetscCheck(v->nprism == 0, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: %d prisms; the P2-P1 solver needs tetrahedra (mesh without -bl_keep_prisms)", v->name, (int)v->nprism);
  PetscCheck(v->ntet > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no tetrahedra", v->name);
  PetscCheck(v->nbtri > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: no tagged boundary triangles", v->name);
  PetscCheck(unit > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "mesh unit %g must be positive", unit);
  m->nv   = v->np;
  m->ntet = v->ntet;
  PetscCall(PetscMalloc1(4 * (size_t)m->ntet, &m->tv));
  PetscCall(PetscArraycpy(m->tv, v->tet, 4 * (size_t)m->ntet));
  /* volumes */
  {
    double vmax = 0;
    for (LmInt t = 0; t < m->ntet; t++) {
      double X[4][3], g[4][3];
      for (int k = 0; k < 4; k++)
        for (int d = 0; d < 3; d++) X[k][d] = v->xyz[3 * m->tv[4 * t + k] + d];
      vmax = PetscMax(vmax, PetscAbsReal(LmTetGeometry(X, g)));
    }
    for (LmInt t = 0; t < m->ntet; t++) {
      double X[4][3], g[4][3], det;
      for (int k = 0; k < 4; k++)
        for (int d = 0; d < 3; d++) X[k][d] = v->xyz[3 * m->tv[4 * t + k] + d];
      det = LmTetGeometry(X, g);
      PetscCheck(PetscAbsReal(det) > 1e-14 * vmax && PetscIsNormalReal(det), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: tetrahedron %d is degenerate (6*volume %g)", v->name, (int)t, det);
    }
  }
  /* edges */
  PetscCall(PetscMalloc1(6 * (size_t)m->ntet, &ek));
  for (LmInt t = 0; t < m->ntet; t++)
    for (int k = 0; k < 6; k++) {
      ek[6 * t + k].key = edge_key(m->tv[4 * t + LmTetEdge[k][0]], m->tv[4 * t + LmTetEdge[k][1]]);
      ek[6 * t + k].id  = 6 * t + k;
    }
  qsort(ek, 6 * (size_t)m->ntet, sizeof(KeyId), cmp_keyid);
  PetscCall(PetscMalloc1(6 * (size_t)m->ntet, &m->te));
  PetscCall(PetscMalloc1(6 * (size_t)m->ntet, &ekey));
  for (size_t i = 0; i < 6 * (size_t)m->ntet; i++) {
    if (i == 0 || ek[i].key != ek[i - 1].key) ekey[ne++] = ek[i].key;
    m->te[ek[i].id] = ne - 1;
  }
  PetscCall(PetscFree(ek));
  m->ne = ne;
  PetscCall(PetscMalloc1(2 * (size_t)ne, &m->ev));
  for (LmInt e = 0; e < ne; e++) {
    m->ev[2 * e]     = (LmInt)(ekey[e] >> 32);
    m->ev[2 * e + 1] = (LmInt)(ekey[e] & 0xffffffffu);
  }
  /* coordinates */
  PetscCall(PetscMalloc1(3 * (size_t)(m->nv + ne), &m->x));
  for (LmInt i = 0; i < 3 * m->nv; i++) m->x[i] = unit * v->xyz[i];
  for (LmInt e = 0; e < ne; e++)
    for (int d = 0; d < 3; d++) m->x[3 * (m->nv + e) + d] = 0.5 * (m->x[3 * m->ev[2 * e] + d] + m->x[3 * m->ev[2 * e + 1] + d]);
  /* boundary faces: tet faces met once must match the boundary triangles one to one */
  nfk = 4 * m->ntet + v->nbtri;
  PetscCall(PetscMalloc1((size_t)nfk, &fk));
  for (LmInt t = 0; t < m->ntet; t++)
    for (int f = 0; f < 4; f++) {
      FaceKey *F = &fk[4 * t + f];
      for (int k = 0; k < 3; k++) F->v[k] = m->tv[4 * t + tetface[f][k]];
      sort3(F->v);
      F->id = 4 * t + f;
    }
  for (LmInt b = 0; b < v->nbtri; b++) {
    FaceKey *F = &fk[4 * m->ntet + b];
    for (int k = 0; k < 3; k++) F->v[k] = v->btri[3 * b + k];
    sort3(F->v);
    F->id = -1 - b;
  }
  qsort(fk, (size_t)nfk, sizeof(FaceKey), cmp_face);
  m->nbf = v->nbtri;
  PetscCall(PetscMalloc1(3 * (size_t)m->nbf, &m->bf));
  PetscCall(PetscMalloc1(3 * (size_t)m->nbf, &m->bfe));
  PetscCall(PetscMalloc1((size_t)m->nbf, &m->bftag));
  PetscCall(PetscMalloc1((size_t)m->nbf, &m->bftet));
  PetscCall(PetscMalloc1((size_t)m->nbf, &m->bfkind));
  for (LmInt b = 0; b < m->nbf; b++) m->bftet[b] = -1;
  for (LmInt i = 0; i < nfk;) {
    LmInt j = i, nb = 0, nt = 0, bid = -1, tid = -1;
    while (j < nfk && !memcmp(fk[j].v, fk[i].v, sizeof(fk[i].v))) {
      if (fk[j].id < 0) { nb++; bid = -1 - fk[j].id; }
      else { nt++; tid = fk[j].id; }
      j++;
    }
    PetscCheck(nt <= 2 && nt >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: face (%d %d %d) is shared by %d tetrahedra", v->name, (int)fk[i].v[0], (int)fk[i].v[1], (int)fk[i].v[2], (int)nt);
    PetscCheck(!(nt == 1 && nb == 0), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: boundary face (%d %d %d) of tetrahedron %d has no tagged boundary triangle", v->name, (int)fk[i].v[0], (int)fk[i].v[1], (int)fk[i].v[2], (int)(tid / 4));
    PetscCheck(nb <= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: boundary triangle %d is duplicated", v->name, (int)bid);
    PetscCheck(!(nb == 1 && nt == 2), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: boundary triangle %d is an interior face (internal walls are not supported)", v->name, (int)bid);
    if (nb == 1) m->bftet[bid] = tid / 4;
    i = j;
  }
  PetscCall(PetscFree(fk));
  PetscCall(LmTagTableCopy(&v->face_tags, &m->tags));
  for (LmInt b = 0; b < m->nbf; b++) {
    const LmInt *t = &v->btri[3 * b];
    const char  *name;
    PetscCheck(m->bftet[b] >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: boundary triangle %d (%d %d %d) is not a face of any tetrahedron", v->name, (int)b, (int)t[0], (int)t[1], (int)t[2]);
    for (int k = 0; k < 3; k++) {
      m->bf[3 * b + k]  = t[k];
      m->bfe[3 * b + k] = find_edge(ekey, ne, edge_key(t[LmTriEdge[k][0]], t[LmTriEdge[k][1]]));
    }
    m->bftag[b] = v->btri_tag[b];
    name        = LmTagTableName(&m->tags, m->bftag[b]);
    if (!name) {
      PetscCall(LmTagTableSetStandard(&m->tags, m->bftag[b]));
      name = LmTagTableName(&m->tags, m->bftag[b]);
    }
    PetscCheck(name, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: boundary triangle %d has tag %d without a name", v->name, (int)b, (int)m->bftag[b]);
    m->bfkind[b] = !strncmp(name, "inlet", 5) ? 'i' : (!strncmp(name, "outlet", 6) ? 'o' : 'w');
  }
  PetscCall(PetscFree(ekey));
  /* node -> tets */
  {
    const LmInt nn = m->nv + m->ne;
    LmInt      *cnt;
    PetscCall(PetscCalloc1((size_t)nn + 1, &m->n2t_off));
    PetscCall(PetscMalloc1(10 * (size_t)m->ntet, &m->n2t));
    for (LmInt t = 0; t < m->ntet; t++) {
      LmInt nodes[10];
      LmP2TetNodes(m, t, nodes);
      for (int k = 0; k < 10; k++) m->n2t_off[nodes[k] + 1]++;
    }
    for (LmInt i = 0; i < nn; i++) m->n2t_off[i + 1] += m->n2t_off[i];
    PetscCall(PetscCalloc1((size_t)nn, &cnt));
    for (LmInt t = 0; t < m->ntet; t++) {
      LmInt nodes[10];
      LmP2TetNodes(m, t, nodes);
      for (int k = 0; k < 10; k++) m->n2t[m->n2t_off[nodes[k]] + cnt[nodes[k]]++] = t;
    }
    PetscCall(PetscFree(cnt));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmP2MeshDestroy(LmP2Mesh *m)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(m->x));
  PetscCall(PetscFree(m->tv));
  PetscCall(PetscFree(m->te));
  PetscCall(PetscFree(m->ev));
  PetscCall(PetscFree(m->bf));
  PetscCall(PetscFree(m->bfe));
  PetscCall(PetscFree(m->bftag));
  PetscCall(PetscFree(m->bftet));
  PetscCall(PetscFree(m->bfkind));
  PetscCall(PetscFree(m->n2t_off));
  PetscCall(PetscFree(m->n2t));
  PetscCall(PetscFree(m->curved));
  PetscCall(LmTagTableClear(&m->tags));
  PetscFunctionReturn(0);
}
