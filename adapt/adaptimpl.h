/* Private to adapt/: the working mesh of the adapter and the local operations on it.
 *
 * Tets live in slots (dead slots have tet[8t] = -1 and sit on a free list).  Face f of a tet is the
 * face opposite its vertex f.  A slot holds 8 LmInt (one half cache line, so that walking a shell or a
 * ball loads one line per tet): the four vertices tet[8t..8t+3] and the four neighbours tet[8t+4+f] =
 * 4u+g when face f of t is face g of u, -1 on the boundary (LM_AA(4t+f) is the index of that entry).
 * ftag[4t+f] is the face tag: for a boundary face its LM_TAG_*, for an interior face 0 (or the tag of
 * an internal interface).  Faces shared with prisms carry LM_AFACE_FROZEN and are never touched. */
#ifndef LUMEN_ADAPTIMPL_H
#define LUMEN_ADAPTIMPL_H

#include "lmadapt.h"
#include "predicates.h"
#include <math.h>
#include <stdint.h>

#define LM_AFACE_FROZEN (INT32_MAX - 1)

/* vertex flags */
#define LM_AV_BDY    1  /* on a boundary face (smooth surface point unless RIDGE/CORNER) */
#define LM_AV_RIDGE  2  /* on exactly two ridge edges */
#define LM_AV_CORNER 4  /* never moved nor removed */
#define LM_AV_DEAD   8
#define LM_AV_FIXED  (LM_AV_CORNER)

typedef struct {
  LmInt  key[3];
  LmInt  val;  /* >= 0: 4*i+f of a new tet; <= -2: -(external face index)-2 */
  LmInt  gen;
  LmInt  used; /* matched */
} LmAFaceSlot;

typedef struct {
  /* vertices */
  LmInt   np, pcap;
  double *xyz, *met;
  LmInt  *vflag, *vtag, *v2t, *vmark;
  LmInt  *vtry; /* sweep stamp of the last smoothing attempt of the vertex (sweep_smooth: retried only when its ball changed) */
  LmInt   vgen;
  /* tets */
  LmInt   nt, tcap, nalive;
  LmInt  *tet, *ftag, *region, *stamp, *mark; /* tet: 8 per slot (vertices, neighbours), see above */
  LmInt  *fail[3]; /* sweep stamp of the last failed split / collapse / swap attempt on the tet */
  double *qual;
  LmInt   mgen, curstamp;
  LmInt   nfree, freecap, *freelist;
  /* planar patches: tag -> plane (n, d) */
  LmInt   nplane;
  LmInt  *plane_tag;
  double *plane;
  PetscBool *plane_ok;
  LmInt   nkeep, *keep; /* input boundary triangles that are not tet faces */
  /* scratch for balls, shells and cavities */
  LmInt   bcap, *ball, *ball2;
  LmInt  *tv, *th, *tr; /* 4*bcap new tet vertices, 4*bcap face hints, bcap regions */
  double *tq;           /* bcap qualities */
  LmInt   hcap;
  LmAFaceSlot *hash;
  LmInt   hgen;
  LmInt   ecap, *ext;  /* 3 per external face: encoded outer (adj value), tag, old tet face (4t+f) */
  LmInt  *extv;        /* 3 sorted vertices per external face */
  LmInt   ncap, *nslot; /* slots for new tets */
  LmInt  *nlink;        /* 4 per new tet: link (encoded) */
  LmInt  *nltag;
  /* edges whose split or collapse was refused in the current sweep (open addressing, key a*2^32+b
     with a < b, valid when egen equals the sweep's curstamp): the other tets of the shell skip them */
  LmInt     efcap, efcount;
  uint64_t *efkey;
  LmInt    *efgen;
  /* settings */
  LmMetricInterp   interp;
  LmAdaptProjectFn proj;
  void            *projctx;
  LmAdaptMetricFn  mfn;
  void            *mctx;
  LmAdaptNormalFn  nfn;
  void            *nctx;
  double qfloor, lmax, lmin, lcollmax, cos_ridge, cos_bdy;
  PetscBool relax;  /* sliver removal: collapses judged on the worst quality only */
  PetscBool strict; /* final sliver stage: a split must raise the worst quality of its shell */
  PetscBool smemo;  /* sweep_smooth: skip vertices whose ball is unchanged since their last attempt (vtry) */
  const double *movemet; /* relocation without a metric function: the moved vertex's metric at its start; a
                           candidate's metric is interpolated in the ball tet containing it (LmAMeshStarQuality) */
  double *rs;   /* relocation scratch (relocate.c): 16 doubles per ball tet */
  LmInt   rscap;
  double  nrelcall, nreleval; /* relocation searches and candidates measured (-info) */
  LmAdaptReport *rep;
} LmAMesh;

/* index in M->tet of the neighbour entry of the encoded face e = 4t+f */
#define LM_AA(e) (8 * ((e) >> 2) + 4 + ((e) & 3))

static const int LmAFace[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}; /* outward faces */
static const int LmAEdge[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};

/* topology.c */
PetscErrorCode LmAMeshCreate(LmVolume v, const double *met, double cos_ridge, LmAMesh *M);
/* face adjacency of the tets of v (4 per tet, 4u+g or -1) */
PetscErrorCode LmAdaptTetAdjacency(LmVolume v, LmInt **adj);
PetscErrorCode LmAMeshDestroy(LmAMesh *M);
PetscErrorCode LmAMeshExport(LmAMesh *M, LmVolume in, LmVolume *out, double **metout);
PetscErrorCode LmAMeshAddVertex(LmAMesh *M, const double x[3], const double m[6], LmInt flag, LmInt tag, LmInt *id);
PetscErrorCode LmAMeshReserveScratch(LmAMesh *M, LmInt n);
/* room for at least need tet slots */
PetscErrorCode LmAMeshGrowTets(LmAMesh *M, LmInt need);
/* ball of vertex v (tets containing it) into M->ball (count *n); uses M->mark. */
PetscErrorCode LmAMeshBall(LmAMesh *M, LmInt v, LmInt *n, LmInt *ball);
/* shell of edge (a,b) from tet t: tets in rotation order with (a,b,ring[i],ring[i+1]) positive;
   *open true when the shell ends on the boundary (then ring has n+1 vertices, else n). */
PetscErrorCode LmAMeshShell(LmAMesh *M, LmInt t, LmInt a, LmInt b, LmInt *n, LmInt *shell, LmInt *ring, PetscBool *open);
/* replace the old tets by the new ones (4*nnew vertices, hint[4*nnew]: tag of a face that is not an
   external face of the cavity, -1 when such a face must not appear), region per new tet, quality.
   *ok false (and nothing changed) when the new faces do not close the cavity conformingly. */
PetscErrorCode LmAMeshCommitTets(LmAMesh *M, LmInt nold, const LmInt *old, LmInt nnew, const LmInt *nv, const LmInt *reg, const double *q, LmInt *slot);
PetscErrorCode LmAMeshReplace(LmAMesh *M, LmInt nold, const LmInt *old, LmInt nnew, const LmInt *nv, const LmInt *hint, const LmInt *reg, const double *q, PetscBool *ok);
double         LmAMeshTetQuality(LmAMesh *M, const LmInt c[4]);
double         LmAMeshOrient(LmAMesh *M, const LmInt c[4]);
/* failed-edge set of the current sweep (see efkey) */
PetscBool      LmAMeshEdgeFailed(LmAMesh *M, LmInt a, LmInt b);
PetscErrorCode LmAMeshEdgeSetFailed(LmAMesh *M, LmInt a, LmInt b);
/* metric at x, interpolated between vertices (w weights) or from the analytic metric */
PetscErrorCode LmAMeshMetricAt(LmAMesh *M, const double x[3], int n, const LmInt *vs, const double *w, double m[6]);
/* project x onto the patch tag (no-op when no projection is known) */
PetscErrorCode LmAMeshProject(LmAMesh *M, LmInt tag, double x[3]);
PetscBool      LmAMeshCanProject(LmAMesh *M, LmInt tag);
/* outward normal (unnormalised) of face f of tet t */
void           LmAMeshFaceNormal(LmAMesh *M, LmInt t, int f, double n[3]);
/* may a boundary triangle of tag `tag` with normal n0 (unnormalised) become (p,q,r)?  Yes when it turns
   by at most -adapt_bdy_angle, or (with a surface normal, LmAdaptSetSurfaceNormal, on a curved tag) when
   (p,q,r) lies within that angle of the surface's tangent plane at its centroid and turns by at most three
   times the bound. */
PetscErrorCode LmAMeshBdyTurnOK(LmAMesh *M, LmInt tag, const double n0[3], const double *p, const double *q, const double *r, PetscBool *ok);
/* LmAMeshStarQuality - move vertex v (at x0 now) to x, with the metric at x from the analytic function when
   there is one, and measure its ball (the n tets ball[]): *qmin, *qmean the worst and mean metric radius ratio
   (each tet's in M->tq[i]), or *qmin = -1 when a tet is not positive or, for a boundary vertex (bdy), one of
   its boundary triangles turns too far (LmAMeshBdyTurnOK).  v is left at x; the caller restores x0 and its
   metric when it refuses the move.  Shared by smoothing and relocation. */
PetscErrorCode LmAMeshStarQuality(LmAMesh *M, LmInt v, const LmInt *ball, LmInt n, const double x0[3], const double x[3], PetscBool bdy, double *qmin, double *qmean);
/* is the boundary edge with end faces (encoded 4t+f) fa, fb a ridge */
PetscBool      LmAMeshIsRidge(LmAMesh *M, LmInt fa, LmInt fb);
/* e^T m e (LmMetricLength2, inlined for the hot paths of the adapter) */
static inline double LmALength2(const double m[6], const double e[3])
{
  return m[0] * e[0] * e[0] + m[2] * e[1] * e[1] + m[5] * e[2] * e[2] + 2.0 * (m[1] * e[0] * e[1] + m[3] * e[0] * e[2] + m[4] * e[1] * e[2]);
}
/* the metric lengths lx, ly of edge (a,b) in the metrics of its two ends */
static inline void LmAMeshEdgeEnds(const LmAMesh *M, LmInt a, LmInt b, double *lx, double *ly)
{
  const double *x = &M->xyz[3 * a], *y = &M->xyz[3 * b];
  double        e[3] = {y[0] - x[0], y[1] - x[1], y[2] - x[2]};
  *lx = sqrt(LmALength2(&M->met[6 * a], e));
  *ly = sqrt(LmALength2(&M->met[6 * b], e));
}
/* the logarithmic mean (lx - ly)/ln(lx/ly) of LmMetricEdgeLength */
static inline double LmALogMean(double lx, double ly)
{
  double d = lx - ly;
  if (fabs(d) <= 1e-6 * (lx + ly)) return 0.5 * (lx + ly);
  return d / log(lx / ly);
}
/* metric length of edge (a,b), as LmMetricEdgeLength */
static inline double LmAMeshEdgeLength(const LmAMesh *M, LmInt a, LmInt b)
{
  double lx, ly;
  LmAMeshEdgeEnds(M, a, b, &lx, &ly);
  return LmALogMean(lx, ly);
}
/* is the metric length of (a,b) above thr?  The logarithmic mean lies between the geometric and the
   arithmetic means of lx, ly, so the logarithm is only needed when thr lies between them. */
static inline PetscBool LmAMeshEdgeLonger(const LmAMesh *M, LmInt a, LmInt b, double thr)
{
  double lx, ly;
  LmAMeshEdgeEnds(M, a, b, &lx, &ly);
  if (0.5 * (lx + ly) <= thr) return PETSC_FALSE;
  if (lx * ly > thr * thr) return PETSC_TRUE;
  return LmALogMean(lx, ly) > thr ? PETSC_TRUE : PETSC_FALSE;
}
/* is the metric length of (a,b) below thr? */
static inline PetscBool LmAMeshEdgeShorter(const LmAMesh *M, LmInt a, LmInt b, double thr)
{
  double lx, ly;
  LmAMeshEdgeEnds(M, a, b, &lx, &ly);
  if (lx * ly >= thr * thr) return PETSC_FALSE;
  if (0.5 * (lx + ly) < thr) return PETSC_TRUE;
  return LmALogMean(lx, ly) < thr ? PETSC_TRUE : PETSC_FALSE;
}
/* metric radius ratio of the tet (a,b,c,d) in the constant metric m (quality.c explains the formula) */
static inline double LmARadiusRatio(const double *a, const double *b, const double *c, const double *d, const double m[6])
{
  double e[6][3], n[4][3], l[6], adj[6], S = 0, V, det, P, p, q, r;

  LmSub3(b, a, e[0]); /* ab */
  LmSub3(c, a, e[1]); /* ac */
  LmSub3(d, a, e[2]); /* ad */
  LmSub3(c, b, e[3]); /* bc */
  LmSub3(d, b, e[4]); /* bd */
  LmSub3(d, c, e[5]); /* cd */
  for (int k = 0; k < 6; k++) l[k] = sqrt(LmALength2(m, e[k]));
  LmCross3(e[1], e[2], n[0]);
  V   = LmDot3(e[0], n[0]) / 6.0;
  det = m[0] * (m[2] * m[5] - m[4] * m[4]) - m[1] * (m[1] * m[5] - m[4] * m[3]) + m[3] * (m[1] * m[4] - m[2] * m[3]);
  if (!(det > 0)) return 0.0;
  V *= sqrt(det);
  LmCross3(e[0], e[1], n[1]); /* abc */
  LmCross3(e[0], e[2], n[2]); /* abd */
  LmCross3(e[3], e[4], n[3]); /* bcd */
  adj[0] = m[2] * m[5] - m[4] * m[4];
  adj[1] = m[3] * m[4] - m[1] * m[5];
  adj[2] = m[0] * m[5] - m[3] * m[3];
  adj[3] = m[1] * m[4] - m[2] * m[3];
  adj[4] = m[1] * m[3] - m[0] * m[4];
  adj[5] = m[0] * m[2] - m[1] * m[1];
  for (int k = 0; k < 4; k++) S += 0.5 * sqrt(PetscMax(LmALength2(adj, n[k]), 0.0));
  p = l[0] * l[5]; /* ab.cd */
  q = l[1] * l[4]; /* ac.bd */
  r = l[2] * l[3]; /* ad.bc */
  P = (p + q + r) * (p + q - r) * (p - q + r) * (-p + q + r);
  if (!(P > 0) || !(S > 0)) return 0.0;
  return 216.0 * V * fabs(V) / (S * sqrt(P));
}
static inline int LmALocal(const LmInt *c, LmInt v) { return c[0] == v ? 0 : c[1] == v ? 1 : c[2] == v ? 2 : c[3] == v ? 3 : -1; }

/* reorder.c: renumber the live tets (compacted) and the vertices from nfixed on along a space-filling curve */
PetscErrorCode LmAMeshReorder(LmAMesh *M, LmInt nfixed);

/* closest-point projection onto a reference surface and its normals (surface.c): the hooks of
   LmAdaptSetSurface; s is borrowed */
typedef struct _n_LmASurface *LmASurface;
PetscErrorCode LmASurfaceCreate(LmSurface s, LmASurface *sp);
PetscErrorCode LmASurfaceDestroy(LmASurface *sp);
PetscErrorCode LmASurfaceProject(void *ctx, LmInt tag, const double x[3], double y[3]);
PetscErrorCode LmASurfaceNormal(void *ctx, LmInt tag, const double x[3], double n[3]);

/* local operations: each returns *done true when applied */
PetscErrorCode LmAdaptSplitEdge(LmAMesh *M, LmInt t, LmInt a, LmInt b, PetscBool *done);
PetscErrorCode LmAdaptCollapseEdge(LmAMesh *M, LmInt t, LmInt a, LmInt b, PetscBool *done);
PetscErrorCode LmAdaptSwapEdge(LmAMesh *M, LmInt t, LmInt a, LmInt b, double qtarget, PetscBool *done);
PetscErrorCode LmAdaptSwapFace(LmAMesh *M, LmInt t, int f, PetscBool *done);
PetscErrorCode LmAdaptSmoothVertex(LmAMesh *M, LmInt v, PetscBool *done);
PetscErrorCode LmAdaptRelocateVertex(LmAMesh *M, LmInt v, PetscBool *done);

#endif
