/* lumen section RESULT -plane x,y,z,nx,ny,nz [-ref x,y,z] -o OUT.csv: WSS against azimuthal angle. */
#include "cli.h"
#include "lmio.h"
#include "lmsolver.h"
#include <math.h>
#include <sys/stat.h>

const char LmCmdSectionUsage[] =
  "usage: lumen section RESULT -plane x,y,z,nx,ny,nz [-ref x,y,z] -o OUT.csv\n"
  "  RESULT is an output folder of lumen solve (or its wall.vtp).  Cuts the wall by the plane through (x,y,z)\n"
  "  with normal (nx,ny,nz), keeps the wall curve nearest that point and writes, ordered by azimuthal angle about\n"
  "  the curve's centre (0 towards the reference point, default the first point), the CSV columns\n"
  "  angle_deg,x,y,z,wss_magnitude,wss_x,wss_y,wss_z (mesh units, Pa).\n";

PetscErrorCode LmCmdSection(int argc, char **argv)
{
  const char *in;
  char        out[PETSC_MAX_PATH_LEN], path[PETSC_MAX_PATH_LEN];
  PetscReal   plane[6], ref[3];
  PetscInt    np = 6, nr = 3;
  PetscBool   setp = PETSC_FALSE, setr = PETSC_FALSE;
  LmWallField w;
  LmInt       n;
  double     *ang, *xyz, *wss;
  struct stat st;
  LmOutFile   f;

  PetscFunctionBegin;
  PetscOptionsBegin(PETSC_COMM_WORLD, NULL, "lumen section", "section");
  PetscCall(PetscOptionsRealArray("-plane", "point and normal of the cutting plane: x,y,z,nx,ny,nz", "section", plane, &np, &setp));
  PetscCall(PetscOptionsRealArray("-ref", "reference point for angle 0: x,y,z", "section", ref, &nr, &setr));
  PetscOptionsEnd();
  if (LmCliWantsHelp()) PetscFunctionReturn(0);
  PetscCall(LmCliRequireInput(argc, argv, "section", &in));
  PetscCall(LmCliRequireOutput("section", out, sizeof(out)));
  PetscCheck(setp && np == 6, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "section: -plane needs 6 numbers x,y,z,nx,ny,nz (got %d)", setp ? (int)np : 0);
  PetscCheck(!setr || nr == 3, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "section: -ref needs 3 numbers x,y,z (got %d)", (int)nr);
  if (!stat(in, &st) && S_ISDIR(st.st_mode)) PetscCall(PetscSNPrintf(path, sizeof(path), "%s/wall.vtp", in));
  else PetscCall(PetscStrncpy(path, in, sizeof(path)));
  PetscCall(LmWallFieldReadVTP(path, &w));
  {
    double x0[3] = {plane[0], plane[1], plane[2]}, nn[3] = {plane[3], plane[4], plane[5]}, r[3] = {ref[0], ref[1], ref[2]};
    PetscCall(LmWallSection(&w, x0, nn, setr ? r : NULL, &n, &ang, &xyz, &wss));
  }
  PetscCall(LmFileOpenAtomic(out, "w", &f));
  fprintf(f.fp, "angle_deg,x,y,z,wss_magnitude,wss_x,wss_y,wss_z\n");
  for (LmInt i = 0; i < n; i++) fprintf(f.fp, "%.6f,%.10g,%.10g,%.10g,%.8g,%.8g,%.8g,%.8g\n", ang[i], xyz[3 * i], xyz[3 * i + 1], xyz[3 * i + 2], sqrt(wss[3 * i] * wss[3 * i] + wss[3 * i + 1] * wss[3 * i + 1] + wss[3 * i + 2] * wss[3 * i + 2]), wss[3 * i], wss[3 * i + 1], wss[3 * i + 2]);
  PetscCall(LmFileCommit(&f));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s: %d section points -> %s\n", path, (int)n, out));
  PetscCall(PetscFree(ang));
  PetscCall(PetscFree(xyz));
  PetscCall(PetscFree(wss));
  PetscCall(LmWallFieldDestroy(&w));
  PetscFunctionReturn(0);
}
