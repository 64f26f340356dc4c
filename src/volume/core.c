/* Core fill: the region inside the innermost layer front and the inner cap parts, meshed by TetGen's
 * constrained Delaunay refinement (Si, ACM TOMS 41(2), 2015) with the boundary preserved (-Y), a
 * radius-edge and dihedral bound (-q), and a sizing function (-m) equal at each boundary point to its
 * mean edge length: TetGen interpolates it inside, so the core is graded from the last layer's face
 * size towards the interior; -volume_size caps it with a largest volume a = s^3 / (6 sqrt 2) (a regular
 * tetrahedron of edge s); the slivers TetGen leaves are then removed by moving its interior points
 * (sliver.c).  The boundary is validated first (closed, manifold, outward, no degenerate
 * triangle, no crossing pair) so that TetGen is never handed a bad PLC.
 */
#include "lmvolume.h"
#include <math.h>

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
  if (o->size > 0) {
    maxvol = o->size * o->size * o->size / (6 * sqrt(2.0));
  }
  PetscCall(LmTetGenFill(n, c->xyz, size, c->ntri, c->tri, o->ratio, o->mindihedral, o->maxdihedral, maxvol, o->tetgen, o->verbose, &npout, &xyzout, &ntet, &tet));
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
