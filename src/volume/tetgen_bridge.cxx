// TetGen bridge: constrained Delaunay tetrahedralisation with quality refinement of a closed PLC
// (Si, "TetGen, a Delaunay-based quality tetrahedral mesh generator", ACM TOMS 41(2), 2015), through
// Debian's libtet (TETLIBRARY: errors are thrown as int codes).  The boundary is kept as given (-Y).
#include <tetgen.h>
#include <cstdio>
#include <cstring>

#include "lmvolume.h" /* PETSC_EXTERN declarations are extern "C" */

static const char *tetgen_reason(int code)
{
  switch (code) {
  case 1: return "out of memory";
  case 2: return "internal error";
  case 3: return "the boundary intersects itself";
  case 4: return "a very small input feature (points or facets nearly touching)";
  case 5: return "two very close boundary facets";
  case 10: return "the input has a problem TetGen cannot handle (duplicate points or degenerate facets)";
  default: return "unknown error";
  }
}

PetscErrorCode LmTetGenFill(LmInt np, const double *xyz, const double *size, LmInt ntri, const LmInt *tri, double ratio, double mindihedral, double maxdihedral, double maxvol, const char *extra, PetscBool verbose, LmInt *npout, double **xyzout, LmInt *ntet, LmInt **tet)
{
  PetscFunctionBegin;
  PetscCall(LmTetGenFillBackground(np, xyz, size, ntri, tri, 0, NULL, NULL, 0, NULL, ratio, mindihedral, maxdihedral, maxvol, extra, verbose, npout, xyzout, ntet, tet));
  PetscFunctionReturn(0);
}

PetscErrorCode LmTetGenFillBackground(LmInt np, const double *xyz, const double *size, LmInt ntri, const LmInt *tri, LmInt nbg, const double *bgxyz, const double *bgsize, LmInt nbgtet, const LmInt *bgtet, double ratio, double mindihedral, double maxdihedral, double maxvol, const char *extra, PetscBool verbose, LmInt *npout, double **xyzout, LmInt *ntet, LmInt **tet)
{
  tetgenio in, out, bg;
  char     sw[256];
  int      code = 0;

  PetscFunctionBegin;
  in.firstnumber    = 0;
  in.numberofpoints = (int)np;
  in.pointlist      = new REAL[3 * (size_t)np];
  std::memcpy(in.pointlist, xyz, 3 * (size_t)np * sizeof(double));
  if (size) {
    in.numberofpointmtrs = 1;
    in.pointmtrlist      = new REAL[(size_t)np];
    for (LmInt i = 0; i < np; i++) in.pointmtrlist[i] = size[i];
  }
  in.numberoffacets  = (int)ntri;
  in.facetlist       = new tetgenio::facet[(size_t)ntri];
  in.facetmarkerlist = nullptr;
  for (LmInt f = 0; f < ntri; f++) {
    tetgenio::facet &fc  = in.facetlist[f];
    fc.numberofpolygons  = 1;
    fc.polygonlist       = new tetgenio::polygon[1];
    fc.numberofholes     = 0;
    fc.holelist          = nullptr;
    fc.polygonlist[0].numberofvertices = 3;
    fc.polygonlist[0].vertexlist       = new int[3];
    for (int i = 0; i < 3; i++) fc.polygonlist[0].vertexlist[i] = (int)tri[3 * f + i];
  }
  if (nbg > 0) {
    /* the background mesh: its points carry the sizes, TetGen interpolates them (linear in its tets) */
    bg.firstnumber       = 0;
    bg.numberofpoints    = (int)nbg;
    bg.pointlist         = new REAL[3 * (size_t)nbg];
    bg.numberofpointmtrs = 1;
    bg.pointmtrlist      = new REAL[(size_t)nbg];
    std::memcpy(bg.pointlist, bgxyz, 3 * (size_t)nbg * sizeof(double));
    for (LmInt i = 0; i < nbg; i++) bg.pointmtrlist[i] = bgsize[i];
    bg.numberoftetrahedra = (int)nbgtet;
    bg.numberofcorners    = 4;
    bg.tetrahedronlist    = new int[4 * (size_t)nbgtet];
    for (LmInt i = 0; i < 4 * nbgtet; i++) bg.tetrahedronlist[i] = (int)bgtet[i];
  }
  int n = std::snprintf(sw, sizeof(sw), "pYz%sq%g/%g", verbose ? "V" : "Q", ratio, mindihedral);
  if (size || nbg > 0) n += std::snprintf(sw + n, sizeof(sw) - n, "m");
  if (maxdihedral > 0) n += std::snprintf(sw + n, sizeof(sw) - n, "o/%g", maxdihedral);
  if (maxvol > 0) n += std::snprintf(sw + n, sizeof(sw) - n, "a%.17g", maxvol);
  if (extra && extra[0]) n += std::snprintf(sw + n, sizeof(sw) - n, "%s", extra);
  PetscCheck(n < (int)sizeof(sw), PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ, "TetGen switches too long: %s", sw);
  try {
    tetrahedralize(sw, &in, &out, nullptr, nbg > 0 ? &bg : nullptr);
  } catch (int x) {
    code = x ? x : 2;
  } catch (...) {
    code = 2;
  }
  PetscCheck(!code, PETSC_COMM_SELF, PETSC_ERR_LIB, "TetGen (switches -%s) failed with code %d: %s", sw, code, tetgen_reason(code));
  PetscCheck(out.numberofpoints >= np && out.numberoftetrahedra > 0 && out.numberofcorners == 4, PETSC_COMM_SELF, PETSC_ERR_LIB, "TetGen returned %d points for %d input points and %d tetrahedra", out.numberofpoints, (int)np, out.numberoftetrahedra);
  for (LmInt i = 0; i < 3 * np; i++)
    PetscCheck(out.pointlist[i] == xyz[i], PETSC_COMM_SELF, PETSC_ERR_LIB, "TetGen moved or renumbered input point %d (it must keep the boundary, -Y)", (int)(i / 3));
  *npout = out.numberofpoints;
  *ntet  = out.numberoftetrahedra;
  PetscCall(PetscMalloc1(3 * (size_t)*npout, xyzout));
  PetscCall(PetscMalloc1(4 * (size_t)*ntet, tet));
  std::memcpy(*xyzout, out.pointlist, 3 * (size_t)*npout * sizeof(double));
  for (LmInt t = 0; t < *ntet; t++) {
    LmInt        *c = &(*tet)[4 * t];
    const double *p[4];
    double        u[3], v[3], w[3], x[3];
    for (int i = 0; i < 4; i++) {
      c[i] = (LmInt)out.tetrahedronlist[4 * t + i];
      p[i] = &out.pointlist[3 * c[i]];
    }
    LmSub3(p[1], p[0], u);
    LmSub3(p[2], p[0], v);
    LmSub3(p[3], p[0], w);
    LmCross3(v, w, x);
    if (LmDot3(u, x) < 0) {
      LmInt s = c[2];
      c[2]    = c[3];
      c[3]    = s;
    }
  }
  PetscFunctionReturn(0);
}
