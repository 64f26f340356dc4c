/* The remeshing pipeline (paper, "Surface remeshing", eqs. 1-7) and its object LmRemesh:
 *   weld -> optional Taubin denoising -> size field -> patch partition (partition.c) -> per patch the
 *   harmonic or conformal map with fold checks (harmonic.c, lscm.c) -> patch boundary curves
 *   discretised once and shared -> frontal or Delaunay planar meshing in each parameter plane
 *   (planar_frontal.c / planar_delaunay.c) with map back (mapback.c) -> edge swaps and smoothing on
 *   the input surface (optimise.c) -> report.  The whole meshing is redone with a corrected size when
 *   the triangle count misses the -remesh_triangles target by more than 4 %. */
#include "remeshimpl.h"
#include "lmtasks.h"
#include <math.h>
#include <time.h>

/* CPU time of the process (seconds), next to PetscTime's wall clock: the machine may be shared */
static double cpu_now(void)
{
  struct timespec ts;
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts)) return 0;
  return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

struct _p_LmRemesh {
  LmRemeshMap    map;
  LmRemeshMesher mesher;
  LmInt          ntarget;
  double         h;          /* > 0: user size */
  double         maxaspect;
  double         maxdistortion; /* split patches whose map distorts areas more (max/min ratio); 0: the
                                   map's default (conformal 30, harmonic 300) */
  LmInt          smooth;     /* Taubin iterations */
  double         smooth_max; /* largest move of the Taubin denoising, relative to the bbox diagonal */
  LmInt          optimise;   /* optimisation rounds */
  LmInt          laplace_its; /* CG steps of the partition's Laplacian map (0: the geodesic field) */
  LmInt          maxtri;     /* patches with more input triangles are bisected */
  double         minarea;    /* patches smaller than this are not split for their aspect ratio */
  LmSizeField    sf;
  LmRemeshReport rep;
  PetscBool      verbose;
  LmMapSolver    solver;     /* map systems: CHOLMOD directly (thread-safe) or PETSc KSP */
  LmInt          nthreads;   /* -remesh_threads: patches mapped and meshed on this many threads */
  LmInt          nthreads_used; /* after the checks of LmRemeshApply */
};

PetscErrorCode LmRemeshCreate(MPI_Comm comm, LmRemesh *r)
{
  PetscFunctionBegin;
  PetscCall(PetscNew(r));
  (*r)->map       = LM_REMESH_MAP_CONFORMAL;
  (*r)->mesher    = LM_REMESH_MESHER_FRONTAL;
  (*r)->ntarget   = 5000;
  (*r)->maxaspect = 4;
  (*r)->maxdistortion = 0;
  (*r)->optimise  = 8;
  (*r)->smooth_max = 0;
  (*r)->laplace_its = 40;
  (*r)->maxtri      = 20000;
  (*r)->solver      = LM_MAP_SOLVER_KSP; /* the PETSc path; -remesh_map_solver cholmod maps on threads too */
  (*r)->nthreads    = 0; /* auto: see LmRemeshApply */
  PetscCall(LmSizeFieldCreate(&(*r)->sf));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRemeshDestroy(LmRemesh *r)
{
  PetscFunctionBegin;
  if (!*r) PetscFunctionReturn(0);
  PetscCall(LmSizeFieldDestroy(&(*r)->sf));
  PetscCall(PetscFree(*r));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRemeshSetMap(LmRemesh r, LmRemeshMap map)
{
  PetscFunctionBegin;
  r->map = map;
  PetscFunctionReturn(0);
}
PetscErrorCode LmRemeshSetMesher(LmRemesh r, LmRemeshMesher m)
{
  PetscFunctionBegin;
  r->mesher = m;
  PetscFunctionReturn(0);
}
PetscErrorCode LmRemeshSetTargetTriangles(LmRemesh r, LmInt n)
{
  PetscFunctionBegin;
  PetscCheck(n >= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_triangles %d: need at least 4", (int)n);
  r->ntarget = n;
  PetscFunctionReturn(0);
}
PetscErrorCode LmRemeshSetSize(LmRemesh r, double h)
{
  PetscFunctionBegin;
  PetscCheck(h > 0 && isfinite(h), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_size %g: must be positive", h);
  r->h = h;
  PetscFunctionReturn(0);
}

PetscErrorCode LmRemeshSetFromOptions(LmRemesh r)
{
  const char *maps[] = {"conformal", "harmonic"}, *meshers[] = {"frontal", "delaunay"};
  PetscInt    m = r->map, me = r->mesher, n = r->ntarget, sm = r->smooth, op = r->optimise;
  PetscBool   set;
  PetscReal   a = r->maxaspect;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, "remesh_", "Surface remeshing by discrete parametrization", "LmRemesh");
  PetscCall(PetscOptionsEList("-map", "parametrization of each patch", "LmRemeshSetMap", maps, 2, maps[m], &m, NULL));
  PetscCall(PetscOptionsEList("-mesher", "planar mesher in the parameter plane", "LmRemeshSetMesher", meshers, 2, meshers[me], &me, NULL));
  PetscCall(PetscOptionsInt("-triangles", "target number of output triangles", "LmRemeshSetTargetTriangles", n, &n, &set));
  PetscCheck(n >= 4, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_triangles %d: need at least 4", (int)n);
  PetscCall(PetscOptionsReal("-aspect", "largest geometric aspect ratio of a patch", "", a, &a, NULL));
  PetscCheck(a >= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_aspect %g: must be >= 1", a);
  PetscCall(PetscOptionsReal("-max_distortion", "split a patch whose map distorts areas by more than this ratio (0: conformal 30, harmonic 300)", "", r->maxdistortion, &r->maxdistortion, NULL));
  PetscCheck(r->maxdistortion == 0 || r->maxdistortion > 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_max_distortion %g: must be > 1 (or 0 for the map's default)", r->maxdistortion);
  PetscCall(PetscOptionsInt("-smooth", "Taubin denoising iterations before mapping (0 = off)", "", sm, &sm, NULL));
  PetscCheck(sm >= 0 && sm <= 10000, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_smooth %d: must be in [0, 10000]", (int)sm);
  PetscCall(PetscOptionsReal("-smooth_max_move", "largest distance the denoising may move a vertex, relative to the bounding-box diagonal (0: unbounded)", "", r->smooth_max, &r->smooth_max, NULL));
  PetscCheck(r->smooth_max >= 0 && r->smooth_max <= 1, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_smooth_max_move %g: must be in [0, 1]", r->smooth_max);
  PetscCall(PetscOptionsInt("-optimise", "rounds of edge swaps + smoothing", "", op, &op, NULL));
  PetscCall(PetscOptionsInt("-partition_laplace_its", "CG steps of the Laplacian map on the geodesic field of each partition cut", "", r->laplace_its, &r->laplace_its, NULL));
  PetscCheck(r->laplace_its >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_partition_laplace_its %d: must be >= 0", (int)r->laplace_its);
  PetscCall(PetscOptionsInt("-partition_max_triangles", "bisect patches with more input triangles (the map's Cholesky grows as n^1.5)", "", r->maxtri, &r->maxtri, NULL));
  PetscCheck(r->maxtri >= 64, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_partition_max_triangles %d: must be >= 64", (int)r->maxtri);
  PetscCheck(op >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_optimise %d: must be >= 0", (int)op);
  PetscCall(PetscOptionsBool("-verbose", "print per-patch details", "", r->verbose, &r->verbose, NULL));
  {
    const char *solvers[] = {"cholmod", "ksp"};
    PetscInt    so = r->solver, nth = r->nthreads;
    PetscCall(PetscOptionsEList("-map_solver", "map systems: PETSc KSP (default; -remesh_ksp_type, -remesh_pc_type; on the calling thread) or CHOLMOD called directly (thread-safe, maps on -remesh_threads too)", "", solvers, 2, solvers[so], &so, NULL));
    r->solver = (LmMapSolver)so;
    PetscCall(PetscOptionsInt("-threads", "threads mapping and meshing patches (0: the cores, at most 4, for inputs of 250k triangles or more, else 1; the result does not depend on it)", "", nth, &nth, NULL));
    PetscCheck(nth >= 0 && nth <= 16, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "-remesh_threads %d: must be in [0, 16]", (int)nth);
    r->nthreads = (LmInt)nth;
  }
  PetscOptionsEnd();
  r->map       = (LmRemeshMap)m;
  r->mesher    = (LmRemeshMesher)me;
  r->ntarget   = (LmInt)n;
  r->maxaspect = a;
  r->smooth    = (LmInt)sm;
  r->optimise  = (LmInt)op;
  {
    PetscReal h = 0;
    PetscCall(PetscOptionsGetReal(NULL, "remesh_", "-size", &h, &set));
    if (set) PetscCall(LmRemeshSetSize(r, h));
  }
  PetscCall(LmSizeFieldSetFromOptions(r->sf, "remesh_"));
  PetscFunctionReturn(0);
}

PetscErrorCode LmRemeshGetReport(LmRemesh r, LmRemeshReport *rep)
{
  PetscFunctionBegin;
  *rep = r->rep;
  PetscFunctionReturn(0);
}

PetscErrorCode LmRemeshView(LmRemesh r, PetscViewer v)
{
  const LmRemeshReport *p = &r->rep;

  PetscFunctionBegin;
  PetscCall(PetscViewerASCIIPrintf(v, "remesh: map %s, mesher %s, target edge length %g\n", r->map == LM_REMESH_MAP_HARMONIC ? "harmonic" : "conformal", r->mesher == LM_REMESH_MESHER_DELAUNAY ? "delaunay" : "frontal", p->h));
  PetscCall(PetscViewerASCIIPrintf(v, "  patches %d (genus 0 with one boundary loop: %d), largest aspect ratio %.2f", (int)p->npatches, (int)p->npatches_genus0, p->aspect_max));
  if (p->naspect_over) PetscCall(PetscViewerASCIIPrintf(v, " (%d above the bound %g, %d of them too small to split: under %g h^2 or 16 input triangles)", (int)p->naspect_over, r->maxaspect, (int)p->naspect_small, 8.0));
  PetscCall(PetscViewerASCIIPrintf(v, "\n"));
  PetscCall(PetscViewerASCIIPrintf(v, "  maps: %s, split again after a fold %d, positive-weight fall-backs %d, Tutte fall-backs %d, worst area distortion %.3g\n", p->nfolded_final ? "FOLDED" : "all one-to-one", (int)p->nfold_splits, (int)p->npositive, (int)p->nfallback, p->distortion_max));
  if (r->smooth) PetscCall(PetscViewerASCIIPrintf(v, "  Taubin denoising moved the surface by at most %g\n", p->smooth_move));
  PetscCall(PetscViewerASCIIPrintf(v, "  triangles %d -> %d (%d points), swaps %d\n", (int)p->ntri_in, (int)p->ntri_out, (int)p->np_out, (int)p->nswaps));
  PetscCall(PetscViewerASCIIPrintf(v, "  kappa min %.3f mean %.3f; chord distance to the input <= %.3g\n", p->kappa_min, p->kappa_mean, p->dist_max));
  PetscCall(PetscViewerASCIIPrintf(v, "  time: size field %.2f s, partition %.2f s, maps %.2f s, meshing %.2f s, optimisation %.2f s, total %.2f s (threads %d)\n", p->t_sizefield, p->t_partition, p->t_map, p->t_mesh, p->t_optimise, p->t_total, (int)p->nthreads));
  PetscCall(PetscViewerASCIIPrintf(v, "  CPU time: size field %.2f s, partition %.2f s, maps %.2f s, meshing %.2f s, optimisation %.2f s, total %.2f s\n", p->c_sizefield, p->c_partition, p->c_map, p->c_mesh, p->c_optimise, p->c_total));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceKappa(LmSurface s, double *kmin, double *kmean)
{
  double mn = 1, sum = 0;

  PetscFunctionBegin;
  for (LmInt t = 0; t < s->ntri; t++) {
    double k = LmTriKappa(s->xyz + 3 * s->tri[3 * t], s->xyz + 3 * s->tri[3 * t + 1], s->xyz + 3 * s->tri[3 * t + 2]);
    mn       = PetscMin(mn, k);
    sum += k;
  }
  if (kmin) *kmin = s->ntri ? mn : 0;
  if (kmean) *kmean = s->ntri ? sum / s->ntri : 0;
  PetscFunctionReturn(0);
}

static const double *weld_xyz;
static int           cmp_xyz(const void *a, const void *b)
{
  const double *p = weld_xyz + 3 * *(const LmInt *)a, *q = weld_xyz + 3 * *(const LmInt *)b;
  for (int i = 0; i < 3; i++)
    if (p[i] != q[i]) return p[i] < q[i] ? -1 : 1;
  return 0;
}

PetscErrorCode LmSurfaceWeldExact(LmSurface s, LmInt *nmerged)
{
  LmInt *idx, *map, n = 0, nt = 0;

  PetscFunctionBegin;
  PetscCall(PetscMalloc2((size_t)s->np + 1, &idx, (size_t)s->np + 1, &map));
  for (LmInt v = 0; v < s->np; v++) idx[v] = v;
  weld_xyz = s->xyz; /* qsort has no context argument; the pointer is only read during this call */
  qsort(idx, (size_t)s->np, sizeof(LmInt), cmp_xyz);
  for (LmInt i = 0; i < s->np; i++) {
    if (i > 0 && cmp_xyz(&idx[i], &idx[i - 1]) == 0) {
      map[idx[i]] = map[idx[i - 1]];
      n++;
    } else map[idx[i]] = idx[i];
  }
  weld_xyz = NULL;
  for (LmInt t = 0; t < s->ntri; t++) {
    LmInt a = map[s->tri[3 * t]], b = map[s->tri[3 * t + 1]], c = map[s->tri[3 * t + 2]];
    if (a == b || b == c || a == c) continue;
    s->tri[3 * nt] = a, s->tri[3 * nt + 1] = b, s->tri[3 * nt + 2] = c;
    s->tag[nt++]   = s->tag[t];
  }
  s->ntri = nt;
  PetscCall(PetscFree2(idx, map));
  PetscCall(LmSurfaceInvalidate(s));
  PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  if (nmerged) *nmerged = n;
  PetscFunctionReturn(0);
}

/* ---------------------------------------------------------------------------------------------- */
typedef struct {
  LmPatch p;
  double *uv;
  int     valid;
  /* the map computed ahead (possibly in a worker thread) for the driver in map_patches */
  int     computed, disc;
  LmMapWeights weights; /* harmonic map: the weights of uv (positive: the cotangent map folded) */
  LmInt   nf;
  double  dist;
  LmLSCMSystem sys; /* KSP path: the conformal system built in a worker thread, solved by the driver */
} PatchMap;

typedef struct {
  LmInt   np;          /* points on the curve, both ends included */
  LmInt  *gid;         /* output vertex ids */
  LmInt  *ea, *eb;     /* input edge endpoints of each point (ea == eb: an input vertex) */
  double *t;           /* position along the edge */
  LmInt   pa, pb;      /* patches on both sides (pb = -1: open boundary) */
} Curve;

typedef struct {
  LmInt   np, cap;
  double *xyz;
  LmInt  *host;
  unsigned char *fixed;
} OutPts;

static PetscErrorCode outpts_add(OutPts *o, const double x[3], LmInt host, unsigned char fixed, LmInt *id)
{
  PetscFunctionBegin;
  if (o->np >= o->cap) {
    LmInt          cap = PetscMax(1024, 2 * o->cap);
    double        *xyz;
    LmInt         *h;
    unsigned char *f;
    PetscCall(PetscMalloc3(3 * (size_t)cap, &xyz, (size_t)cap, &h, (size_t)cap, &f));
    if (o->np) {
      PetscCall(PetscArraycpy(xyz, o->xyz, 3 * o->np));
      PetscCall(PetscArraycpy(h, o->host, o->np));
      PetscCall(PetscArraycpy(f, o->fixed, o->np));
    }
    PetscCall(PetscFree3(o->xyz, o->host, o->fixed));
    o->xyz = xyz, o->host = h, o->fixed = f, o->cap = cap;
  }
  for (int i = 0; i < 3; i++) o->xyz[3 * o->np + i] = x[i];
  o->host[o->np]  = host;
  o->fixed[o->np] = fixed;
  *id             = o->np++;
  PetscFunctionReturn(0);
}

/* one patch's build, genus check and map (a task: reads s and its triangle list only) */
typedef struct {
  LmRemesh           r;
  LmSurface          s;
  const LmPartLists *L;
  PatchMap          *pm;
  const LmInt       *ids;
} MapCtx;

/* the cotangent harmonic map of q folds (negative weights at obtuse angles: staircase input): the same
   map with the weights made positive is a convex-combination map, one-to-one on the circle (Floater),
   used when it folds fewer triangles (it is not tried for a large area distortion alone: that does not
   come from the weights, and the split in map_patches handles it) */
static PetscErrorCode positive_fallback(LmRemesh r, PatchMap *q)
{
  double *uvp, distp;
  LmInt   nfp;

  PetscFunctionBegin;
  if (!(q->nf > 0 && r->map == LM_REMESH_MAP_HARMONIC)) PetscFunctionReturn(0);
  PetscCall(PetscMalloc1(2 * (size_t)q->p.nv + 2, &uvp));
  PetscCall(LmHarmonicMap(&q->p, LM_WEIGHTS_POSITIVE, r->solver, uvp));
  PetscCall(LmMapCheck(&q->p, uvp, &nfp, &distp));
  if (nfp < q->nf) {
    PetscCall(PetscFree(q->uv));
    q->uv      = uvp;
    q->nf      = nfp;
    q->dist    = distp;
    q->weights = LM_WEIGHTS_POSITIVE;
  } else PetscCall(PetscFree(uvp));
  PetscFunctionReturn(0);
}

static PetscErrorCode map_task(void *ctx, LmInt k, LmInt thread)
{
  MapCtx   *c = (MapCtx *)ctx;
  LmInt     which = c->ids[k], chi, genus;
  PatchMap *q     = &c->pm[which];

  PetscFunctionBegin;
  PetscCall(LmPatchBuild(c->s, c->L->cnt[which], c->L->tri[which], &q->p));
  LmPatchGenus(&q->p, &chi, &genus);
  q->disc     = genus == 0 && q->p.nloops == 1;
  q->nf       = 0;
  q->dist     = 0;
  q->computed = 1;
  if (!q->disc && c->L->cnt[which] > 1) PetscFunctionReturn(0); /* to be split */
  PetscCall(PetscMalloc1(2 * (size_t)q->p.nv + 2, &q->uv));
  q->weights = LM_WEIGHTS_COTAN;
  if (c->r->solver == LM_MAP_SOLVER_KSP) { /* the solve is left to the driver (map_solve), on the main thread */
    if (c->r->map == LM_REMESH_MAP_CONFORMAL) PetscCall(LmLSCMPrepare(&q->p, &q->sys));
    PetscFunctionReturn(0);
  }
  if (c->r->map == LM_REMESH_MAP_CONFORMAL) PetscCall(LmLSCMMap(&q->p, c->r->solver, q->uv));
  else PetscCall(LmHarmonicMap(&q->p, LM_WEIGHTS_COTAN, c->r->solver, q->uv));
  PetscCall(LmMapCheck(&q->p, q->uv, &q->nf, &q->dist));
  PetscCall(positive_fallback(c->r, q));
  PetscFunctionReturn(0);
}

/* KSP path, after map_task: the solves on the calling thread (PETSc objects), then the checks as tasks */
static PetscErrorCode map_check_task(void *ctx, LmInt k, LmInt thread)
{
  MapCtx   *c = (MapCtx *)ctx;
  PatchMap *q = &c->pm[c->ids[k]];

  PetscFunctionBegin;
  if (q->disc || c->L->cnt[c->ids[k]] <= 1) PetscCall(LmMapCheck(&q->p, q->uv, &q->nf, &q->dist));
  PetscFunctionReturn(0);
}

static PetscErrorCode map_solve(MapCtx *c, LmInt nid)
{
  PetscFunctionBegin;
  for (LmInt k = 0; k < nid; k++) {
    PatchMap *q = &c->pm[c->ids[k]];
    if (!q->disc && c->L->cnt[c->ids[k]] > 1) continue;
    if (c->r->map == LM_REMESH_MAP_CONFORMAL) PetscCall(LmLSCMSolve(&q->p, &q->sys, q->uv));
    else PetscCall(LmHarmonicMap(&q->p, LM_WEIGHTS_COTAN, c->r->solver, q->uv));
  }
  PetscCall(LmTasksRun(c->r->nthreads_used, nid, map_check_task, c));
  for (LmInt k = 0; k < nid; k++) { /* KSP solves: on this thread */
    PatchMap *q = &c->pm[c->ids[k]];
    if (q->disc || c->L->cnt[c->ids[k]] <= 1) PetscCall(positive_fallback(c->r, q));
  }
  PetscFunctionReturn(0);
}

/* map every part; split parts that are not discs or whose map folds.  pm grows with *npart.  The maps
   of all parts still to be visited are computed ahead in one batch of tasks (in parallel); the driver
   then takes the decisions in part order exactly as a serial loop would (a split only changes the
   split part and appends new ones, which the next batch maps), so the result is the serial one. */
static PetscErrorCode map_patches(LmRemesh r, LmSurface s, LmInt *part, LmInt *npart, LmPartLists *L, const unsigned char *only, LmInt nonly, PatchMap **pm_out, LmInt *pmcap)
{
  PatchMap *pm = *pm_out;
  LmInt    *ids = NULL, idcap = 0;

  PetscFunctionBegin;
  for (LmInt which = 0; which < *npart; which++) {
    if (only && which < nonly && !only[which]) continue; /* kept as mapped */
    if (*npart > *pmcap) {
      PatchMap *n;
      LmInt     cap = 2 * *npart + 16;
      PetscCall(PetscCalloc1(cap, &n));
      if (pm) PetscCall(PetscArraycpy(n, pm, *pmcap));
      PetscCall(PetscFree(pm));
      pm     = n;
      *pmcap = cap;
    }
    LmInt nl = L->cnt[which];
    if (!nl) continue;
    PatchMap *q = &pm[which];
    if (!q->computed) { /* a batch: this part and every later one still to visit */
      LmInt nid = 0;
      if (*npart - which > idcap) {
        PetscCall(PetscFree(ids));
        idcap = 2 * (*npart - which) + 16;
        PetscCall(PetscMalloc1(idcap, &ids));
      }
      for (LmInt w = which; w < *npart; w++) {
        if ((only && w < nonly && !only[w]) || !L->cnt[w] || pm[w].computed) continue;
        if (pm[w].valid) {
          PetscCall(LmPatchFree(&pm[w].p));
          PetscCall(PetscFree(pm[w].uv));
          pm[w].valid = 0;
        }
        ids[nid++] = w;
      }
      /* PETSc is not thread-safe here: KSP map solves stay on this thread (patches and systems are
         built, and the maps checked, on the pool, a few patches at a time so that the systems waiting
         for their solve stay few), CHOLMOD ones use the pool */
      LmInt chunk = r->solver == LM_MAP_SOLVER_KSP ? 4 * r->nthreads_used : nid;
      for (LmInt k0 = 0; k0 < nid; k0 += chunk) {
        LmInt  nk  = PetscMin(chunk, nid - k0);
        MapCtx ctx = {r, s, L, pm, ids + k0};
        PetscCall(LmTasksRun(r->nthreads_used, nk, map_task, &ctx));
        if (r->solver == LM_MAP_SOLVER_KSP) PetscCall(map_solve(&ctx, nk));
      }
    }
    q->computed = 0;
    LmInt  nf = q->nf;
    double dist = q->dist;
    if (!q->disc && nl > 1) {
      LmInt np0 = *npart;
      PetscCall(LmPatchFree(&q->p));
      PetscCall(LmPartitionSplit(s, part, which, npart, L, r->laplace_its));
      PetscCall(LmPartitionRefine(s, r->maxaspect, r->minarea, r->maxtri, r->laplace_its, r->nthreads_used, part, npart, L, which, np0));
      which--;
      continue;
    }
    /* split down to 48 triangles before Tutte's fall-back: its uniform weights make poor triangles on
       raw staircase patches (aorta, harmonic map: kappa_min 0.23 with a 200-triangle floor, 0.88 with 48) */
    /* the area distortion bound: a harmonic map pins the boundary on a circle, so its distortion grows
       with the patch's aspect ratio far more than the free-boundary conformal map's; splitting
       harmonic patches at the conformal bound 30 cut the 112k-triangle raw arch phantom into ~900
       patches (3.1-3.8 s CPU) and the thoracic aorta into 552 (kappa_min 0.000: hundreds of patches too
       small to mesh well); at 300 the phantom arch harmonic row has kappa_min 0.708 (0.603 at 30, 0.438
       at 1000: too few splits leave strongly distorted patches) */
    double maxdist = r->maxdistortion > 0 ? r->maxdistortion : (r->map == LM_REMESH_MAP_HARMONIC ? 300 : 30);
    if ((nf > 0 || dist > maxdist) && nl > 48) {
      if (r->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "remesh: patch %d (%d triangles) map folds %d triangles (distortion %.3g): split\n", (int)which, (int)nl, (int)nf, dist));
      LmInt np0 = *npart;
      PetscCall(LmPatchFree(&q->p));
      PetscCall(PetscFree(q->uv));
      PetscCall(LmPartitionSplit(s, part, which, npart, L, r->laplace_its));
      PetscCall(LmPartitionRefine(s, r->maxaspect, r->minarea, r->maxtri, r->laplace_its, r->nthreads_used, part, npart, L, which, np0));
      r->rep.nfold_splits++;
      which--;
      continue;
    }
    if (nf > 0) { /* small patch: Tutte's map is one-to-one on the circle */
      PetscCall(LmHarmonicMap(&q->p, LM_WEIGHTS_UNIFORM, r->solver, q->uv));
      q->weights = LM_WEIGHTS_UNIFORM;
      PetscCall(LmMapCheck(&q->p, q->uv, &nf, &dist));
      r->rep.nfallback++;
    }
    r->rep.nfolded_final += nf;
    r->rep.distortion_max = PetscMax(r->rep.distortion_max, dist);
    q->valid              = 1;
  }
  PetscCall(PetscFree(ids));
  *pm_out = pm;
  PetscFunctionReturn(0);
}

/* boundary curves of the partition, traced between corners */
static PetscErrorCode trace_curves(LmSurface s, const LmInt *part, LmInt *ncurves, Curve **curves, LmInt **cv_start, LmInt **cv)
{
  LmInt  nbe = 0, *bs, *be, *fill, *ecount, nc = 0, ccap = 64;
  LmInt *ev; /* per boundary half record: a, b, pa, pb, triangle */
  Curve *cs;
  LmInt *cvs, *cvv, cvcap, ncv = 0;

  PetscFunctionBegin;
  /* undirected boundary edges, recorded once (from the triangle with the smaller part, or the only one) */
  for (LmInt t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e];
      if (u < 0 || (part[u] != part[t] && part[t] < part[u])) nbe++;
    }
  PetscCall(PetscMalloc1(5 * (size_t)nbe + 1, &ev));
  nbe = 0;
  for (LmInt t = 0; t < s->ntri; t++)
    for (int e = 0; e < 3; e++) {
      LmInt u = s->nbr[3 * t + e];
      if (u < 0 || (part[u] != part[t] && part[t] < part[u])) {
        ev[5 * nbe]     = s->tri[3 * t + e];
        ev[5 * nbe + 1] = s->tri[3 * t + (e + 1) % 3];
        ev[5 * nbe + 2] = part[t];
        ev[5 * nbe + 3] = u < 0 ? -1 : part[u];
        ev[5 * nbe + 4] = t;
        nbe++;
      }
    }
  /* vertex -> boundary edges */
  PetscCall(PetscCalloc1((size_t)s->np + 1, &bs));
  for (LmInt i = 0; i < nbe; i++) bs[ev[5 * i] + 1]++, bs[ev[5 * i + 1] + 1]++;
  for (LmInt v = 0; v < s->np; v++) bs[v + 1] += bs[v];
  PetscCall(PetscMalloc1(2 * (size_t)nbe + 1, &be));
  PetscCall(PetscMalloc1((size_t)s->np + 1, &fill));
  PetscCall(PetscArraycpy(fill, bs, s->np));
  for (LmInt i = 0; i < nbe; i++) be[fill[ev[5 * i]]++] = i, be[fill[ev[5 * i + 1]]++] = i;
  PetscCall(PetscFree(fill));
  PetscCall(PetscCalloc1((size_t)nbe + 1, &ecount)); /* used flags */
  /* corner: degree != 2 or the two edges separate different patch pairs */
  unsigned char *corner;
  PetscCall(PetscCalloc1((size_t)s->np + 1, &corner));
  for (LmInt v = 0; v < s->np; v++) {
    LmInt deg = bs[v + 1] - bs[v];
    if (!deg) continue;
    if (deg != 2) corner[v] = 1;
    else {
      LmInt i = be[bs[v]], j = be[bs[v] + 1];
      LmInt a0 = PetscMin(ev[5 * i + 2], ev[5 * i + 3]), a1 = PetscMax(ev[5 * i + 2], ev[5 * i + 3]);
      LmInt b0 = PetscMin(ev[5 * j + 2], ev[5 * j + 3]), b1 = PetscMax(ev[5 * j + 2], ev[5 * j + 3]);
      if (a0 != b0 || a1 != b1) corner[v] = 1;
    }
  }
  PetscCall(PetscMalloc1(ccap, &cs));
  cvcap = 2 * nbe + 16;
  PetscCall(PetscMalloc1(cvcap, &cvv));
  PetscCall(PetscMalloc1(nbe + 2, &cvs));
  cvs[0] = 0;
  for (int pass = 0; pass < 2; pass++)
    for (LmInt i0 = 0; i0 < nbe; i0++) {
      if (ecount[i0]) continue;
      LmInt start;
      if (pass == 0) {
        if (corner[ev[5 * i0]]) start = ev[5 * i0];
        else if (corner[ev[5 * i0 + 1]]) start = ev[5 * i0 + 1];
        else continue;
      } else start = ev[5 * i0];
      /* walk */
      if (nc >= ccap) {
        Curve *n;
        PetscCall(PetscMalloc1(2 * ccap, &n));
        PetscCall(PetscArraycpy(n, cs, nc));
        PetscCall(PetscFree(cs));
        cs = n;
        ccap *= 2;
      }
      Curve *c = &cs[nc];
      PetscCall(PetscMemzero(c, sizeof(*c)));
      c->pa = ev[5 * i0 + 2];
      c->pb = ev[5 * i0 + 3];
      LmInt v = start, e = i0;
      cvv[ncv++] = v;
      for (;;) {
        ecount[e] = 1;
        LmInt w   = ev[5 * e] == v ? ev[5 * e + 1] : ev[5 * e];
        if (ncv + 2 >= cvcap) {
          LmInt *n;
          PetscCall(PetscMalloc1(2 * cvcap, &n));
          PetscCall(PetscArraycpy(n, cvv, ncv));
          PetscCall(PetscFree(cvv));
          cvv = n;
          cvcap *= 2;
        }
        cvv[ncv++] = w;
        if (corner[w] || w == start) break;
        LmInt next = -1;
        for (LmInt k = bs[w]; k < bs[w + 1]; k++)
          if (!ecount[be[k]]) next = be[k];
        if (next < 0) break;
        v = w;
        e = next;
      }
      nc++;
      cvs[nc] = ncv;
    }
  PetscCall(PetscFree(corner));
  PetscCall(PetscFree(ecount));
  PetscCall(PetscFree(bs));
  PetscCall(PetscFree(be));
  PetscCall(PetscFree(ev));
  *ncurves  = nc;
  *curves   = cs;
  *cv_start = cvs;
  *cv       = cvv;
  PetscFunctionReturn(0);
}

/* a triangle of s holding edge (a,b) (either direction) among the triangles of vertex a */
static LmInt edge_triangle(const LmProjector *pr, LmInt a, LmInt b, int *ka, int *kb)
{
  const LmSurface s = pr->in;
  for (LmInt j = pr->vtstart[a]; j < pr->vtstart[a + 1]; j++) {
    LmInt t = pr->vt[j];
    int   ia = -1, ib = -1;
    for (int k = 0; k < 3; k++) {
      if (s->tri[3 * t + k] == a) ia = k;
      if (s->tri[3 * t + k] == b) ib = k;
    }
    if (ia >= 0 && ib >= 0) {
      *ka = ia;
      *kb = ib;
      return t;
    }
  }
  return -1;
}

/* discretise all curves with the size field; corners shared through vgid[] (input vertex -> output) */
static PetscErrorCode discretise_curves(LmSurface s, LmSizeField sf, double hscale, const LmProjector *pr, const LmInt *tagpart, LmInt nc, Curve *cs, const LmInt *cvs, const LmInt *cvv, OutPts *o, LmInt *vgid)
{
  PetscFunctionBegin;
  for (LmInt c = 0; c < nc; c++) {
    Curve       *C = &cs[c];
    const LmInt *w = cvv + cvs[c];
    LmInt        m = cvs[c + 1] - cvs[c]; /* input vertices on the curve */
    double      *cum;
    PetscBool    closed = w[0] == w[m - 1];
    /* open boundary or a tag change: the vertices are held fixed later */
    unsigned char fixed = C->pb < 0 || tagpart[C->pa] != tagpart[C->pb];
    PetscCall(PetscMalloc1(m, &cum));
    cum[0] = 0;
    for (LmInt i = 1; i < m; i++) {
      double mid[3];
      for (int k = 0; k < 3; k++) mid[k] = 0.5 * (s->xyz[3 * w[i - 1] + k] + s->xyz[3 * w[i] + k]);
      cum[i] = cum[i - 1] + LmDist3(s->xyz + 3 * w[i - 1], s->xyz + 3 * w[i]) / (hscale * LmSizeFieldEvaluate(sf, mid));
    }
    LmInt n = (LmInt)floor(cum[m - 1] + 0.5);
    n       = PetscMax(n, closed ? 3 : 2);
    if (m == 2 && !closed) n = PetscMax(n, 2);
    C->np = n + 1;
    PetscCall(PetscMalloc4(C->np, &C->gid, C->np, &C->ea, C->np, &C->eb, C->np, &C->t));
    LmInt seg = 1;
    for (LmInt k = 0; k <= n; k++) {
      if (k == 0 || k == n) {
        LmInt v = k == 0 ? w[0] : w[m - 1];
        if (vgid[v] < 0) {
          int   ka, kb;
          LmInt t = edge_triangle(pr, v, k == 0 ? w[1] : w[m - 2], &ka, &kb);
          PetscCall(outpts_add(o, s->xyz + 3 * v, t, 0, &vgid[v]));
        }
        C->gid[k] = vgid[v];
        if (fixed) o->fixed[vgid[v]] = 1; /* a corner on an open or tag boundary */
        C->ea[k] = C->eb[k] = v;
        C->t[k]             = 0;
        continue;
      }
      double target = cum[m - 1] * k / n;
      while (seg < m - 1 && cum[seg] < target) seg++;
      double len = cum[seg] - cum[seg - 1], tt = len > 0 ? (target - cum[seg - 1]) / len : 0.5;
      tt        = PetscClipInterval(tt, 0, 1);
      LmInt a = w[seg - 1], b = w[seg];
      double x[3];
      for (int i = 0; i < 3; i++) x[i] = (1 - tt) * s->xyz[3 * a + i] + tt * s->xyz[3 * b + i];
      int   ka, kb;
      LmInt t = edge_triangle(pr, a, b, &ka, &kb);
      PetscCall(outpts_add(o, x, t, fixed, &C->gid[k]));
      C->ea[k] = a;
      C->eb[k] = b;
      C->t[k]  = tt;
    }
    {
      double dmin = PETSC_MAX_REAL;
      for (LmInt k = 1; k < C->np; k++) dmin = PetscMin(dmin, LmDist3(o->xyz + 3 * C->gid[k], o->xyz + 3 * C->gid[k - 1]));
      PetscCall(PetscInfo(NULL, "curve %d: patches %d|%d, %d input vertices (%d..%d) from (%g, %g, %g), %d points, length %g h, min spacing %g%s\n", (int)c, (int)C->pa, (int)C->pb, (int)m, (int)w[0], (int)w[m - 1], s->xyz[3 * w[0]], s->xyz[3 * w[0] + 1], s->xyz[3 * w[0] + 2], (int)C->np, cum[m - 1], dmin, fixed ? ", fixed" : ""));
    }
    PetscCall(PetscFree(cum));
  }
  PetscFunctionReturn(0);
}

typedef struct {
  LmInt  n, cap;
  LmInt *tri, *tag;
} OutTris;

static PetscErrorCode outtris_add(OutTris *o, LmInt a, LmInt b, LmInt c, LmInt tag)
{
  PetscFunctionBegin;
  if (o->n >= o->cap) {
    LmInt  cap = PetscMax(1024, 2 * o->cap), *t, *g;
    PetscCall(PetscMalloc2(3 * (size_t)cap, &t, (size_t)cap, &g));
    if (o->n) {
      PetscCall(PetscArraycpy(t, o->tri, 3 * o->n));
      PetscCall(PetscArraycpy(g, o->tag, o->n));
    }
    PetscCall(PetscFree2(o->tri, o->tag));
    o->tri = t, o->tag = g, o->cap = cap;
  }
  o->tri[3 * o->n] = a, o->tri[3 * o->n + 1] = b, o->tri[3 * o->n + 2] = c;
  o->tag[o->n++]   = tag;
  PetscFunctionReturn(0);
}

/* mesh one patch in its parameter plane */
/* Patches of every boundary point (CSR over the output ids of the curve points): the patches on both
   sides of each curve through it (corners collect all their curves' patches). */
typedef struct {
  LmInt  n;
  LmInt *start, *patch;
} PointPatches;

static PetscErrorCode point_patches_build(LmInt nc, const Curve *cs, LmInt nbpts, PointPatches *pp)
{
  LmInt *fill;

  PetscFunctionBegin;
  pp->n = nbpts;
  PetscCall(PetscCalloc1((size_t)nbpts + 1, &pp->start));
  for (LmInt c = 0; c < nc; c++)
    for (LmInt k = 0; k < cs[c].np; k++) pp->start[cs[c].gid[k] + 1] += 2;
  for (LmInt i = 0; i < nbpts; i++) pp->start[i + 1] += pp->start[i];
  PetscCall(PetscMalloc1((size_t)pp->start[nbpts] + 1, &pp->patch));
  PetscCall(PetscMalloc1((size_t)nbpts + 1, &fill));
  PetscCall(PetscArraycpy(fill, pp->start, nbpts));
  for (LmInt c = 0; c < nc; c++)
    for (LmInt k = 0; k < cs[c].np; k++) {
      LmInt g = cs[c].gid[k];
      pp->patch[fill[g]++] = cs[c].pa;
      pp->patch[fill[g]++] = cs[c].pb; /* -1 on an open boundary */
    }
  PetscCall(PetscFree(fill));
  PetscFunctionReturn(0);
}

static PetscErrorCode point_patches_free(PointPatches *pp)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(pp->start));
  PetscCall(PetscFree(pp->patch));
  PetscFunctionReturn(0);
}

/* do output boundary points a and b both lie on the boundary of a patch other than `which`?  Then an
   edge (a,b) inside `which` could also be an edge of that patch: the two patches' triangles would meet
   along it (a non-manifold edge, or a pinch of the surface) */
static PetscBool shared_elsewhere(const PointPatches *pp, LmInt which, LmInt a, LmInt b)
{
  if (a < 0 || b < 0 || a >= pp->n || b >= pp->n) return PETSC_FALSE;
  for (LmInt i = pp->start[a]; i < pp->start[a + 1]; i++) {
    LmInt q = pp->patch[i];
    if (q < 0 || q == which) continue;
    for (LmInt j = pp->start[b]; j < pp->start[b + 1]; j++)
      if (pp->patch[j] == q) return PETSC_TRUE;
  }
  return PETSC_FALSE;
}

/* Split every edge of the patch's triangulation that joins two boundary points shared with another
   patch (an interior chord of `which` that the other patch may use too) by inserting its parameter-
   plane midpoint: the midpoint lies inside the circumcircles of both triangles on the edge, so the
   Bowyer-Watson cavity removes the edge.  Repeated until no such edge is left. */
static PetscErrorCode split_shared_chords(LmDel2 *d, const LmMapBack *mb, const PointPatches *pp, LmInt which, LmInt *nsplit)
{
  PetscFunctionBegin;
  *nsplit = 0;
  for (int round = 0; round < 8; round++) {
    LmInt n = 0, nt = d->nt;
    for (LmInt t = 0; t < nt; t++) {
      if (d->dead[t] || !d->inside[t]) continue;
      for (int i = 0; i < 3; i++) {
        LmInt a = d->t[3 * t + (i + 1) % 3], b = d->t[3 * t + (i + 2) % 3], id;
        if (d->cons[3 * t + i] || a < 3 || b < 3) continue;
        if (!shared_elsewhere(pp, which, d->gid[a], d->gid[b])) continue;
        double uv[2] = {0.5 * (d->uv[2 * a] + d->uv[2 * b]), 0.5 * (d->uv[2 * a + 1] + d->uv[2 * b + 1])}, F[4], X[3], bq[3];
        LmInt  hq;
        LmMapBackEval(mb, uv, X, &hq, bq);
        LmMapBackMetric(mb, uv, F);
        PetscCall(LmDel2Insert(d, uv, PETSC_TRUE, F, X, 0, &id));
        if (id >= 0) {
          d->host[id] = hq;
          for (int k = 0; k < 3; k++) d->bary[3 * id + k] = bq[k];
          n++;
        } else PetscCall(PetscInfo(NULL, "patch %d: shared chord (%d, %d) not split\n", (int)which, (int)d->gid[a], (int)d->gid[b]));
        break; /* t was replaced by the cavity */
      }
    }
    *nsplit += n;
    if (!n) break;
  }
  PetscFunctionReturn(0);
}

/* mesh_patch's output: the new interior points (no) and the triangles (ot), whose vertex ids are the
   output ids of boundary points (>= 0) or -3 - i for the patch's new point i; merged in patch order */
static PetscErrorCode mesh_patch(LmRemesh r, LmSurface s, LmInt which, PatchMap *q, LmInt nc, const Curve *cs, const PointPatches *pp, LmInt *g2l, LmInt *k_of_gid, const OutPts *o, OutPts *no, OutTris *ot, PetscBool *ok)
{
  LmDel2    d;
  LmMapBack mb;
  double    bb[4] = {PETSC_MAX_REAL, PETSC_MAX_REAL, -PETSC_MAX_REAL, -PETSC_MAX_REAL};
  LmInt     nins = 0, *ins, nfail_patch = 0;
  LmInt    *nfail = &nfail_patch;
  PetscFunctionBegin;
  for (LmInt v = 0; v < q->p.nv; v++) {
    g2l[q->p.gv[v]] = v;
    bb[0]           = PetscMin(bb[0], q->uv[2 * v]);
    bb[1]           = PetscMin(bb[1], q->uv[2 * v + 1]);
    bb[2]           = PetscMax(bb[2], q->uv[2 * v]);
    bb[3]           = PetscMax(bb[3], q->uv[2 * v + 1]);
  }
  PetscCall(LmDel2Create(bb, &d));
  PetscCall(LmMapBackCreate(&q->p, q->uv, &mb));
  /* boundary points of every curve of this patch */
  LmInt cnt = 0;
  for (LmInt c = 0; c < nc; c++)
    if (cs[c].pa == which || cs[c].pb == which) cnt += cs[c].np;
  PetscCall(PetscMalloc1(cnt + 1, &ins));
  for (LmInt c = 0; c < nc; c++) {
    if (cs[c].pa != which && cs[c].pb != which) continue;
    for (LmInt k = 0; k < cs[c].np; k++) {
      LmInt g = cs[c].gid[k];
      if (k_of_gid[g] >= 0) continue;
      double uv[2];
      LmInt  la = g2l[cs[c].ea[k]], lb = g2l[cs[c].eb[k]], id;
      double t  = cs[c].t[k];
      uv[0]     = (1 - t) * q->uv[2 * la] + t * q->uv[2 * lb];
      uv[1]     = (1 - t) * q->uv[2 * la + 1] + t * q->uv[2 * lb + 1];
      double F[4];
      LmMapBackMetric(&mb, uv, F);
      PetscCall(LmDel2Insert(&d, uv, PETSC_FALSE, F, NULL, 0, &id));
      if (id < 0) {
        if (r->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "remesh: patch %d: boundary point (%g, %g) not inserted\n", (int)which, uv[0], uv[1]));
        (*nfail)++;
        continue;
      }
      d.gid[id] = g;
      for (int i = 0; i < 3; i++) d.xyz[3 * id + i] = o->xyz[3 * g + i];
      d.host[id]  = o->host[g];
      k_of_gid[g] = id;
      ins[nins++] = g;
    }
  }
  for (LmInt c = 0; c < nc; c++) {
    if (cs[c].pa != which && cs[c].pb != which) continue;
    for (LmInt k = 0; k + 1 < cs[c].np; k++) {
      LmInt     a = k_of_gid[cs[c].gid[k]], b = k_of_gid[cs[c].gid[k + 1]];
      PetscBool ok;
      if (a < 0 || b < 0) continue;
      PetscCall(LmDel2Recover(&d, a, b, &ok));
      if (!ok && r->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "remesh: patch %d: segment (%g, %g)-(%g, %g) not recovered\n", (int)which, d.uv[2 * a], d.uv[2 * a + 1], d.uv[2 * b], d.uv[2 * b + 1]));
      if (!ok) (*nfail)++;
    }
  }
  PetscCall(LmDel2Classify(&d));
  PetscCall(LmPlanarRefine(&d, &mb, r->sf, 1.0, r->mesher == LM_REMESH_MESHER_FRONTAL, 50 * q->p.ntri + 100000));
  {
    LmInt nsplit;
    PetscCall(split_shared_chords(&d, &mb, pp, which, &nsplit));
    if (nsplit) PetscCall(PetscInfo(NULL, "patch %d: %d chords between points shared with another patch split\n", (int)which, (int)nsplit));
  }
  {
    double ain = 0, aout = 0;
    for (LmInt t = 0; t < q->p.ntri; t++) {
      const LmInt *v = q->p.tri + 3 * t;
      double       e1[3], e2[3], c[3];
      LmSub3(q->p.xyz + 3 * v[1], q->p.xyz + 3 * v[0], e1);
      LmSub3(q->p.xyz + 3 * v[2], q->p.xyz + 3 * v[0], e2);
      LmCross3(e1, e2, c);
      ain += 0.5 * LmNorm3(c);
    }
    for (LmInt t = 0; t < d.nt; t++) {
      if (d.dead[t] || !d.inside[t]) continue;
      LmInt  a = d.t[3 * t], b = d.t[3 * t + 1], c = d.t[3 * t + 2];
      double e1[3], e2[3], n[3];
      if (a < 3 || b < 3 || c < 3) continue;
      LmSub3(d.xyz + 3 * b, d.xyz + 3 * a, e1);
      LmSub3(d.xyz + 3 * c, d.xyz + 3 * a, e2);
      LmCross3(e1, e2, n);
      aout += 0.5 * LmNorm3(n);
    }
    /* the patch must be covered: every boundary point and segment in, and each boundary segment with
       exactly one inside triangle (the inside region is then the polygon of the patch's boundary, so
       the one-to-one map covers the patch).  The 3D area is only reported: chords of coarse or
       staircase boundaries cut corners of small, strongly curved patches (phantom arch, harmonic
       map: a 6-triangle patch covered at 0.44 of its area, a 41-triangle one at 1.68) */
    LmInt nseg = 0, ncons_in = 0, nbad_side = 0;
    for (LmInt c = 0; c < nc; c++)
      if (cs[c].pa == which || cs[c].pb == which)
        for (LmInt k = 0; k + 1 < cs[c].np; k++) nseg += cs[c].gid[k] != cs[c].gid[k + 1];
    for (LmInt t = 0; t < d.nt; t++) {
      if (d.dead[t] || !d.inside[t]) continue;
      for (int i = 0; i < 3; i++) {
        if (!d.cons[3 * t + i]) continue;
        LmInt u = d.nb[3 * t + i];
        ncons_in++;
        if (u >= 0 && !d.dead[u] && d.inside[u]) nbad_side++;
      }
    }
    *ok = nfail_patch == 0 && ncons_in == nseg && nbad_side == 0 && nseg > 0;
    PetscCall(PetscInfo(NULL, "patch %d: %d boundary segments, %d on inside triangles (%d inside on both sides), %d failures, area %g of %g\n", (int)which, (int)nseg, (int)ncons_in, (int)nbad_side, (int)nfail_patch, aout, ain));
    if (!*ok && r->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "remesh: patch %d: %d failures, area %g of %g\n", (int)which, (int)nfail_patch, aout, ain));
  }
  if (*ok)
    for (LmInt k = 3; k < d.np; k++) {
      if (d.gid[k] >= 0) continue;
      LmInt li;
      PetscCall(outpts_add(no, d.xyz + 3 * k, d.host[k], 0, &li));
      d.gid[k] = -3 - li;
    }
  if (*ok)
    for (LmInt t = 0; t < d.nt; t++) {
      if (d.dead[t] || !d.inside[t]) continue;
      LmInt a = d.t[3 * t], b = d.t[3 * t + 1], c = d.t[3 * t + 2];
      if (a < 3 || b < 3 || c < 3) continue;
      PetscCall(outtris_add(ot, d.gid[a], d.gid[b], d.gid[c], q->p.tag));
    }
  if (r->verbose) {
    LmInt cntt = 0;
    for (LmInt t = 0; t < d.nt; t++) cntt += !d.dead[t] && d.inside[t];
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "remesh: patch %d: %d input triangles, %d boundary points, %d points, %d triangles\n", (int)which, (int)q->p.ntri, (int)nins, (int)d.np - 3, (int)cntt));
  }
  for (LmInt i = 0; i < nins; i++) k_of_gid[ins[i]] = -1;
  for (LmInt v = 0; v < q->p.nv; v++) g2l[q->p.gv[v]] = -1;
  PetscCall(PetscFree(ins));
  PetscCall(LmMapBackFree(&mb));
  PetscCall(LmDel2Free(&d));
  PetscFunctionReturn(0);
}

/* Short contacts with a fixed line (an open boundary or a tag line such as a cap rim): a patch that
   touches the line along a curve shorter than h/2 leaves two fixed corners that close together, so the
   output keeps an edge far below h there (coronary tree outlets: a 0.09 edge, kappa 0.19; phantom arch
   inlet: a flat triangle).  The patch's triangles on that curve are given to a neighbouring patch of the
   same tag across one of their other edges, when both patches stay discs (genus 0, one boundary loop).
   redo[p] marks the patches whose map must be recomputed.  L is kept in step with part. */
static PetscErrorCode absorb_short_contacts(LmRemesh r, LmSurface s, LmInt *part, LmInt npart, LmPartLists *L, double hscale, unsigned char *redo, LmInt *nmoved)
{
  LmInt  nc, *cvs, *cvv, *vs, *vt, *fill;
  Curve *cs;
  unsigned char *touched;

  PetscFunctionBegin;
  *nmoved = 0;
  PetscCall(trace_curves(s, part, &nc, &cs, &cvs, &cvv));
  PetscCall(PetscMalloc1((size_t)s->np + 1, &vs));
  PetscCall(PetscMalloc1(3 * (size_t)s->ntri + 1, &vt));
  PetscCall(PetscMalloc1((size_t)s->np + 1, &fill));
  LmVertexTriangles(s->np, s->ntri, s->tri, vs, vt, fill);
  PetscCall(PetscFree(fill));
  PetscCall(PetscCalloc1((size_t)npart + 1, &touched));
  for (LmInt c = 0; c < nc; c++) {
    const LmInt *w = cvv + cvs[c];
    LmInt        m = cvs[c + 1] - cvs[c], pa = cs[c].pa, pb = cs[c].pb;
    if (m < 2 || pa < 0 || pa >= npart || !L->cnt[pa]) continue;
    LmInt tagA = s->tag[L->tri[pa][0]];
    if (pb >= 0 && (pb >= npart || !L->cnt[pb] || s->tag[L->tri[pb][0]] == tagA)) continue; /* not a fixed line */
    double len = 0;
    for (LmInt i = 1; i < m; i++) {
      double mid[3];
      for (int k = 0; k < 3; k++) mid[k] = 0.5 * (s->xyz[3 * w[i - 1] + k] + s->xyz[3 * w[i] + k]);
      len += LmDist3(s->xyz + 3 * w[i - 1], s->xyz + 3 * w[i]) / (hscale * LmSizeFieldEvaluate(r->sf, mid));
    }
    if (len >= 0.5 || w[0] == w[m - 1]) continue;
    for (int side = 0; side < 6; side++) {
      /* P = pa or pb with the triangles on the curve (side 0, 1), or with also P's fan of the curve's
         first (2, 3) or last (4, 5) vertex X, given to the patch on the far side of that fan */
      LmInt P = side % 2 ? pb : pa, Q = -1, nt = 0, mv[64], X = side < 2 ? -1 : (side < 4 ? w[0] : w[m - 1]);
      if (P < 0 || touched[P]) continue;
      PetscBool okside = PETSC_TRUE;
      /* P's triangles on the curve's edges (and around X), and the receiving patch */
      for (LmInt i = 0; i < m && okside; i++)
        for (LmInt j = vs[w[i]]; j < vs[w[i] + 1]; j++) {
          LmInt t = vt[j];
          int   hb = 0;
          if (part[t] != P) continue;
          for (int k = 0; k < 3; k++) hb |= (i + 1 < m && s->tri[3 * t + k] == w[i + 1]);
          if (!hb && w[i] != X) continue;
          int dup = 0;
          for (LmInt q = 0; q < nt; q++) dup |= mv[q] == t;
          if (dup) continue;
          if (nt >= 64) {
            okside = PETSC_FALSE;
            break;
          }
          mv[nt++] = t;
        }
      if (X >= 0 && nt > 0)
        for (LmInt j = vs[X]; j < vs[X + 1] && Q < 0; j++) {
          LmInt u = vt[j];
          if (part[u] != P && s->tag[u] == s->tag[mv[0]] && !touched[part[u]]) Q = part[u];
        }
      else
        for (LmInt q = 0; q < nt; q++)
          for (int e = 0; e < 3; e++) {
            LmInt u = s->nbr[3 * mv[q] + e];
            if (u < 0 || part[u] == P || s->tag[u] != s->tag[mv[q]] || touched[part[u]]) continue;
            if (Q < 0) Q = part[u];
          }
      if (!okside || Q < 0 || nt == 0 || nt >= L->cnt[P]) continue;
      /* new lists of P and Q */
      LmInt *lp, *lq, np_ = 0, nq = 0;
      PetscCall(PetscMalloc1(L->cnt[P] + 1, &lp));
      PetscCall(PetscMalloc1(L->cnt[Q] + nt + 1, &lq));
      for (LmInt i = 0; i < L->cnt[P]; i++) {
        int isv = 0;
        for (LmInt q = 0; q < nt; q++) isv |= mv[q] == L->tri[P][i];
        if (!isv) lp[np_++] = L->tri[P][i];
      }
      for (LmInt i = 0; i < L->cnt[Q]; i++) lq[nq++] = L->tri[Q][i];
      for (LmInt q = 0; q < nt; q++) lq[nq++] = mv[q];
      PetscBool good = PETSC_TRUE;
      for (int k = 0; k < 2 && good; k++) {
        LmPatch pt;
        LmInt   chi, genus;
        PetscCall(LmPatchBuild(s, k ? nq : np_, k ? lq : lp, &pt));
        LmPatchGenus(&pt, &chi, &genus);
        good = genus == 0 && pt.nloops == 1;
        PetscCall(LmPatchFree(&pt));
      }
      if (!good) {
        PetscCall(PetscInfo(NULL, "short contact: patch %d -> %d would not keep both discs\n", (int)P, (int)Q));
        PetscCall(PetscFree(lp));
        PetscCall(PetscFree(lq));
        continue;
      }
      for (LmInt q = 0; q < nt; q++) part[mv[q]] = Q;
      PetscCall(PetscFree(L->tri[P]));
      PetscCall(PetscFree(L->tri[Q]));
      L->tri[P] = lp, L->cnt[P] = np_;
      L->tri[Q] = lq, L->cnt[Q] = nq;
      redo[P] = redo[Q] = touched[P] = touched[Q] = 1;
      *nmoved += nt;
      PetscCall(PetscInfo(NULL, "patch %d touches a fixed line over %g h only: %d triangles given to patch %d\n", (int)P, len, (int)nt, (int)Q));
      break;
    }
  }
  PetscCall(PetscFree(touched));
  PetscCall(PetscFree(vs));
  PetscCall(PetscFree(vt));
  PetscCall(PetscFree(cs));
  PetscCall(PetscFree(cvs));
  PetscCall(PetscFree(cvv));
  PetscFunctionReturn(0);
}

/* one patch's aspect ratio for the report (a task) */
typedef struct {
  LmSurface       s;
  const PatchMap *pm;
  const LmInt    *ids;
  double         *aspect;
} AspectCtx;

static PetscErrorCode aspect_task(void *ctx, LmInt k, LmInt thread)
{
  AspectCtx *c = (AspectCtx *)ctx;
  LmInt      p = c->ids[k];

  PetscFunctionBegin;
  PetscCall(LmPartitionAspect(c->s, c->pm[p].p.ntri, c->pm[p].p.gtri, &c->aspect[p]));
  PetscFunctionReturn(0);
}

/* one patch's planar mesh (a task): with its map, or with Tutte's map when that does not cover it */
typedef struct {
  OutPts    pts;
  OutTris   tris;
  PetscBool ok;
  LmInt     fallback;
} MeshResult;
typedef struct {
  LmRemesh            r;
  LmSurface           s;
  PatchMap           *pm;
  LmInt               nc;
  const Curve        *cs;
  const PointPatches *pp;
  const OutPts       *o;
  const LmInt        *ids;
  MeshResult         *res;
  LmInt             **g2l, **kog; /* per thread scratch, all -1 */
} MeshCtx;

static PetscErrorCode mesh_task(void *ctx, LmInt k, LmInt thread)
{
  MeshCtx    *c = (MeshCtx *)ctx;
  LmInt       p = c->ids[k];
  MeshResult *m = &c->res[k];

  PetscFunctionBegin;
  PetscCall(mesh_patch(c->r, c->s, p, &c->pm[p], c->nc, c->cs, c->pp, c->g2l[thread], c->kog[thread], c->o, &m->pts, &m->tris, &m->ok));
  if (!m->ok) { /* fall back to Tutte's map: a convex boundary polygon, one-to-one (Floater) */
    LmInt  nf;
    double dist;
    PetscCall(LmHarmonicMap(&c->pm[p].p, LM_WEIGHTS_UNIFORM, c->r->solver, c->pm[p].uv));
    PetscCall(LmMapCheck(&c->pm[p].p, c->pm[p].uv, &nf, &dist));
    m->fallback = 1;
    PetscCall(mesh_patch(c->r, c->s, p, &c->pm[p], c->nc, c->cs, c->pp, c->g2l[thread], c->kog[thread], c->o, &m->pts, &m->tris, &m->ok));
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmRemeshApply(LmRemesh r, LmSurface in, LmSurface *out)
{
  LmSurface         s;
  LmSurfaceTopology topo;
  LmInt            *part, npart, pmcap = 0;
  PatchMap         *pm = NULL;
  LmProjector       pr;
  PetscLogDouble    t0, t1;
  double            hscale = 1;

  PetscFunctionBegin;
  PetscCall(PetscTime(&t0));
  double c0 = cpu_now(), c1;
  PetscCall(PetscMemzero(&r->rep, sizeof(r->rep)));
  /* worker threads only where nothing global of PETSc is touched: the planar meshing, the aspect ratios
     and the direct CHOLMOD solves (KSP map solves stay on the calling thread, map_patches), and no
     -info, -log_view, -malloc_debug or -remesh_verbose output from the patches */
  {
    /* auto: threads only for big inputs -- below, the maps and planar meshes take a few tenths of a
       second and a second thread mostly adds CPU time (arch phantom 112k: 1.55 vs 1.51 s CPU, loaded) */
    LmInt nth = r->nthreads ? r->nthreads : (in->ntri >= 250000 ? LmTasksDefaultThreads() : 1);
    PetscCall(LmTasksThreads(!r->verbose ? nth : 1, &r->nthreads_used));
  }
  r->rep.nthreads = r->nthreads_used;
  PetscCheck(in->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: nothing to remesh (no triangles)", in->name);
  PetscCall(LmSurfaceCheck(in));
  PetscCall(LmSurfaceDuplicate(in, &s));
  PetscCall(LmSurfaceWeldExact(s, NULL));
  PetscCall(LmSurfaceComputeTopology(s, &topo));
  PetscCheck(topo.nnonmanifold_edges == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: %d non-manifold edges; run `lumen repair` first", in->name, (int)topo.nnonmanifold_edges);
  PetscCheck(topo.ninconsistent_edges == 0, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: %d inconsistently oriented edges; run `lumen repair` first", in->name, (int)topo.ninconsistent_edges);
  r->rep.ntri_in = in->ntri;
  if (r->smooth > 0) {
    double lo[3], hi[3];
    for (int i = 0; i < 3; i++) lo[i] = PETSC_MAX_REAL, hi[i] = -PETSC_MAX_REAL;
    for (LmInt v = 0; v < s->np; v++)
      for (int i = 0; i < 3; i++) lo[i] = PetscMin(lo[i], s->xyz[3 * v + i]), hi[i] = PetscMax(hi[i], s->xyz[3 * v + i]);
    PetscCall(LmTaubinSmooth(s, r->smooth, 0.5, -0.53, r->smooth_max * LmDist3(lo, hi), &r->rep.smooth_move));
  }
  PetscCall(LmSurfaceBuildAdjacency(s));
  /* size */
  {
    double h = r->h;
    if (!(h > 0)) h = sqrt(4 * topo.area / (sqrt(3.0) * r->ntarget));
    PetscLogDouble ts0, ts1;
    double         cs0 = cpu_now();
    PetscCall(PetscTime(&ts0));
    PetscCall(LmSizeFieldSetUniform(r->sf, h));
    PetscCall(LmSizeFieldBuild(r->sf, s));
    r->rep.h = h;
    if (!(r->h > 0) && !LmSizeFieldIsUniform(r->sf)) {
      double n;
      PetscCall(LmSizeFieldIntegrate(r->sf, s, &n));
      hscale = sqrt(n / r->ntarget);
    }
    PetscCall(PetscTime(&ts1));
    r->rep.t_sizefield = ts1 - ts0;
    r->rep.c_sizefield = cpu_now() - cs0;
  }
  /* partition and maps */
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &part));
  LmPartLists L;
  r->minarea = 8 * r->rep.h * r->rep.h * hscale * hscale; /* about 18 output triangles */
  PetscCall(LmPartitionSurface(s, r->maxaspect, r->minarea, r->maxtri, r->laplace_its, r->nthreads_used, part, &npart, &L));
  PetscCall(PetscTime(&t1));
  r->rep.t_partition = t1 - t0 - r->rep.t_sizefield;
  c1                 = cpu_now();
  r->rep.c_partition = c1 - c0 - r->rep.c_sizefield;
  PetscCall(map_patches(r, s, part, &npart, &L, NULL, 0, &pm, &pmcap));
  for (int round = 0; round < 3; round++) {
    unsigned char *redo;
    LmInt          nmoved, np0 = npart;
    PetscCall(PetscCalloc1((size_t)npart + 1, &redo));
    PetscCall(absorb_short_contacts(r, s, part, npart, &L, hscale, redo, &nmoved));
    if (nmoved) PetscCall(map_patches(r, s, part, &npart, &L, redo, np0, &pm, &pmcap));
    PetscCall(PetscFree(redo));
    if (!nmoved) break;
  }
  PetscCall(LmPartListsFree(&L));
  {
    PetscLogDouble t2;
    PetscCall(PetscTime(&t2));
    r->rep.t_map = t2 - t1;
    r->rep.c_map = cpu_now() - c1;
    c1           = cpu_now();
    t1           = t2;
  }
  double *aspects; /* the patches' aspect ratios for the report, as tasks */
  PetscCall(PetscCalloc1(npart + 1, &aspects));
  {
    AspectCtx ctx = {s, pm, NULL, aspects};
    LmInt    *ids, nid = 0;
    PetscCall(PetscMalloc1(npart + 1, &ids));
    for (LmInt p = 0; p < npart; p++)
      if (pm[p].valid) ids[nid++] = p;
    ctx.ids = ids;
    PetscCall(LmTasksRun(r->nthreads_used, nid, aspect_task, &ctx));
    PetscCall(PetscFree(ids));
  }
  for (LmInt p = 0; p < npart; p++)
    if (pm[p].valid) {
      LmInt  chi, genus;
      double asp = aspects[p];
      r->rep.npatches++;
      LmPatchGenus(&pm[p].p, &chi, &genus);
      if (genus == 0 && pm[p].p.nloops == 1) r->rep.npatches_genus0++;
      if (pm[p].weights == LM_WEIGHTS_POSITIVE) r->rep.npositive++;
      r->rep.aspect_max = PetscMax(r->rep.aspect_max, asp);
      if (asp > r->maxaspect) { /* kept whole only when too small to split (see LmPartitionSurface) */
        double area = 0;
        for (LmInt t = 0; t < pm[p].p.ntri; t++) {
          const LmInt *v = pm[p].p.tri + 3 * t;
          double       e1[3], e2[3], c[3];
          LmSub3(pm[p].p.xyz + 3 * v[1], pm[p].p.xyz + 3 * v[0], e1);
          LmSub3(pm[p].p.xyz + 3 * v[2], pm[p].p.xyz + 3 * v[0], e2);
          LmCross3(e1, e2, c);
          area += 0.5 * LmNorm3(c);
        }
        r->rep.naspect_over++;
        if (area <= r->minarea || pm[p].p.ntri < 16) r->rep.naspect_small++;
        if (r->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "remesh: patch %d: aspect ratio %.2f above %g, %d input triangles, area %.3g h^2\n", (int)p, asp, r->maxaspect, (int)pm[p].p.ntri, area / (r->rep.h * r->rep.h * hscale * hscale)));
      }
    }
  PetscCall(PetscFree(aspects));
  /* curves, meshing, optimisation; again with a corrected size if the count misses the target */
  PetscCall(LmProjectorCreate(s, &pr));
  LmInt  nc, *cvs, *cvv, *tagpart;
  Curve *cs;
  PetscCall(trace_curves(s, part, &nc, &cs, &cvs, &cvv));
  PetscCall(PetscMalloc1(npart + 1, &tagpart));
  for (LmInt t = 0; t < s->ntri; t++) tagpart[part[t]] = s->tag[t];
  LmSurface res = NULL;
  for (int attempt = 0; attempt < 4; attempt++) {
    OutPts  o  = {0};
    OutTris ot = {0};
    LmInt  *vgid, *g2l, *kog, nfail = 0;
    PetscCall(PetscMalloc2(s->np, &vgid, s->np, &g2l));
    for (LmInt v = 0; v < s->np; v++) vgid[v] = g2l[v] = -1;
    PetscCall(discretise_curves(s, r->sf, hscale, &pr, tagpart, nc, cs, cvs, cvv, &o, vgid));
    LmInt nbpts = o.np;
    PointPatches pp;
    PetscCall(point_patches_build(nc, cs, nbpts, &pp));
    PetscCall(PetscMalloc1(nbpts + 1, &kog));
    for (LmInt i = 0; i < nbpts; i++) kog[i] = -1;
    {
      double save = hscale;
      LmInt  nth = r->nthreads_used, nid = 0, *ids;
      PetscCall(LmSizeFieldScale(r->sf, hscale));
      MeshCtx ctx = {r, s, pm, nc, cs, &pp, &o, NULL, NULL, NULL, NULL};
      PetscCall(PetscMalloc1(npart + 1, &ids));
      for (LmInt p = 0; p < npart; p++)
        if (pm[p].valid) ids[nid++] = p;
      ctx.ids = ids;
      PetscCall(PetscCalloc1(nid + 1, &ctx.res));
      PetscCall(PetscMalloc2(nth, &ctx.g2l, nth, &ctx.kog));
      ctx.g2l[0] = g2l;
      ctx.kog[0] = kog;
      for (LmInt t = 1; t < nth; t++) {
        PetscCall(PetscMalloc1((size_t)s->np + 1, &ctx.g2l[t]));
        PetscCall(PetscMalloc1((size_t)nbpts + 1, &ctx.kog[t]));
        for (LmInt v = 0; v < s->np; v++) ctx.g2l[t][v] = -1;
        for (LmInt i = 0; i < nbpts; i++) ctx.kog[t][i] = -1;
      }
      PetscCall(LmTasksRun(nth, nid, mesh_task, &ctx));
      /* merge in patch order: the output numbering of the serial loop */
      for (LmInt k = 0; k < nid; k++) {
        MeshResult *m = &ctx.res[k];
        LmInt      *map;
        if (m->fallback && r->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "remesh: patch %d not covered with its map: Tutte fall-back\n", (int)ids[k]));
        r->rep.nfallback += m->fallback;
        nfail += !m->ok;
        PetscCall(PetscMalloc1(m->pts.np + 1, &map));
        for (LmInt i = 0; i < m->pts.np; i++) PetscCall(outpts_add(&o, m->pts.xyz + 3 * i, m->pts.host[i], 0, &map[i]));
        for (LmInt t = 0; t < m->tris.n; t++) {
          LmInt v[3];
          for (int j = 0; j < 3; j++) {
            LmInt g = m->tris.tri[3 * t + j];
            v[j]    = g >= 0 ? g : map[-3 - g];
          }
          PetscCall(outtris_add(&ot, v[0], v[1], v[2], m->tris.tag[t]));
        }
        PetscCall(PetscFree(map));
        PetscCall(PetscFree3(m->pts.xyz, m->pts.host, m->pts.fixed));
        PetscCall(PetscFree2(m->tris.tri, m->tris.tag));
      }
      for (LmInt t = 1; t < nth; t++) {
        PetscCall(PetscFree(ctx.g2l[t]));
        PetscCall(PetscFree(ctx.kog[t]));
      }
      PetscCall(PetscFree2(ctx.g2l, ctx.kog));
      PetscCall(PetscFree(ctx.res));
      PetscCall(PetscFree(ids));
      PetscCall(LmSizeFieldScale(r->sf, 1.0 / save));
    }
    for (LmInt c = 0; c < nc; c++) PetscCall(PetscFree4(cs[c].gid, cs[c].ea, cs[c].eb, cs[c].t));
    PetscCall(PetscFree(kog));
    PetscCall(point_patches_free(&pp));
    PetscCall(PetscFree2(vgid, g2l));
    PetscCheck(!nfail, PETSC_COMM_SELF, PETSC_ERR_LIB, "%s: %d patches could not be meshed in their parameter plane (even with Tutte's map)", in->name, (int)nfail);
    PetscCall(LmSurfaceDestroy(&res));
    PetscCall(LmSurfaceCreate(&res));
    PetscCall(LmSurfaceSetSize(res, o.np, ot.n));
    PetscCall(PetscArraycpy(res->xyz, o.xyz, 3 * o.np));
    PetscCall(PetscArraycpy(res->tri, ot.tri, 3 * ot.n));
    PetscCall(PetscArraycpy(res->tag, ot.tag, ot.n));
    PetscCall(LmTagTableCopy(&s->tags, &res->tags));
    PetscCall(PetscStrncpy(res->name, in->name, sizeof(res->name)));
    {
      PetscLogDouble t2;
      PetscCall(PetscTime(&t2));
      r->rep.t_mesh += t2 - t1;
      r->rep.c_mesh += cpu_now() - c1;
      c1 = cpu_now();
      t1 = t2;
    }
    LmInt         *vhost;
    unsigned char *vfixed;
    PetscCall(PetscMalloc1(o.np + 1, &vhost));
    PetscCall(PetscMalloc1(o.np + 1, &vfixed));
    PetscCall(PetscArraycpy(vhost, o.host, o.np));
    PetscCall(PetscArraycpy(vfixed, o.fixed, o.np));
    PetscCall(LmOptimise(res, &pr, r->sf, hscale, &vhost, &vfixed, r->optimise, &r->rep.nswaps));
    /* chord distance estimate: triangle centroids to the input */
    r->rep.dist_max = 0;
    for (LmInt t = 0; t < res->ntri; t++) {
      double c[3], x[3];
      LmInt  h = vhost[res->tri[3 * t]];
      for (int i = 0; i < 3; i++) c[i] = (res->xyz[3 * res->tri[3 * t] + i] + res->xyz[3 * res->tri[3 * t + 1] + i] + res->xyz[3 * res->tri[3 * t + 2] + i]) / 3;
      LmProjectorProject(&pr, c, &h, x);
      r->rep.dist_max = PetscMax(r->rep.dist_max, LmDist3(c, x));
    }
    PetscCall(PetscFree3(o.xyz, o.host, o.fixed));
    PetscCall(PetscFree(vhost));
    PetscCall(PetscFree(vfixed));
    PetscCall(LmSurfaceRemoveUnusedPoints(res, NULL)); /* vertices removed by the optimisation */
    PetscCall(PetscFree2(ot.tri, ot.tag));
    {
      PetscLogDouble t2;
      PetscCall(PetscTime(&t2));
      r->rep.t_optimise += t2 - t1;
      r->rep.c_optimise += cpu_now() - c1;
      c1 = cpu_now();
      t1 = t2;
    }
    if (r->h > 0) break;
    double ratio = (double)res->ntri / r->ntarget;
    if (PetscAbsReal(ratio - 1) <= 0.04) break;
    hscale *= sqrt(ratio);
    if (r->verbose) PetscCall(PetscPrintf(PETSC_COMM_SELF, "remesh: %d triangles for a target of %d: size scaled by %.4f\n", (int)res->ntri, (int)r->ntarget, sqrt(ratio)));
    /* curves are rediscretised from cvs/cvv with the new size */
  }
  PetscCall(PetscFree(cs));
  PetscCall(PetscFree(cvs));
  PetscCall(PetscFree(cvv));
  PetscCall(PetscFree(tagpart));
  r->rep.h *= hscale;
  r->rep.ntri_out = res->ntri;
  r->rep.np_out   = res->np;
  PetscCall(LmSurfaceKappa(res, &r->rep.kappa_min, &r->rep.kappa_mean));
  PetscCall(LmProjectorFree(&pr));
  for (LmInt p = 0; p < pmcap; p++)
    if (pm[p].valid) {
      PetscCall(LmPatchFree(&pm[p].p));
      PetscCall(PetscFree(pm[p].uv));
    }
  PetscCall(PetscFree(pm));
  PetscCall(PetscFree(part));
  PetscCall(LmSurfaceDestroy(&s));
  PetscCall(PetscTime(&t1));
  r->rep.t_total = t1 - t0;
  r->rep.c_total = cpu_now() - c0;
  *out           = res;
  PetscFunctionReturn(0);
}
