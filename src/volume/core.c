/* Core fill: the region inside the innermost layer front and the inner cap parts, meshed by TetGen's
 * constrained Delaunay refinement (Si, ACM TOMS 41(2), 2015) with the boundary preserved (-Y), a
 * radius-edge and dihedral bound (-q), and a sizing function (-m) equal at each boundary point to its
 * mean edge length: TetGen interpolates it inside, so the core is graded from the last layer's face
 * size towards the interior; -volume_size caps it with a largest volume a = s^3 / (6 sqrt 2) (a regular
 * tetrahedron of edge s) — or, with a target size field (-volume_size*, the OpenVDB field of src/sizefield),
 * the core is graded from the boundary's edge length to the target through a background mesh (TetGen's
 * bgmesh for -m): sizes h = min(h_t(b), h_b + (g - 1) d), d the distance to the nearest boundary point b
 * along the background's edges (Dijkstra), a Lipschitz grading as in Borouchaki, Hecht and Frey, "Mesh
 * gradation control", IJNME 43, 1998; the slivers TetGen leaves are then removed by moving its interior points
 * (sliver.c).  The boundary is validated first (closed, manifold, outward, no degenerate
 * triangle, no crossing pair) so that TetGen is never handed a bad PLC.
 */
#include "lmvolume.h"
#include <math.h>

/* binary min-heap of (key, point) for Dijkstra */
typedef struct {
  LmInt   n;
  double *key;
  LmInt  *id;
} Heap;

static void heap_push(Heap *h, double k, LmInt v)
{
  LmInt i = h->n++;
  while (i > 0) {
    LmInt p = (i - 1) / 2;
    if (h->key[p] <= k) break;
    h->key[i] = h->key[p];
    h->id[i]  = h->id[p];
    i         = p;
  }
  h->key[i] = k;
  h->id[i]  = v;
}

static void heap_pop(Heap *h, double *k, LmInt *v)
{
  double lk = h->key[--h->n];
  LmInt  lv = h->id[h->n], i = 0;
  *k        = h->key[0];
  *v        = h->id[0];
  for (;;) {
    LmInt c = 2 * i + 1;
    if (c >= h->n) break;
    if (c + 1 < h->n && h->key[c + 1] < h->key[c]) c++;
    if (h->key[c] >= lk) break;
    h->key[i] = h->key[c];
    h->id[i]  = h->id[c];
    i         = c;
  }
  if (h->n) {
    h->key[i] = lk;
    h->id[i]  = lv;
  }
}

/* Graded sizes on the background mesh (points 0..nb-1 are the boundary's, with sizes hb and targets ht):
   every other point gets min(ht[b], hb[b] + (g - 1) d) with b its nearest boundary point along the edges
   and d that distance; boundary points keep hb (their edges are fixed). */
static PetscErrorCode graded_sizes(LmInt nb, const double *hb, const double *ht, LmInt np, const double *xyz, LmInt ntet, const LmInt *tet, double g, double *h)
{
  LmInt *off, *adj, *src, *cnt;
  double *d;
  Heap    hp;

  PetscFunctionBegin;
  PetscCall(PetscCalloc1(np + 1, &off));
  for (LmInt t = 0; t < ntet; t++)
    for (int i = 0; i < 4; i++) off[tet[4 * t + i] + 1] += 3;
  for (LmInt v = 0; v < np; v++) off[v + 1] += off[v];
  PetscCall(PetscMalloc1(off[np] + 1, &adj));
  PetscCall(PetscCalloc1(np, &cnt));
  for (LmInt t = 0; t < ntet; t++)
    for (int i = 0; i < 4; i++)
      for (int j = 0; j < 4; j++)
        if (i != j) {
          LmInt a = tet[4 * t + i];
          adj[off[a] + cnt[a]++] = tet[4 * t + j];
        }
  PetscCall(PetscMalloc1(np, &d));
  PetscCall(PetscMalloc1(np, &src));
  PetscCall(PetscMalloc1(off[np] + np + 1, &hp.key));
  PetscCall(PetscMalloc1(off[np] + np + 1, &hp.id));
  hp.n = 0;
  for (LmInt v = 0; v < np; v++) {
    d[v]   = v < nb ? 0 : PETSC_MAX_REAL;
    src[v] = v < nb ? v : -1;
    if (v < nb) heap_push(&hp, 0, v);
  }
  while (hp.n) {
    double k;
    LmInt  v;
    heap_pop(&hp, &k, &v);
    if (k > d[v]) continue;
    for (LmInt e = off[v]; e < off[v + 1]; e++) {
      LmInt  w  = adj[e];
      double dw = k + LmDist3(&xyz[3 * v], &xyz[3 * w]);
      if (dw < d[w]) {
        d[w]   = dw;
        src[w] = src[v];
        heap_push(&hp, dw, w);
      }
    }
  }
  for (LmInt v = 0; v < np; v++) {
    if (v < nb) h[v] = hb[v];
    else if (src[v] < 0) h[v] = ht[0];
    else h[v] = PetscMin(ht[src[v]], hb[src[v]] + (g - 1) * d[v]);
  }
  PetscCall(PetscFree(off));
  PetscCall(PetscFree(adj));
  PetscCall(PetscFree(cnt));
  PetscCall(PetscFree(d));
  PetscCall(PetscFree(src));
  PetscCall(PetscFree(hp.key));
  PetscCall(PetscFree(hp.id));
  PetscFunctionReturn(0);
}

PetscErrorCode LmCoreFill(LmSurface b, const LmVolumeOptions *o, LmInt region, LmVolume v)
{
  LmSurface         c;
  LmSurfaceTopology topo;
  LmInt            *map, *inv, n = 0, t1, t2, npout, ntet, *tet;
  double           *size, *cnt, where[3], *xyzout, maxvol = 0;

  PetscFunctionBegin;
  PetscCheck(v->np >= b->np, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "%s: the volume has %d points, fewer than the boundary's %d", b->name, (int)v->np, (int)b->np);
  /* compact: only the points the boundary uses */
  PetscCall(PetscMalloc1(b->np, &map));
  PetscCall(PetscMalloc1(b->np, &inv));
  for (LmInt i = 0; i < b->np; i++) map[i] = -1;
  for (LmInt k = 0; k < 3 * b->ntri; k++)
    if (map[b->tri[k]] < 0) {
      inv[n]          = b->tri[k];
      map[b->tri[k]] = n++;
    }
  PetscCall(LmSurfaceCreate(&c));
  PetscCall(PetscSNPrintf(c->name, sizeof(c->name), "%s", b->name));
  PetscCall(LmSurfaceSetSize(c, n, b->ntri));
  for (LmInt i = 0; i < n; i++) PetscCall(PetscArraycpy(&c->xyz[3 * i], &b->xyz[3 * inv[i]], 3));
  for (LmInt k = 0; k < 3 * b->ntri; k++) c->tri[k] = map[b->tri[k]];
  for (LmInt f = 0; f < b->ntri; f++) c->tag[f] = b->tag[f];
  /* validate */
  PetscCall(LmSurfaceComputeTopology(c, &topo));
  PetscCheck(topo.nboundary_edges == 0 && topo.nnonmanifold_edges == 0 && topo.ninconsistent_edges == 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: not a closed consistently oriented manifold (%d boundary, %d non-manifold, %d inconsistent edges): cannot fill it", b->name, (int)topo.nboundary_edges, (int)topo.nnonmanifold_edges, (int)topo.ninconsistent_edges);
  PetscCheck(topo.volume > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: encloses a non-positive volume %g (inward oriented)", b->name, topo.volume);
  PetscCall(PetscCalloc1(n, &size));
  PetscCall(PetscCalloc1(n, &cnt));
  for (LmInt f = 0; f < c->ntri; f++) {
    const LmInt *q = &c->tri[3 * f];
    double       e[3], g[3], x[3];
    LmSub3(&c->xyz[3 * q[1]], &c->xyz[3 * q[0]], e);
    LmSub3(&c->xyz[3 * q[2]], &c->xyz[3 * q[0]], g);
    LmCross3(e, g, x);
    double l0 = LmDist3(&c->xyz[3 * q[0]], &c->xyz[3 * q[1]]), l1 = LmDist3(&c->xyz[3 * q[1]], &c->xyz[3 * q[2]]), l2 = LmDist3(&c->xyz[3 * q[2]], &c->xyz[3 * q[0]]);
    double lmax = PetscMax(l0, PetscMax(l1, l2));
    PetscCheck(LmNorm3(x) > 1e-12 * lmax * lmax, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: triangle %d is degenerate near (%g %g %g)", b->name, (int)f, c->xyz[3 * q[0]], c->xyz[3 * q[0] + 1], c->xyz[3 * q[0] + 2]);
    size[q[0]] += l0 + l2;
    size[q[1]] += l0 + l1;
    size[q[2]] += l1 + l2;
    cnt[q[0]] += 2;
    cnt[q[1]] += 2;
    cnt[q[2]] += 2;
  }
  for (LmInt i = 0; i < n; i++) size[i] /= cnt[i];
  PetscCall(LmSurfaceFindIntersection(c, NULL, &t1, &t2, where));
  PetscCheck(t1 < 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s: triangles %d and %d intersect near (%g %g %g); the boundary must not self-intersect", b->name, (int)t1, (int)t2, where[0], where[1], where[2]);
  if (o->size_field || o->size > 0) {
    /* graded core: a background mesh (a loose quality pass on the boundary sizes) carries the sizes */
    LmInt   nbg, nbgt, *bgt;
    double *bgx, *ht, *hbg, g = o->grading > 1 ? o->grading : 1.3;
    PetscCall(LmTetGenFill(n, c->xyz, size, c->ntri, c->tri, 2.0, 0, 0, 0, NULL, PETSC_FALSE, &nbg, &bgx, &nbgt, &bgt));
    PetscCall(PetscMalloc1(n, &ht));
    PetscCall(PetscMalloc1(nbg, &hbg));
    for (LmInt i = 0; i < n; i++) {
      ht[i] = o->size_field ? LmSizeFieldEvaluate(o->size_field, &c->xyz[3 * i]) : o->size;
      PetscCheck(ht[i] > 0 && isfinite(ht[i]), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: core size %g at (%g %g %g) is not positive", b->name, ht[i], c->xyz[3 * i], c->xyz[3 * i + 1], c->xyz[3 * i + 2]);
    }
    PetscCall(graded_sizes(n, size, ht, nbg, bgx, nbgt, bgt, g, hbg));
    PetscCall(LmTetGenFillBackground(n, c->xyz, size, c->ntri, c->tri, nbg, bgx, hbg, nbgt, bgt, o->ratio, o->mindihedral, o->maxdihedral, 0, o->tetgen, o->verbose, &npout, &xyzout, &ntet, &tet));
    PetscCall(PetscFree(bgx));
    PetscCall(PetscFree(bgt));
    PetscCall(PetscFree(ht));
    PetscCall(PetscFree(hbg));
  } else PetscCall(LmTetGenFill(n, c->xyz, size, c->ntri, c->tri, o->ratio, o->mindihedral, o->maxdihedral, maxvol, o->tetgen, o->verbose, &npout, &xyzout, &ntet, &tet));
  /* append: TetGen's new points after v's points; boundary points map back through inv */
  {
    LmInt *gid, base = v->np;
    PetscCall(PetscMalloc1(npout, &gid));
    for (LmInt i = 0; i < n; i++) gid[i] = inv[i];
    PetscCall(LmVolumeReserve(v, v->np + npout - n, v->ntet + ntet, v->nprism, v->nbtri, v->nbquad));
    for (LmInt i = n; i < npout; i++) {
      PetscCall(LmVolumeAddPoint(v, &xyzout[3 * i], NULL));
      gid[i] = base + i - n;
    }
    for (LmInt t = 0; t < ntet; t++) {
      LmInt q[4];
      for (int i = 0; i < 4; i++) q[i] = gid[tet[4 * t + i]];
      PetscCall(LmVolumeAddTet(v, q, region, NULL));
    }
    PetscCall(PetscFree(gid));
    /* TetGen leaves a few slivers near the fixed boundary: relocate its interior points */
    {
      LmInt  nleft;
      double worst;
      PetscLogDouble t0, t1;
      PetscCall(PetscTime(&t0));
      PetscCall(LmVolumeImproveSlivers(v, region, base, PetscMax(12.0, o->mindihedral + 2), &nleft, &worst));
      PetscCall(PetscTime(&t1));
      if (o->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "core: %d tets, %d new points; after sliver removal (%.2f s) %d tets below %g degrees, smallest dihedral %.2f\n", (int)ntet, (int)(npout - n), (double)(t1 - t0), (int)nleft, PetscMax(12.0, o->mindihedral + 2), worst));
    }
  }
  PetscCall(PetscFree(xyzout));
  PetscCall(PetscFree(tet));
  PetscCall(PetscFree(size));
  PetscCall(PetscFree(cnt));
  PetscCall(PetscFree(map));
  PetscCall(PetscFree(inv));
  PetscCall(LmSurfaceDestroy(&c));
  PetscFunctionReturn(0);
}
