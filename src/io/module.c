/* Lazily loaded C++ bridge modules.  VTK, OpenVDB and TetGen are large C++ libraries whose dynamic
 * linking and static initialisation cost every lumen process about 0.12 s of CPU, although most
 * commands (a uniform remesh, repair, quality, STL/MSH I/O) never use them.  Their thin bridges
 * (vtk_bridge.cxx + mc_vtk.cxx, vdb_bridge.cxx, tetgen_bridge.cxx) are therefore built as shared
 * modules (liblumen_vtk.so, liblumen_vdb.so, liblumen_tetgen.so) and opened with dlopen(3) on first use.
 * The C entry points the rest of lumen calls (LmVtkRead, LmMcVtkExtract, LmTetGenFill, ...) are the
 * small forwarding functions below.  A module is searched in $LUMEN_MODULE_DIR, the directory of the
 * running executable, the build directory and the install directory, then the loader's default path.
 * dlopen of an already opened module only takes a reference, so no handle is cached here. */
#include "lmio.h"
#include "vtk_bridge.h"
#include "mc_vtk.h"
#include "lmvolume.h"

#include "lumen_modules.h"
#include <dlfcn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#ifndef LUMEN_BUILD_MODULE_DIR
#define LUMEN_BUILD_MODULE_DIR "."
#endif
#ifndef LUMEN_INSTALL_MODULE_DIR
#define LUMEN_INSTALL_MODULE_DIR "/usr/local/lib/lumen"
#endif

/* open liblumen_<name>.so; on failure err gets the reason */
static void *module_open(const char *name, char *err, size_t errlen)
{
  char        dirs[4][PETSC_MAX_PATH_LEN], file[PETSC_MAX_PATH_LEN + 64];
  int         nd = 0;
  const char *env = getenv("LUMEN_MODULE_DIR");
  void       *h;

  if (env && env[0]) snprintf(dirs[nd++], sizeof(dirs[0]), "%s", env);
  {
    ssize_t n = readlink("/proc/self/exe", dirs[nd], sizeof(dirs[0]) - 1);
    if (n > 0) {
      dirs[nd][n] = 0;
      char *slash = strrchr(dirs[nd], '/');
      if (slash) {
        *slash = 0;
        nd++;
      }
    }
  }
  snprintf(dirs[nd++], sizeof(dirs[0]), "%s", LUMEN_BUILD_MODULE_DIR);
  snprintf(dirs[nd++], sizeof(dirs[0]), "%s", LUMEN_INSTALL_MODULE_DIR);
  for (int i = 0; i < nd; i++) {
    snprintf(file, sizeof(file), "%.4000s/liblumen_%.32s.so", dirs[i], name);
    if (access(file, R_OK)) continue;
    if ((h = dlopen(file, RTLD_NOW | RTLD_LOCAL))) return h;
    snprintf(err, errlen, "%.2000s: %.1000s", file, dlerror());
    return NULL;
  }
  snprintf(file, sizeof(file), "liblumen_%.32s.so", name);
  if ((h = dlopen(file, RTLD_NOW | RTLD_LOCAL))) return h;
  snprintf(err, errlen, "liblumen_%.64s.so not found in $LUMEN_MODULE_DIR, %.1000s, %.1000s, %.1000s or the loader's path", name, nd > 3 ? dirs[1] : "the executable's directory", LUMEN_BUILD_MODULE_DIR, LUMEN_INSTALL_MODULE_DIR);
  return NULL;
}

/* the address of `symbol` in module `name`, or NULL with the reason in err */
static void *module_symbol(const char *name, const char *symbol, char *err, size_t errlen)
{
  void *h = module_open(name, err, errlen), *f;
  if (!h) return NULL;
  f = dlsym(h, symbol);
  if (!f) snprintf(err, errlen, "liblumen_%.64s.so has no symbol %.200s", name, symbol);
  return f;
}

PetscErrorCode LmModuleSymbol(const char *name, const char *symbol, void **fn)
{
  char err[2 * PETSC_MAX_PATH_LEN];

  PetscFunctionBegin;
  *fn = module_symbol(name, symbol, err, sizeof(err));
  PetscCheck(*fn, PETSC_COMM_SELF, PETSC_ERR_LIB, "lumen module '%s' could not be loaded: %s", name, err);
  PetscFunctionReturn(0);
}

/* ---- forwarding functions (the implementations live in the modules, linked -Bsymbolic) ---- */
int LmVtkRead(const char *path, int kind, LmVtkData *d, char *err, size_t errlen)
{
  int (*f)(const char *, int, LmVtkData *, char *, size_t);
  *(void **)&f = module_symbol("vtk", "LmVtkRead", err, errlen);
  return f ? f(path, kind, d, err, errlen) : 1;
}

void LmVtkDataFree(LmVtkData *d)
{
  char err[PETSC_MAX_PATH_LEN];
  void (*f)(LmVtkData *);
  *(void **)&f = module_symbol("vtk", "LmVtkDataFree", err, sizeof(err));
  if (f) f(d);
}

int LmVtkWrite(const char *path, int kind, int64_t np, const double *xyz, int64_t ncell, const uint8_t *type, const int64_t *off, const int64_t *conn, int narr, const LmVtkArray *arr, const char *tag_names, const char *region_names, char *err, size_t errlen)
{
  int (*f)(const char *, int, int64_t, const double *, int64_t, const uint8_t *, const int64_t *, const int64_t *, int, const LmVtkArray *, const char *, const char *, char *, size_t);
  *(void **)&f = module_symbol("vtk", "LmVtkWrite", err, errlen);
  return f ? f(path, kind, np, xyz, ncell, type, off, conn, narr, arr, tag_names, region_names, err, errlen) : 1;
}

int LmMcVtkExtract(const int dims[3], float *values, double *ijk, double iso, long *npts, double **pts, long *ntri, long **tri)
{
  char err[PETSC_MAX_PATH_LEN];
  int (*f)(const int[3], float *, double *, double, long *, double **, long *, long **);
  *(void **)&f = module_symbol("vtk", "LmMcVtkExtract", err, sizeof(err));
  if (!f) {
    (void)PetscInfo(NULL, "%s\n", err);
    return 1;
  }
  return f(dims, values, ijk, iso, npts, pts, ntri, tri);
}

void LmMcVtkFree(double *pts, long *tri)
{
  char err[PETSC_MAX_PATH_LEN];
  void (*f)(double *, long *);
  *(void **)&f = module_symbol("vtk", "LmMcVtkFree", err, sizeof(err));
  if (f) f(pts, tri);
}

PetscErrorCode LmTetGenFill(LmInt np, const double *xyz, const double *size, LmInt ntri, const LmInt *tri, double ratio, double mindihedral, double maxdihedral, double maxvol, const char *extra, PetscBool verbose, LmInt *npout, double **xyzout, LmInt *ntet, LmInt **tet)
{
  PetscErrorCode (*f)(LmInt, const double *, const double *, LmInt, const LmInt *, double, double, double, double, const char *, PetscBool, LmInt *, double **, LmInt *, LmInt **);

  PetscFunctionBegin;
  PetscCall(LmModuleSymbol("tetgen", "LmTetGenFill", (void **)&f));
  PetscCall(f(np, xyz, size, ntri, tri, ratio, mindihedral, maxdihedral, maxvol, extra, verbose, npout, xyzout, ntet, tet));
  PetscFunctionReturn(0);
}

PetscErrorCode LmTetGenFillBackground(LmInt np, const double *xyz, const double *size, LmInt ntri, const LmInt *tri, LmInt nbg, const double *bgxyz, const double *bgsize, LmInt nbgtet, const LmInt *bgtet, double ratio, double mindihedral, double maxdihedral, double maxvol, const char *extra, PetscBool verbose, LmInt *npout, double **xyzout, LmInt *ntet, LmInt **tet)
{
  PetscErrorCode (*f)(LmInt, const double *, const double *, LmInt, const LmInt *, LmInt, const double *, const double *, LmInt, const LmInt *, double, double, double, double, const char *, PetscBool, LmInt *, double **, LmInt *, LmInt **);

  PetscFunctionBegin;
  PetscCall(LmModuleSymbol("tetgen", "LmTetGenFillBackground", (void **)&f));
  PetscCall(f(np, xyz, size, ntri, tri, nbg, bgxyz, bgsize, nbgtet, bgtet, ratio, mindihedral, maxdihedral, maxvol, extra, verbose, npout, xyzout, ntet, tet));
  PetscFunctionReturn(0);
}
