/* Open ends: the closed marching-cubes surface, whose tubes run on past each end, is cut by the end's
 * plane (through the end point, perpendicular to the centerline).  Only triangles inside the end's
 * cylinder (radius r + 2.5 h + noise around the axis -- the marching-cubes wall lies within 1.5 h of
 * the model -- from r + 3 h behind the plane to 3 h past the extension) are touched, so the plane cuts
 * nothing else, even a vessel running beside the end.  Triangles beyond the plane are dropped;
 * triangles crossing it are split (Sutherland-Hodgman clipping of each triangle by a half-space,
 * Sutherland and Hodgman, CACM 17, 1974) with one new vertex per cut edge, shared by both triangles of
 * that edge, so the result is manifold with one planar boundary loop per end.  If a vertex lies within
 * 1e-4 h of the plane, the plane is moved outwards by 3e-4 h (repeatedly) so no cut is degenerate. */
#include "phantom_impl.h"
#include <math.h>

typedef struct {
  LmInt  a, b, id;
} CutEdge;

static LmInt cut_vertex(LmSurface s, CutEdge **E, LmInt *nE, LmInt *capE, LmInt a, LmInt b, const double *sd, PetscErrorCode *ierr)
{
  LmInt lo = PetscMin(a, b), hi = PetscMax(a, b), id;
  double x[3], t;

  *ierr = 0;
  for (LmInt i = 0; i < *nE; i++)
    if ((*E)[i].a == lo && (*E)[i].b == hi) return (*E)[i].id;
  if (*nE == *capE) {
    CutEdge *F;
    *capE = *capE ? 2 * *capE : 256;
    *ierr = PetscMalloc1(*capE, &F);
    if (*ierr) return -1;
    if (*nE) {
      *ierr = PetscArraycpy(F, *E, *nE);
      if (*ierr) return -1;
    }
    *ierr = PetscFree(*E);
    if (*ierr) return -1;
    *E = F;
  }
  t = sd[lo] / (sd[lo] - sd[hi]);
  for (int d = 0; d < 3; d++) x[d] = s->xyz[3 * lo + d] + t * (s->xyz[3 * hi + d] - s->xyz[3 * lo + d]);
  *ierr = LmSurfaceAddPoint(s, x, &id);
  if (*ierr) return -1;
  (*E)[*nE].a  = lo;
  (*E)[*nE].b  = hi;
  (*E)[*nE].id = id;
  (*nE)++;
  return id;
}

static PetscErrorCode clip_end(LmSurface s, const LmPhantomEnd *e, double h, double ext, double noise)
{
  double    *sd, q[3];
  char      *inr;
  LmInt      np0 = s->np, nt0 = s->ntri, nkeep = 0, nE = 0, capE = 0;
  LmInt     *ntri = NULL, *ntag = NULL, cap;
  CutEdge   *E    = NULL;
  const double R = e->radius + 2.5 * h + noise * h, back = e->radius + 3 * h, front = ext + 3 * h;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2(np0, &sd, np0, &inr));
  for (int d = 0; d < 3; d++) q[d] = e->center[d];
  for (int iter = 0;; iter++) {
    int bad = 0;
    for (LmInt v = 0; v < np0; v++) {
      double w[3], ax, rad[3];
      LmSub3(&s->xyz[3 * v], q, w);
      ax = LmDot3(w, e->normal);
      for (int d = 0; d < 3; d++) rad[d] = w[d] - ax * e->normal[d];
      inr[v] = (char)(ax > -back && ax < front && LmNorm3(rad) < R);
      sd[v]  = ax;
      if (inr[v] && PetscAbsReal(ax) < 1e-4 * h) bad = 1;
    }
    if (!bad) break;
    PetscCheck(iter < 50, PETSC_COMM_SELF, PETSC_ERR_PLIB, "phantom: cannot place the cut plane of end %s", e->name);
    for (int d = 0; d < 3; d++) q[d] += 3e-4 * h * e->normal[d];
  }
  cap = nt0 + 64;
  PetscCall(PetscMalloc2(3 * (size_t)cap, &ntri, cap, &ntag));
  for (LmInt t = 0; t < nt0; t++) {
    const LmInt *v = &s->tri[3 * t];
    int          nout = 0, region = inr[v[0]] && inr[v[1]] && inr[v[2]];
    LmInt        out[6];
    int          no = 0;
    if (region) nout = (sd[v[0]] > 0) + (sd[v[1]] > 0) + (sd[v[2]] > 0);
    if (!region || nout == 0) {
      out[0] = v[0];
      out[1] = v[1];
      out[2] = v[2];
      no     = 3;
    } else if (nout < 3) {
      /* walk the triangle, keeping inside vertices and the crossings: a polygon of 3 or 4 vertices */
      LmInt poly[4];
      int   np = 0;
      for (int k = 0; k < 3; k++) {
        LmInt          a = v[k], b = v[(k + 1) % 3];
        PetscErrorCode ierr;
        if (sd[a] <= 0) poly[np++] = a;
        if ((sd[a] > 0) != (sd[b] > 0)) {
          poly[np++] = cut_vertex(s, &E, &nE, &capE, a, b, sd, &ierr);
          PetscCall(ierr);
        }
      }
      out[0] = poly[0];
      out[1] = poly[1];
      out[2] = poly[2];
      no     = 3;
      if (np == 4) {
        out[3] = poly[0];
        out[4] = poly[2];
        out[5] = poly[3];
        no     = 6;
      }
    }
    for (int k = 0; k < no; k += 3) {
      if (nkeep == cap) {
        LmInt *a2, *g2;
        cap *= 2;
        PetscCall(PetscMalloc2(3 * (size_t)cap, &a2, cap, &g2));
        PetscCall(PetscArraycpy(a2, ntri, 3 * (size_t)nkeep));
        PetscCall(PetscArraycpy(g2, ntag, nkeep));
        PetscCall(PetscFree2(ntri, ntag));
        ntri = a2;
        ntag = g2;
      }
      ntri[3 * nkeep]     = out[k];
      ntri[3 * nkeep + 1] = out[k + 1];
      ntri[3 * nkeep + 2] = out[k + 2];
      ntag[nkeep++]       = s->tag[t];
    }
  }
  PetscCall(LmSurfaceSetSize(s, s->np, nkeep));
  PetscCall(PetscArraycpy(s->tri, ntri, 3 * (size_t)nkeep));
  PetscCall(PetscArraycpy(s->tag, ntag, nkeep));
  PetscCall(PetscFree2(ntri, ntag));
  PetscCall(PetscFree(E));
  PetscCall(PetscFree2(sd, inr));
  PetscFunctionReturn(0);
}

PetscErrorCode LmPhClipEnds(LmSurface s, const LmPhantomEnd *ends, int nends, double h, double ext, double noise)
{
  PetscFunctionBegin;
  for (int k = 0; k < nends; k++) PetscCall(clip_end(s, &ends[k], h, ext, noise));
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  PetscFunctionReturn(0);
}
