/* Test meshes: structured box (Kuhn split) and a graded pipe (extruded ring triangulation, prisms split by the
   minimum-vertex rule of Dompierre et al. 1999, "How to subdivide pyramids, prisms and hexahedra into tetrahedra"). */
#include "meshgen.h"
#include <math.h>
#include <stdlib.h>
#include <string.h>

typedef struct {
  LmInt v[3], tet, f;
} Face;

static int cmp_face(const void *a, const void *b)
{
  const Face *x = a, *y = b;
  for (int k = 0; k < 3; k++)
    if (x->v[k] != y->v[k]) return x->v[k] < y->v[k] ? -1 : 1;
  return 0;
}

PetscErrorCode LmTestBoundaryFromTets(LmVolume v, LmTestTagger tagger, void *ctx)
{
  const int tf[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
  Face     *f;
  size_t    nf = 4 * (size_t)v->ntet;

  PetscFunctionBegin;
  PetscCall(PetscMalloc1(nf, &f));
  for (LmInt t = 0; t < v->ntet; t++)
    for (int k = 0; k < 4; k++) {
      Face *F = &f[4 * t + k];
      for (int j = 0; j < 3; j++) F->v[j] = v->tet[4 * t + tf[k][j]];
      F->tet = t;
      F->f   = k;
      PetscCall(LmSortInt(3, F->v));
    }
  qsort(f, nf, sizeof(Face), cmp_face);
  for (size_t i = 0; i < nf;) {
    size_t j = i + 1;
    while (j < nf && !cmp_face(&f[i], &f[j])) j++;
    if (j == i + 1) {
      LmInt  c[3], tag;
      double cen[3] = {0, 0, 0};
      for (int k = 0; k < 3; k++) c[k] = v->tet[4 * f[i].tet + tf[f[i].f][k]];
      for (int k = 0; k < 3; k++)
        for (int d = 0; d < 3; d++) cen[d] += v->xyz[3 * c[k] + d] / 3;
      tag = tagger(cen, ctx);
      PetscCall(LmVolumeAddBoundaryTri(v, c, tag, NULL));
      if (!LmTagTableName(&v->face_tags, tag)) PetscCall(LmTagTableSetStandard(&v->face_tags, tag));
    }
    i = j;
  }
  PetscCall(PetscFree(f));
  PetscFunctionReturn(0);
}

static double orient(const double *a, const double *b, const double *c, const double *d)
{
  double e1[3], e2[3], e3[3], x[3];
  LmSub3(b, a, e1);
  LmSub3(c, a, e2);
  LmSub3(d, a, e3);
  LmCross3(e2, e3, x);
  return LmDot3(e1, x);
}

static PetscErrorCode add_tet(LmVolume v, LmInt a, LmInt b, LmInt c, LmInt d, LmInt region)
{
  LmInt t[4] = {a, b, c, d};
  PetscFunctionBegin;
  if (orient(&v->xyz[3 * a], &v->xyz[3 * b], &v->xyz[3 * c], &v->xyz[3 * d]) < 0) {
    t[2] = d;
    t[3] = c;
  }
  PetscCall(LmVolumeAddTet(v, t, region, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode LmTestBox(LmInt n, double a, LmTestTagger tagger, void *ctx, LmVolume *v)
{
  const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
#define VID(i, j, k) ((LmInt)(((k) * (n + 1) + (j)) * (n + 1) + (i)))

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(v));
  for (LmInt k = 0; k <= n; k++)
    for (LmInt j = 0; j <= n; j++)
      for (LmInt i = 0; i <= n; i++) {
        double x[3] = {a * i / n, a * j / n, a * k / n};
        PetscCall(LmVolumeAddPoint(*v, x, NULL));
      }
  for (LmInt k = 0; k < n; k++)
    for (LmInt j = 0; j < n; j++)
      for (LmInt i = 0; i < n; i++)
        for (int p = 0; p < 6; p++) {
          LmInt c[3] = {i, j, k}, path[4];
          path[0] = VID(c[0], c[1], c[2]);
          for (int s = 0; s < 3; s++) {
            c[perm[p][s]]++;
            path[s + 1] = VID(c[0], c[1], c[2]);
          }
          PetscCall(add_tet(*v, path[0], path[1], path[2], path[3], LM_REGION_FLUID_CORE));
        }
#undef VID
  PetscCall(LmTestBoundaryFromTets(*v, tagger, ctx));
  PetscFunctionReturn(0);
}

PetscErrorCode LmTestSplitPrism(LmVolume v, const LmInt p[6], LmInt region)
{
  const int rot[6][6] = {{0, 1, 2, 3, 4, 5}, {1, 2, 0, 4, 5, 3}, {2, 0, 1, 5, 3, 4}, {3, 5, 4, 0, 2, 1}, {4, 3, 5, 1, 0, 2}, {5, 4, 3, 2, 1, 0}};
  int       m = 0;
  LmInt     q[6];

  PetscFunctionBegin;
  for (int i = 1; i < 6; i++)
    if (p[i] < p[m]) m = i;
  for (int i = 0; i < 6; i++) q[i] = p[rot[m][i]];
  if (PetscMin(q[1], q[5]) < PetscMin(q[2], q[4])) {
    PetscCall(add_tet(v, q[0], q[1], q[2], q[5], region));
    PetscCall(add_tet(v, q[0], q[1], q[5], q[4], region));
  } else {
    PetscCall(add_tet(v, q[0], q[1], q[2], q[4], region));
    PetscCall(add_tet(v, q[0], q[4], q[2], q[5], region));
  }
  PetscCall(add_tet(v, q[0], q[4], q[5], q[3], region));
  PetscFunctionReturn(0);
}

typedef struct {
  double L, eps;
} PipeCtx;

static LmInt pipe_tag(const double c[3], void *ctx)
{
  PipeCtx *p = ctx;
  if (c[2] < p->eps) return LM_TAG_INLET;
  if (c[2] > p->L - p->eps) return LM_TAG_OUTLET0 + 1;
  return LM_TAG_WALL;
}

PetscErrorCode LmTestPipe(double R, double L, LmInt nr, LmInt nt, LmInt nz, LmVolume *v)
{
  LmInt   n2 = 1 + nr * nt, ntri = 0, *tri;
  PipeCtx ctx = {L, 1e-9 * L};

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(v));
  for (LmInt l = 0; l <= nz; l++) {
    double z = L * l / nz, x[3] = {0, 0, z};
    PetscCall(LmVolumeAddPoint(*v, x, NULL));
    for (LmInt k = 1; k <= nr; k++) {
      double s = (double)k / nr, r = R * (0.4 * s + 0.6 * sin(0.5 * PETSC_PI * s));
      for (LmInt i = 0; i < nt; i++) {
        double th = 2 * PETSC_PI * i / nt + (k % 2 ? 0 : PETSC_PI / nt);
        x[0]      = r * cos(th);
        x[1]      = r * sin(th);
        PetscCall(LmVolumeAddPoint(*v, x, NULL));
      }
    }
  }
  PetscCall(PetscMalloc1(3 * (size_t)nt * (2 * nr - 1), &tri));
#define RV(k, i) ((k) == 0 ? 0 : 1 + ((k) - 1) * nt + ((i) % nt))
  for (LmInt i = 0; i < nt; i++) {
    tri[3 * ntri] = 0;
    tri[3 * ntri + 1] = RV(1, i);
    tri[3 * ntri + 2] = RV(1, i + 1);
    ntri++;
  }
  for (LmInt k = 1; k < nr; k++)
    for (LmInt i = 0; i < nt; i++) {
      /* rings alternate by half a step: zigzag band between ring k and k+1 */
      LmInt a = RV(k, i), b = RV(k, i + 1), c, d;
      if (k % 2) { c = RV(k + 1, i); d = RV(k + 1, i + 1); tri[3 * ntri] = a; tri[3 * ntri + 1] = b; tri[3 * ntri + 2] = c; ntri++; tri[3 * ntri] = b; tri[3 * ntri + 1] = d; tri[3 * ntri + 2] = c; ntri++; }
      else { c = RV(k + 1, i + 1); d = RV(k + 1, i); tri[3 * ntri] = a; tri[3 * ntri + 1] = b; tri[3 * ntri + 2] = c; ntri++; tri[3 * ntri] = a; tri[3 * ntri + 1] = c; tri[3 * ntri + 2] = d; ntri++; }
    }
#undef RV
  for (LmInt l = 0; l < nz; l++)
    for (LmInt t = 0; t < ntri; t++) {
      LmInt p[6];
      for (int j = 0; j < 3; j++) {
        p[j]     = l * n2 + tri[3 * t + j];
        p[3 + j] = (l + 1) * n2 + tri[3 * t + j];
      }
      PetscCall(LmTestSplitPrism(*v, p, LM_REGION_FLUID_CORE));
    }
  PetscCall(PetscFree(tri));
  PetscCall(LmTestBoundaryFromTets(*v, pipe_tag, &ctx));
  PetscFunctionReturn(0);
}
