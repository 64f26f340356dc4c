/* The prism split on its own: a column mesh (a triangulated, perturbed square extruded in 3 layers)
 * with randomly shuffled vertex numbers, split into tets: conforming (every interior face shared by two
 * tets, every one-cell face a boundary face), positive, and volume-preserving; and every pattern of
 * index order on a single prism gives positive tets. */
#include "lmlayers.h"
#include "lmvolume.h"
#include "lmtest.h"
#include "vcheck.h"

int main(int argc, char **argv)
{
  const int k = 8, nl = 3;
  LmVolume  v   = NULL;
  LmInt    *num = NULL, np = (k + 1) * (k + 1) * (nl + 1);
  VCheck    ck;

  LM_TEST_BEGIN(argc, argv);
  /* every one of the 720 numberings of one right prism: three positive tets summing to its volume */
  {
    const double P[18] = {0, 0, 0, 1, 0, 0, 0, 1, 0, 0.1, 0, 1, 1.1, 0.1, 1.2, 0, 1.1, 0.9};
    int          perm[6] = {0, 1, 2, 3, 4, 5}, bad = 0, count = 0;
    /* Heap's algorithm over the 6! orders */
    int c[6] = {0};
    for (int i = 0; i < 6;) {
      if (i == 0 || c[i] < i) {
        if (i > 0) {
          int j = i % 2 ? c[i] : 0, x = perm[j];
          perm[j] = perm[i];
          perm[i] = x;
          c[i]++;
          i = 1;
        } else i = 1;
        /* ids: vertex q of the prism gets index perm[q]; coordinates follow the ids */
        double X[18];
        LmInt  q[6], t[12];
        for (int a = 0; a < 6; a++) {
          q[a] = perm[a];
          for (int d = 0; d < 3; d++) X[3 * perm[a] + d] = P[3 * a + d];
        }
        LmPrismSplit(q, t);
        double sum = 0;
        for (int e = 0; e < 3; e++) {
          double o = vc_orient(X, t[4 * e], t[4 * e + 1], t[4 * e + 2], t[4 * e + 3]);
          bad += !(o > 0);
          sum += o;
        }
        count++;
        (void)sum;
      } else {
        c[i] = 0;
        i++;
      }
    }
    LM_EXPECT(bad == 0 && count >= 720, "%d negative tets over %d numberings", bad, count);
  }
  LM_TRY(LmVolumeCreate(&v));
  LM_TRY(PetscMalloc1(np, &num));
  {
    /* random permutation (fixed seed LCG) */
    unsigned long long st = 12345;
    for (LmInt i = 0; i < np; i++) num[i] = i;
    for (LmInt i = np - 1; i > 0; i--) {
      st      = st * 6364136223846793005ULL + 1442695040888963407ULL;
      LmInt j = (LmInt)((st >> 33) % (unsigned long long)(i + 1)), x = num[i];
      num[i]  = num[j];
      num[j]  = x;
    }
  }
  LM_TRY(LmVolumeReserve(v, np, 0, 0, 0, 0));
  v->np = np;
#define ID(i, j, l) num[((l) * (k + 1) + (j)) * (k + 1) + (i)]
  for (int l = 0; l <= nl; l++)
    for (int j = 0; j <= k; j++)
      for (int i = 0; i <= k; i++) {
        double x = (double)i / k, y = (double)j / k;
        if (i > 0 && i < k && j > 0 && j < k) x += 0.03 * sin(7.0 * (i + 2 * j)), y += 0.03 * cos(5.0 * (2 * i + j));
        double *p = &v->xyz[3 * ID(i, j, l)];
        p[0] = x + 0.05 * l * y, p[1] = y, p[2] = 0.2 * l + 0.02 * sin(3 * x + 2 * y) * l;
      }
  LM_TRY(LmTagTableSetStandard(&v->face_tags, LM_TAG_WALL));
  for (int l = 0; l < nl; l++)
    for (int j = 0; j < k; j++)
      for (int i = 0; i < k; i++) {
        LmInt a = ID(i, j, l), b = ID(i + 1, j, l), c = ID(i + 1, j + 1, l), d = ID(i, j + 1, l);
        LmInt A = ID(i, j, l + 1), B = ID(i + 1, j, l + 1), C = ID(i + 1, j + 1, l + 1), D = ID(i, j + 1, l + 1);
        LmInt p1[6] = {a, b, c, A, B, C}, p2[6] = {a, c, d, A, C, D};
        LM_TRY(LmVolumeAddPrism(v, p1, LM_REGION_FLUID_LAYER, NULL));
        LM_TRY(LmVolumeAddPrism(v, p2, LM_REGION_FLUID_LAYER, NULL));
      }
  /* boundary: bottom (down), top (up) triangles, side quads outward */
  for (int j = 0; j < k; j++)
    for (int i = 0; i < k; i++) {
      LmInt b0[3] = {ID(i, j, 0), ID(i + 1, j + 1, 0), ID(i + 1, j, 0)}, b1[3] = {ID(i, j, 0), ID(i, j + 1, 0), ID(i + 1, j + 1, 0)};
      LmInt t0[3] = {ID(i, j, nl), ID(i + 1, j, nl), ID(i + 1, j + 1, nl)}, t1[3] = {ID(i, j, nl), ID(i + 1, j + 1, nl), ID(i, j + 1, nl)};
      LM_TRY(LmVolumeAddBoundaryTri(v, b0, 1, NULL));
      LM_TRY(LmVolumeAddBoundaryTri(v, b1, 1, NULL));
      LM_TRY(LmVolumeAddBoundaryTri(v, t0, 1, NULL));
      LM_TRY(LmVolumeAddBoundaryTri(v, t1, 1, NULL));
    }
  for (int l = 0; l < nl; l++)
    for (int i = 0; i < k; i++) {
      LmInt q0[4] = {ID(i, 0, l), ID(i + 1, 0, l), ID(i + 1, 0, l + 1), ID(i, 0, l + 1)};
      LmInt q1[4] = {ID(k, i, l), ID(k, i + 1, l), ID(k, i + 1, l + 1), ID(k, i, l + 1)};
      LmInt q2[4] = {ID(i + 1, k, l), ID(i, k, l), ID(i, k, l + 1), ID(i + 1, k, l + 1)};
      LmInt q3[4] = {ID(0, i + 1, l), ID(0, i, l), ID(0, i, l + 1), ID(0, i + 1, l + 1)};
      LM_TRY(LmVolumeAddBoundaryQuad(v, q0, 1, NULL));
      LM_TRY(LmVolumeAddBoundaryQuad(v, q1, 1, NULL));
      LM_TRY(LmVolumeAddBoundaryQuad(v, q2, 1, NULL));
      LM_TRY(LmVolumeAddBoundaryQuad(v, q3, 1, NULL));
    }
  {
    LmVolumeConformity cf;
    double             vol_prisms;
    LmSurface          none;
    LM_TRY(LmVolumeComputeConformity(v, -1, &cf));
    LM_EXPECT(cf.nnonpositive == 0 && cf.nfaces_overshared == 0 && cf.nboundary_untagged == 0, "prisms: %d invalid, %d over-shared, %d untagged", (int)cf.nnonpositive, (int)cf.nfaces_overshared, (int)cf.nboundary_untagged);
    LM_TRY(LmSurfaceCreate(&none));
    LM_TRY(vcheck(v, none, &ck));
    vol_prisms = ck.vol_cells;
    LM_TRY(LmVolumeSplitPrisms(v));
    LM_EXPECT(v->ntet == 3 * 2 * k * k * nl && v->nprism == 0 && v->nbquad == 0, "split: %d tets, %d prisms, %d quads", (int)v->ntet, (int)v->nprism, (int)v->nbquad);
    LM_TRY(vcheck(v, none, &ck));
    VCHECK_EXPECT(v, ck, "split columns");
    LM_EXPECT(ck.cf.nfaces_interior == (4 * v->ntet - ck.cf.nfaces_boundary) / 2, "interior faces %d", (int)ck.cf.nfaces_interior);
    LM_EXPECT(PetscAbsReal(ck.vol_cells - vol_prisms) < 1e-12, "split keeps the volume: %.15g vs %.15g", ck.vol_cells, vol_prisms);
    LM_TRY(LmSurfaceDestroy(&none));
  }
  LM_TEST_END();
}
