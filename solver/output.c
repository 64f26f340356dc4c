/* Results on disk: OUTDIR/flow.vtu (each P2 tet as 8 linear tets over its 10 nodes, point arrays velocity and
 * pressure), OUTDIR/wall.vtp (WSS, WSS_magnitude) and OUTDIR/summary.json. */
#include "nsimpl.h"
#include "lmio.h"
#include <errno.h>
#include <string.h>
#include <sys/stat.h>

static PetscErrorCode write_flow_vtu(LmNS ns, const char *path)
{
  LmP2Mesh *m = &ns->m;
  LmVolume  v;
  double   *pn;
  LmField   f[2];
  const int sub[8][4] = {{0, 4, 6, 7}, {4, 1, 5, 8}, {6, 5, 2, 9}, {7, 8, 9, 3}, {6, 8, 4, 5}, {6, 8, 5, 9}, {6, 8, 9, 7}, {6, 8, 7, 4}};

  PetscFunctionBegin;
  PetscCall(LmVolumeCreate(&v));
  PetscCall(PetscStrncpy(v->name, path, sizeof(v->name)));
  PetscCall(LmVolumeReserve(v, (LmInt)ns->nnode, 8 * m->ntet, 0, 0, 0));
  for (PetscInt n = 0; n < ns->nnode; n++) {
    double x[3] = {m->x[3 * n] / ns->unit, m->x[3 * n + 1] / ns->unit, m->x[3 * n + 2] / ns->unit};
    PetscCall(LmVolumeAddPoint(v, x, NULL));
  }
  for (LmInt t = 0; t < m->ntet; t++) {
    LmInt nodes[10];
    LmP2TetNodes(m, t, nodes);
    for (int s = 0; s < 8; s++) {
      LmInt  c[4] = {nodes[sub[s][0]], nodes[sub[s][1]], nodes[sub[s][2]], nodes[sub[s][3]]};
      double X[4][3], g[4][3];
      for (int k = 0; k < 4; k++)
        for (int d = 0; d < 3; d++) X[k][d] = m->x[3 * c[k] + d];
      if (LmTetGeometry(X, g) < 0) {
        LmInt tmp = c[2];
        c[2]      = c[3];
        c[3]      = tmp;
      }
      PetscCall(LmVolumeAddTet(v, c, LM_REGION_FLUID_CORE, NULL));
    }
  }
  PetscCall(PetscMalloc1(ns->nnode, &pn));
  for (LmInt i = 0; i < m->nv; i++) pn[i] = ns->p[i];
  for (LmInt e = 0; e < m->ne; e++) pn[m->nv + e] = 0.5 * (ns->p[m->ev[2 * e]] + ns->p[m->ev[2 * e + 1]]);
  f[0].name  = "velocity";
  f[0].ncomp = 3;
  f[0].data  = ns->u;
  f[0].cell  = PETSC_FALSE;
  f[1].name  = "pressure";
  f[1].ncomp = 1;
  f[1].data  = pn;
  f[1].cell  = PETSC_FALSE;
  PetscCall(LmVolumeWriteVTU(v, path, 2, f));
  PetscCall(PetscFree(pn));
  PetscCall(LmVolumeDestroy(&v));
  PetscFunctionReturn(0);
}

static PetscErrorCode write_summary(LmNS ns, const LmWallField *w, const char *path)
{
  LmOutFile f;
  LmP2Mesh *m = &ns->m;
  FILE     *fp;
  double    wmax = 0, wsum = 0, asum = 0;

  PetscFunctionBegin;
  for (LmInt i = 0; i < w->nnode; i++) wmax = PetscMax(wmax, LmNorm3(&w->wss[3 * i]));
  for (LmInt t = 0; t < w->ntri; t++) {
    const LmInt *c = &w->tri[6 * t];
    double       xf[6][3], ar = 0, mean = 0;
    /* area of the quadratic triangle (curved with -ns_curved_wall) */
    for (int k = 0; k < 6; k++)
      for (int d = 0; d < 3; d++) xf[k][d] = w->xyz[3 * c[k] + d];
    for (int q = 0; q < LM_TRI_NQ; q++) {
      double nr[3];
      LmP2TriIsoNormal(xf, LmTriQ6[q], nr);
      ar += 0.5 * LmTriQ6[q][3] * LmNorm3(nr) * ns->unit * ns->unit;
    }
    /* int of the P2 interpolant: vertices weigh 0, mid-edge nodes 1/3 */
    for (int k = 3; k < 6; k++) mean += LmNorm3(&w->wss[3 * c[k]]) / 3;
    wsum += ar * mean;
    asum += ar;
  }
  PetscCall(LmFileOpenAtomic(path, "w", &f));
  fp = f.fp;
  fprintf(fp, "{\n  \"mesh\": {\"vertices\": %d, \"tetrahedra\": %d, \"p2_nodes\": %d, \"unknowns\": %d, \"unit_m\": %.6g},\n", (int)m->nv, (int)m->ntet, (int)ns->nnode, (int)ns->ndof, ns->unit);
  fprintf(fp, "  \"fluid\": {\"rho\": %.8g, \"mu\": %.8g, \"grad_div_gamma\": %.8g, \"grad_div\": \"%s\", \"grad_div_pointwise_gamma\": %.8g, \"supg\": %.8g},\n", ns->rho, ns->mu, ns->gamma, ns->graddiv_weak ? "weak" : "pointwise", ns->gamma_pointwise, ns->supg);
  fprintf(fp, "  \"inlet\": {\"flow_rate\": %.10g, \"area\": %.10g, \"hydraulic_diameter\": %.10g, \"mean_velocity\": %.10g, \"reynolds\": %.6g},\n", ns->inlet_q, ns->inlet_area, ns->inlet_dh, ns->inlet_umean, ns->rho * ns->inlet_umean * ns->inlet_dh / ns->mu);
  for (int pass = 0; pass < 3; pass++) {
    const char *key[3] = {"flow_rates", "mean_pressures", "areas"};
    fprintf(fp, "  \"%s\": {", key[pass]);
    for (LmInt i = 0; i < m->tags.n; i++) {
      double q, a, pm;
      PetscCall(LmNSFaceIntegrals(ns, m->tags.name[i], &q, &a, &pm));
      fprintf(fp, "%s\"%s\": %.10g", i ? ", " : "", m->tags.name[i], pass == 0 ? q : (pass == 1 ? pm : a));
    }
    fprintf(fp, "},\n");
  }
  fprintf(fp, "  \"forces\": {");
  for (PetscInt i = 0; i < ns->nforces; i++) {
    double F[3];
    PetscCall(LmNSForce(ns, ns->forces_tags[i], F));
    fprintf(fp, "%s\"%s\": [%.10g, %.10g, %.10g]", i ? ", " : "", ns->forces_tags[i], F[0], F[1], F[2]);
  }
  fprintf(fp, "},\n");
  fprintf(fp, "  \"wss\": {\"max\": %.8g, \"mean\": %.8g, \"wall_area\": %.8g},\n", wmax, asum > 0 ? wsum / asum : 0, asum);
  fprintf(fp, "  \"mass_imbalance\": %.3e,\n", ns->stats.mass_imbalance);
  fprintf(fp, "  \"solver\": {\"newton_its\": %d, \"krylov_its\": %d, \"steps\": %d, \"failed_steps\": %d, \"picard_its\": %d, \"time_s\": %.4g, \"jacobian_cpu_s\": %.4g, \"jacobian_tets_per_s\": %.0f, \"ranks\": %d, \"preconditioner\": \"%s\"},\n", (int)ns->stats.newton_its, (int)ns->stats.krylov_its, (int)ns->stats.nsteps, (int)ns->stats.nfailed, (int)ns->stats.picard_its, ns->stats.time_solve, ns->stats.time_jacobian, ns->stats.jacobian_rate, (int)ns->size, ns->direct ? "mumps" : "fieldsplit");
  fprintf(fp, "  \"history\": [");
  for (PetscInt i = 0; i < ns->nhist; i++) fprintf(fp, "%s\n    {\"step\": \"%s\", \"inflow_scale\": %.6g, \"newton_its\": %d, \"krylov_its\": %d, \"residual0\": %.3e, \"residual\": %.3e, \"reason\": \"%s\"}", i ? "," : "", ns->hist_scale[i] == 0 ? "stokes" : "newton", ns->hist_scale[i], (int)ns->hist_newton[i], (int)ns->hist_krylov[i], ns->hist_fnorm0[i], ns->hist_fnorm[i], SNESConvergedReasons[ns->hist_reason[i]]);
  fprintf(fp, "\n  ]\n}\n");
  if (ferror(fp)) {
    PetscCall(LmFileAbort(&f));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "%s: write failed", path);
  }
  PetscCall(LmFileCommit(&f));
  PetscFunctionReturn(0);
}

static PetscErrorCode write_all(LmNS ns, const char *outdir)
{
  char        path[PETSC_MAX_PATH_LEN];
  LmWallField w;
  struct stat st;

  PetscFunctionBegin;
  if (mkdir(outdir, 0777) && errno != EEXIST) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: cannot create the output folder (%s)", outdir, strerror(errno));
  PetscCheck(!stat(outdir, &st) && S_ISDIR(st.st_mode), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s: not a folder", outdir);
  PetscCall(LmNSComputeWSS(ns, &w));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/flow.vtu", outdir));
  PetscCall(write_flow_vtu(ns, path));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/wall.vtp", outdir));
  PetscCall(LmWallFieldWriteVTP(&w, path));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/summary.json", outdir));
  PetscCall(write_summary(ns, &w, path));
  PetscCall(LmWallFieldDestroy(&w));
  PetscFunctionReturn(0);
}

PetscErrorCode LmNSWriteResults(LmNS ns, const char *outdir)
{
  int err = 0;

  PetscFunctionBegin;
  PetscCheck(ns->u, ns->comm, PETSC_ERR_ORDER, "LmNSWriteResults: call LmNSSolve first");
  if (ns->rank == 0) err = (int)write_all(ns, outdir); /* the error is reported where it happens */
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, ns->comm));
  PetscCheck(!err, ns->comm, PETSC_ERR_FILE_WRITE, "%s: writing the results failed", outdir);
  PetscFunctionReturn(0);
}
