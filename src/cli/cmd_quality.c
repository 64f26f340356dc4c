/* lumen quality FILE [-json]: element quality and validity of a surface or volume mesh. */
#include "cli.h"
#include "lmio.h"
#include "quality.h"

const char LmCmdQualityUsage[] = "usage: lumen quality FILE [-json]\n"
                                 "  Triangles: kappa = 2 r_in/R_circ (min, mean, 1st percentile, max, histogram, count below 0.3).\n"
                                 "  Tetrahedra: radius ratio 3 r_in/R_circ, min/max dihedral angles, signed-volume validity.\n"
                                 "  Prisms: validity (minimum corner Jacobian, exact sign) and scaled Jacobian.\n"
                                 "  Volumes are reported as a whole and per region, surfaces as a whole and per tag.\n"
                                 "  -json  print one JSON object (keys as ../shared/tools/meshcheck.py's) instead of text\n";

/* formats that can hold volume cells */
static PetscBool MayBeVolume(const char *path)
{
  LmFormat f = LmFormatFromPath(path);
  return (f == LM_FORMAT_VTU || f == LM_FORMAT_VTK || f == LM_FORMAT_MSH || f == LM_FORMAT_MEDIT) ? PETSC_TRUE : PETSC_FALSE;
}

PetscErrorCode LmCmdQuality(int argc, char **argv)
{
  const char    *in;
  PetscBool      json = PETSC_FALSE;
  LmQuality      q;
  LmVolume       v = NULL;
  LmSurface      s = NULL;
  PetscErrorCode ierr = 1;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_SELF, NULL, "lumen quality: mesh quality figures", NULL);
  PetscCall(PetscOptionsBool("-json", "print a JSON object instead of text", NULL, json, &json, NULL));
  PetscOptionsEnd();
  if (LmCliWantsHelp()) PetscFunctionReturn(0);
  PetscCall(LmCliRequireInput(argc, argv, "quality", &in));
  if (MayBeVolume(in)) {
    /* a volume when the file has tetrahedra or prisms, else read it again as a surface */
    PetscCall(PetscPushErrorHandler(PetscReturnErrorHandler, NULL));
    ierr = LmVolumeRead(in, &v);
    PetscCall(PetscPopErrorHandler());
    if (!ierr && v && !v->ntet && !v->nprism) PetscCall(LmVolumeDestroy(&v));
    if (ierr) v = NULL;
  }
  if (v) {
    PetscCall(LmVolumeQuality(v, &q));
    PetscCall(LmVolumeDestroy(&v));
  } else {
    PetscCall(LmSurfaceRead(in, &s));
    PetscCall(LmSurfaceQuality(s, &q));
    PetscCall(LmSurfaceDestroy(&s));
  }
  PetscCall(LmQualityPrint(&q, in, json, PETSC_STDOUT));
  PetscCall(LmQualityDestroy(&q));
  PetscFunctionReturn(0);
}
