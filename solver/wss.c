/* Wall shear stress WSS = t - (t.n) n at the P2 wall nodes (n into the fluid, so WSS points along the near-wall
 * flow), with the traction t either
 *  - averaged (-ns_wss average, the default on a straight-sided wall): on each wall face, at its 6 P2 nodes, the
 *    gradient of the face's tetrahedron gives t = mu (grad u + grad u^T) n; nodal values are the face-area-weighted
 *    means over the faces sharing the node;
 *  - or recovered by a global L2 projection on the wall (wss_recovery.c: -ns_wss consistent, the default with
 *    -ns_curved_wall, or projection), with n the area-weighted mean of the faces' isoparametric normals at the node. */
#include "nsimpl.h"
#include "lmio.h"
#include <string.h>

const char *const LmNSWSSMethods[4] = {"auto", "average", "projection", "consistent"};

PetscErrorCode LmNSSetWSSRecovery(LmNS ns, const char *method)
{
  PetscFunctionBegin;
  for (PetscInt i = 0; i < 4; i++)
    if (!strcmp(method, LmNSWSSMethods[i])) {
      ns->wss_method = i;
      PetscFunctionReturn(0);
    }
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "-ns_wss %s: use auto, average, projection or consistent", method);
}

PetscErrorCode LmWallFieldDestroy(LmWallField *w)
{
  PetscFunctionBegin;
  PetscCall(PetscFree(w->xyz));
  PetscCall(PetscFree(w->tri));
  PetscCall(PetscFree(w->tag));
  PetscCall(PetscFree(w->wss));
  PetscCall(PetscMemzero(w, sizeof(*w)));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSComputeWSS(LmNS ns, LmWallField *w)
{
  LmP2Mesh *m = &ns->m;
  PetscInt *loc;
  double   *wt, *tr_all = NULL;
  PetscInt  method = ns->wss_method;

  PetscFunctionBegin;
  PetscCheck(ns->u, PETSC_COMM_SELF, PETSC_ERR_ORDER, "LmNSComputeWSS: call LmNSSolve first");
  PetscCall(PetscMemzero(w, sizeof(*w)));
  /* on a faceted (straight-sided) wall the discrete traction has corner singularities at the kinks: the
     consistent flux resolves them (19 % mean error on the coarse lumen pipe), nodal averaging smooths them (5 %).
     The consistent flux also carries the grad-div term gamma (div u_h, div phi_i) of the residual: with gamma >> mu
     (gamma = 450 mu at Re 450) it dominates the shear (10x the WSS on the aortic-arch phantom), so auto takes it only
     where the pointwise gamma <= mu (Stokes, low Re or -ns_gamma small), e.g. with -ns_graddiv weak (the weak term
     is not part of the element residual and vanishes with F_p at the solution) unless -ns_graddiv_pointwise adds
     a pointwise term */
  if (method == LM_WSS_AUTO) method = ns->curved_wall && ns->gamma_pointwise <= 1.0001 * ns->mu ? LM_WSS_CONSISTENT : LM_WSS_AVERAGE;
  PetscCall(PetscMalloc1(ns->nnode, &loc));
  for (PetscInt i = 0; i < ns->nnode; i++) loc[i] = -1;
  for (LmInt b = 0; b < m->nbf; b++) {
    if (m->bfkind[b] != 'w') continue;
    w->ntri++;
    for (int k = 0; k < 3; k++) {
      if (loc[m->bf[3 * b + k]] < 0) loc[m->bf[3 * b + k]] = w->nnode++;
      if (loc[m->nv + m->bfe[3 * b + k]] < 0) loc[m->nv + m->bfe[3 * b + k]] = w->nnode++;
    }
  }
  w->tri_nodes = 6;
  PetscCall(PetscMalloc1(3 * (size_t)w->nnode, &w->xyz));
  PetscCall(PetscCalloc1(3 * (size_t)w->nnode, &w->wss));
  PetscCall(PetscCalloc1((size_t)w->nnode, &wt));
  PetscCall(PetscMalloc1(6 * (size_t)w->ntri, &w->tri));
  PetscCall(PetscMalloc1((size_t)w->ntri, &w->tag));
  for (PetscInt i = 0; i < ns->nnode; i++)
    if (loc[i] >= 0)
      for (int d = 0; d < 3; d++) w->xyz[3 * loc[i] + d] = m->x[3 * i + d] / ns->unit;
  if (method != LM_WSS_AVERAGE) {
    PetscCall(PetscMalloc1(3 * (size_t)ns->nnode, &tr_all));
    PetscCall(LmNSRecoverWallTraction(ns, method, tr_all));
  }
  for (LmInt b = 0, it = 0; b < m->nbf; b++) {
    LmInt  fn[6];
    double ar, e1[3], e2[3], nr[3];
    if (m->bfkind[b] != 'w') continue;
    LmP2FaceNodes(m, b, fn);
    LmSub3(&m->x[3 * fn[1]], &m->x[3 * fn[0]], e1);
    LmSub3(&m->x[3 * fn[2]], &m->x[3 * fn[0]], e2);
    LmCross3(e1, e2, nr);
    ar = 0.5 * LmNorm3(nr);
    for (int k = 0; k < 6; k++) w->tri[6 * it + k] = (LmInt)loc[fn[k]];
    w->tag[it++] = m->bftag[b];
    for (int k = 0; k < 6; k++) {
      double l[3] = {0, 0, 0}, tr[3], n[3], tn, *ws = &w->wss[3 * loc[fn[k]]];
      if (k < 3) l[k] = 1;
      else l[LmTriEdge[k - 3][0]] = l[LmTriEdge[k - 3][1]] = 0.5;
      /* traction with the outward normal (the isoparametric normal on a curved wall) */
      PetscCall(LmNSFaceTraction(ns, b, l, PETSC_TRUE, tr, n, NULL));
      if (tr_all) {
        /* recovered traction: accumulate the face normals here, take the shear part below */
        for (int c = 0; c < 3; c++) ws[c] += ar * n[c];
      } else {
        tn = LmDot3(tr, n);
        /* n_out gives the shear on the fluid; the WSS vector is the shear of the fluid on the wall (along the
           near-wall flow), i.e. with the normal into the fluid: the opposite sign */
        for (int c = 0; c < 3; c++) ws[c] -= ar * (tr[c] - tn * n[c]);
      }
      wt[loc[fn[k]]] += ar;
    }
  }
  if (tr_all) {
    for (PetscInt i = 0; i < ns->nnode; i++) {
      double *ws = loc[i] >= 0 ? &w->wss[3 * loc[i]] : NULL, n[3], nn, tn;
      if (!ws) continue;
      nn = LmNorm3(ws);
      for (int c = 0; c < 3; c++) n[c] = ws[c] / nn;
      tn = LmDot3(&tr_all[3 * i], n);
      for (int c = 0; c < 3; c++) ws[c] = -(tr_all[3 * i + c] - tn * n[c]);
    }
    PetscCall(PetscFree(tr_all));
  } else
    for (LmInt i = 0; i < w->nnode; i++)
      for (int c = 0; c < 3; c++) w->wss[3 * i + c] /= wt[i];
  PetscCall(PetscFree(wt));
  PetscCall(PetscFree(loc));
  PetscFunctionReturn(0);
}

/* quadratic triangles are written as 4 linear triangles each (VTP polygons are linear) */
PetscErrorCode LmWallFieldWriteVTP(const LmWallField *w, const char *path)
{
  LmOutFile   f;
  const int   sub[4][3] = {{0, 3, 5}, {3, 1, 4}, {5, 4, 2}, {3, 4, 5}};
  const int   ns        = w->tri_nodes == 6 ? 4 : 1;
  const LmInt nt        = w->ntri * ns;

  PetscFunctionBegin;
  PetscCall(LmFileOpenAtomic(path, "w", &f));
  fprintf(f.fp, "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n<PolyData>\n");
  fprintf(f.fp, "<Piece NumberOfPoints=\"%d\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"%d\">\n", (int)w->nnode, (int)nt);
  fprintf(f.fp, "<PointData Scalars=\"WSS_magnitude\" Vectors=\"WSS\">\n<DataArray type=\"Float64\" Name=\"WSS\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (LmInt i = 0; i < w->nnode; i++) fprintf(f.fp, "%.10g %.10g %.10g\n", w->wss[3 * i], w->wss[3 * i + 1], w->wss[3 * i + 2]);
  fprintf(f.fp, "</DataArray>\n<DataArray type=\"Float64\" Name=\"WSS_magnitude\" format=\"ascii\">\n");
  for (LmInt i = 0; i < w->nnode; i++) fprintf(f.fp, "%.10g\n", LmNorm3(&w->wss[3 * i]));
  fprintf(f.fp, "</DataArray>\n</PointData>\n<CellData Scalars=\"tag\">\n<DataArray type=\"Int32\" Name=\"tag\" format=\"ascii\">\n");
  for (LmInt t = 0; t < w->ntri; t++)
    for (int s = 0; s < ns; s++) fprintf(f.fp, "%d\n", (int)w->tag[t]);
  fprintf(f.fp, "</DataArray>\n</CellData>\n<Points>\n<DataArray type=\"Float64\" Name=\"Points\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (LmInt i = 0; i < w->nnode; i++) fprintf(f.fp, "%.12g %.12g %.12g\n", w->xyz[3 * i], w->xyz[3 * i + 1], w->xyz[3 * i + 2]);
  fprintf(f.fp, "</DataArray>\n</Points>\n<Polys>\n<DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n");
  for (LmInt t = 0; t < w->ntri; t++)
    for (int s = 0; s < ns; s++) {
      const LmInt *c = &w->tri[w->tri_nodes * t];
      if (ns == 4) fprintf(f.fp, "%d %d %d\n", (int)c[sub[s][0]], (int)c[sub[s][1]], (int)c[sub[s][2]]);
      else fprintf(f.fp, "%d %d %d\n", (int)c[0], (int)c[1], (int)c[2]);
    }
  fprintf(f.fp, "</DataArray>\n<DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n");
  for (LmInt t = 0; t < nt; t++) fprintf(f.fp, "%d\n", (int)(3 * (t + 1)));
  fprintf(f.fp, "</DataArray>\n</Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n");
  if (ferror(f.fp)) {
    PetscCall(LmFileAbort(&f));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "%s: write failed", path);
  }
  PetscCall(LmFileCommit(&f));
  PetscFunctionReturn(0);
}

/* position after the opening tag of the DataArray named name (NULL if absent) */
static const char *find_array(const char *buf, const char *name)
{
  char        key[96];
  const char *s;
  snprintf(key, sizeof(key), "Name=\"%s\"", name);
  s = strstr(buf, key);
  if (!s) return NULL;
  s = strchr(s, '>');
  return s ? s + 1 : NULL;
}

static PetscErrorCode read_numbers(const char *path, const char *name, const char *s, size_t n, double *out)
{
  char *end;
  PetscFunctionBegin;
  PetscCheck(s, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no DataArray %s (not a wall.vtp written by lumen solve?)", path, name);
  for (size_t i = 0; i < n; i++) {
    out[i] = strtod(s, &end);
    PetscCheck(end != s, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: DataArray %s has %zu values, expected %zu", path, name, i, n);
    PetscCheck(PetscIsNormalReal(out[i]) || out[i] == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: DataArray %s value %zu is not finite", path, name, i);
    s = end;
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmWallFieldReadVTP(const char *path, LmWallField *w)
{
  FILE       *fp;
  char       *buf;
  long        len;
  const char *s;
  int         np, nt;
  double     *tmp;

  PetscFunctionBegin;
  PetscCall(PetscMemzero(w, sizeof(*w)));
  fp = fopen(path, "rb");
  PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot open", path);
  fseek(fp, 0, SEEK_END);
  len = ftell(fp);
  fseek(fp, 0, SEEK_SET);
  PetscCall(PetscMalloc1((size_t)len + 1, &buf));
  PetscCheck(fread(buf, 1, (size_t)len, fp) == (size_t)len, PETSC_COMM_SELF, PETSC_ERR_FILE_READ, "%s: read failed", path);
  fclose(fp);
  buf[len] = 0;
  s        = strstr(buf, "NumberOfPoints=\"");
  PetscCheck(s && sscanf(s, "NumberOfPoints=\"%d\"", &np) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no NumberOfPoints", path);
  s = strstr(buf, "NumberOfPolys=\"");
  PetscCheck(s && sscanf(s, "NumberOfPolys=\"%d\"", &nt) == 1, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no NumberOfPolys", path);
  PetscCheck(np > 0 && nt > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: empty wall (%d points, %d polygons)", path, np, nt);
  w->nnode     = np;
  w->ntri      = nt;
  w->tri_nodes = 3;
  PetscCall(PetscMalloc1(3 * (size_t)np, &w->xyz));
  PetscCall(PetscMalloc1(3 * (size_t)np, &w->wss));
  PetscCall(PetscMalloc1(3 * (size_t)nt, &w->tri));
  PetscCall(PetscMalloc1((size_t)nt, &w->tag));
  PetscCall(read_numbers(path, "Points", find_array(buf, "Points"), 3 * (size_t)np, w->xyz));
  PetscCall(read_numbers(path, "WSS", find_array(buf, "WSS"), 3 * (size_t)np, w->wss));
  PetscCall(PetscMalloc1(3 * (size_t)nt, &tmp));
  PetscCall(read_numbers(path, "connectivity", find_array(buf, "connectivity"), 3 * (size_t)nt, tmp));
  for (size_t i = 0; i < 3 * (size_t)nt; i++) {
    PetscCheck(tmp[i] >= 0 && tmp[i] < np, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: triangle %zu refers to point %g, out of range [0,%d)", path, i / 3, tmp[i], np);
    w->tri[i] = (LmInt)tmp[i];
  }
  PetscCall(read_numbers(path, "tag", find_array(buf, "tag"), (size_t)nt, tmp));
  for (int i = 0; i < nt; i++) w->tag[i] = (LmInt)tmp[i];
  PetscCall(PetscFree(tmp));
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(0);
}
