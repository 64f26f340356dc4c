/* VTK formats through the C++ bridge (vtk_bridge.cxx): read .vtp, legacy .vtk (polydata or
 * unstructured grid) and .vtu; write .vtp (surface, cell array "tag", field data "tag_names") and
 * .vtu (tetrahedra, prisms, optionally the boundary faces; cell arrays "region" and "tag", field data
 * "tag_names"/"region_names"), both with any named point/cell arrays (LmField).  Before VTK sees a
 * file its declared counts are checked against the file size, and after reading every index,
 * coordinate and tag is checked here.  Prisms: lumen's (a,b,c,d,e,f) has (b-a)x(c-a) pointing to
 * the top face; a VTK wedge's first face points away from the second, so lumen writes (a,c,b,d,f,e)
 * (vtkWedge documentation) and reads it back the same way. */
#include "iopriv.h"
#include "vtk_bridge.h"
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <unistd.h>

/* ---- pre-checks of declared counts ------------------------------------------------------------ */
static PetscErrorCode check_counts(const char *path, int kind)
{
  char  *buf;
  size_t len, lim;

  PetscFunctionBegin;
  PetscCall(LmIoReadFile(path, &buf, &len));
  if (!len) {
    PetscCall(PetscFree(buf));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: empty file", path);
  }
  if (kind == 1) { /* legacy: "KEYWORD N" at line starts; every item takes at least a byte */
    static const char *kw[] = {"POINTS", "POLYGONS", "CELLS", "CELL_TYPES", "TRIANGLE_STRIPS", "VERTICES", "LINES", "CELL_DATA", "POINT_DATA", NULL};
    if (strncmp(buf, "# vtk DataFile Version", 22)) {
      PetscCall(PetscFree(buf));
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: not a legacy VTK file (it must start with \"# vtk DataFile Version\")", path);
    }
    lim = len;
    for (size_t i = 0; i < len; i++) {
      if (i && buf[i - 1] != '\n') continue;
      for (int k = 0; kw[k]; k++) {
        size_t m = strlen(kw[k]);
        if (i + m < len && !strncmp(buf + i, kw[k], m) && buf[i + m] == ' ') {
          char     *e;
          long long n;
          errno = 0;
          n     = strtoll(buf + i + m, &e, 10);
          if (e == buf + i + m || errno || n < 0 || (unsigned long long)n > lim) {
            char v[24];
            int  j = 0;
            for (const char *q = buf + i + m + 1; j < 20 && q < buf + len && !isspace((unsigned char)*q); q++) v[j++] = *q;
            v[j] = 0;
            PetscCall(PetscFree(buf));
            SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %s declares \"%s\" items, impossible in a file of %zu bytes (corrupt or truncated)", path, kw[k], v, len);
          }
        }
      }
    }
  } else { /* XML: NumberOfPoints="N" etc.; compressed data is bounded by zlib's ratio (< 1100) */
    static const char *at[] = {"NumberOfPoints=\"", "NumberOfCells=\"", "NumberOfPolys=\"", "NumberOfStrips=\"", "NumberOfVerts=\"", "NumberOfLines=\"", "NumberOfTuples=\"", NULL};
    size_t             i = 0;
    while (i < len && isspace((unsigned char)buf[i])) i++;
    if (len - i < 8 || (strncmp(buf + i, "<?xml", 5) && strncmp(buf + i, "<VTKFile", 8))) {
      PetscCall(PetscFree(buf));
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: not a VTK XML file (it must start with <?xml or <VTKFile)", path);
    }
    lim = 64 * len + 4096;
    for (int k = 0; at[k]; k++) {
      size_t      m = strlen(at[k]);
      const char *p = buf;
      while ((p = strstr(p, at[k]))) {
        char     *e;
        long long n;
        errno = 0;
        n     = strtoll(p + m, &e, 10);
        if (e == p + m || *e != '"' || errno || n < 0 || (unsigned long long)n > lim) {
          char v[24];
          snprintf(v, sizeof(v), "%.20s", p + m);
          if (strchr(v, '"')) *strchr(v, '"') = 0;
          PetscCall(PetscFree(buf));
          SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: %.*s declares \"%s\" items, impossible in a file of %zu bytes (corrupt or truncated)", path, (int)m - 2, at[k], v, len);
        }
        p += m;
      }
    }
  }
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(0);
}

static PetscErrorCode vtk_load(const char *path, int kind, LmVtkData *d)
{
  char err[1024];

  PetscFunctionBegin;
  PetscCall(check_counts(path, kind));
  PetscCheck(!LmVtkRead(path, kind, d, err, sizeof(err)), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s", err);
  {
    PetscErrorCode ierr = 0;
    PetscCheck(d->np < LM_INT_MAX && d->ncell < LM_INT_MAX, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: too many points or cells for 32-bit indices", path);
    for (int64_t i = 0; i < 3 * d->np && !ierr; i++)
      if (!isfinite(d->xyz[i])) {
        ierr = PETSC_ERR_FILE_UNEXPECTED;
        (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: point %lld has a non-finite coordinate (NaN or Inf)", path, (long long)(i / 3));
      }
    for (int64_t c = 0; c < d->ncell && !ierr; c++)
      for (int64_t k = d->off[c]; k < d->off[c + 1] && !ierr; k++)
        if (d->conn[k] < 0 || d->conn[k] >= d->np) {
          ierr = PETSC_ERR_FILE_UNEXPECTED;
          (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, ierr, PETSC_ERROR_INITIAL, "%s: cell %lld refers to point %lld, out of range [0,%lld)", path, (long long)c, (long long)d->conn[k], (long long)d->np);
        }
    if (ierr) {
      LmVtkDataFree(d);
      PetscCall(ierr);
    }
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode names_from(const char *lines, LmTagTable *t)
{
  PetscFunctionBegin;
  for (const char *p = lines; p && *p;) {
    const char *e = strchr(p, '\n');
    char        l[LM_TAG_NAME_LEN + 32], *c, *q;
    size_t      n = e ? (size_t)(e - p) : strlen(p);
    long        id;
    if (n >= sizeof(l)) n = sizeof(l) - 1;
    memcpy(l, p, n);
    l[n] = 0;
    id   = strtol(l, &q, 10);
    c    = strchr(l, ':');
    if (c && q == c && id > 0 && id < LM_INT_MAX && c[1] && strlen(c + 1) < LM_TAG_NAME_LEN) PetscCall(LmTagTableSet(t, (LmInt)id, c + 1));
    p = e ? e + 1 : p + n;
  }
  PetscFunctionReturn(0);
}

static PetscErrorCode standard_names(LmTagTable *t, const LmInt *tag, LmInt n)
{
  PetscFunctionBegin;
  for (LmInt i = 0; i < n; i++)
    if (tag[i] > 0 && !LmTagTableName(t, tag[i])) {
      char nm[LM_TAG_NAME_LEN];
      LmIoTagName(NULL, tag[i], nm, sizeof(nm));
      PetscCall(LmTagTableSet(t, tag[i], nm));
    }
  PetscFunctionReturn(0);
}

static int kind_of(const char *path)
{
  LmFormat f = LmFormatFromPath(path);
  return f == LM_FORMAT_VTP ? 0 : f == LM_FORMAT_VTK ? 1 : 2;
}

static PetscErrorCode surface_from(const char *path, LmVtkData *d, LmSurface s)
{
  LmInt nvol = 0;

  PetscFunctionBegin;
  PetscCall(LmSurfaceSetSize(s, (LmInt)d->np, 0));
  if (d->np) PetscCall(PetscArraycpy(s->xyz, d->xyz, 3 * (size_t)d->np));
  for (int64_t c = 0; c < d->ncell; c++) {
    const int64_t *v   = d->conn + d->off[c];
    int64_t        n   = d->off[c + 1] - d->off[c];
    LmInt          tag = d->tag ? d->tag[c] : 0;
    switch (d->type[c]) {
    case LM_VTK_TRIANGLE:
    case LM_VTK_QUAD:
    case LM_VTK_POLYGON:
      PetscCheck(n >= 3, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: polygon %lld has %lld points", path, (long long)c, (long long)n);
      for (int64_t k = 1; k + 1 < n; k++) PetscCall(LmSurfaceAddTriangle(s, (LmInt)v[0], (LmInt)v[k], (LmInt)v[k + 1], tag, NULL));
      break;
    case LM_VTK_TRIANGLE_STRIP:
      for (int64_t k = 0; k + 2 < n; k++) {
        if (k % 2 == 0) PetscCall(LmSurfaceAddTriangle(s, (LmInt)v[k], (LmInt)v[k + 1], (LmInt)v[k + 2], tag, NULL));
        else PetscCall(LmSurfaceAddTriangle(s, (LmInt)v[k + 1], (LmInt)v[k], (LmInt)v[k + 2], tag, NULL));
      }
      break;
    case LM_VTK_TETRA:
    case LM_VTK_WEDGE: nvol++; break;
    default: break; /* vertices and lines */
    }
  }
  PetscCheck(s->ntri > 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: no polygons in this file (%lld cells, none of them triangles or polygons)", path, (long long)d->ncell);
  PetscCall(names_from(d->tag_names, &s->tags));
  PetscCall(standard_names(&s->tags, s->tag, s->ntri));
  if (nvol) PetscCall(LmSurfaceRemoveUnusedPoints(s, NULL));
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceReadVTK(const char *path, LmSurface *out)
{
  LmVtkData      d;
  LmSurface      s;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(vtk_load(path, kind_of(path), &d));
  PetscCall(LmSurfaceCreate(&s));
  PetscCall(PetscStrncpy(s->name, path, sizeof(s->name)));
  ierr = surface_from(path, &d, s);
  LmVtkDataFree(&d);
  if (ierr) {
    PetscCall(LmSurfaceDestroy(&s));
    PetscCall(ierr);
  }
  *out = s;
  PetscFunctionReturn(0);
}

static PetscErrorCode volume_from(const char *path, LmVtkData *d, LmVolume v)
{
  LmInt n[4] = {0, 0, 0, 0};

  PetscFunctionBegin;
  for (int64_t c = 0; c < d->ncell; c++) {
    int t = d->type[c];
    n[0] += t == LM_VTK_TETRA, n[1] += t == LM_VTK_WEDGE, n[2] += t == LM_VTK_TRIANGLE, n[3] += t == LM_VTK_QUAD;
    PetscCheck(t == LM_VTK_TETRA || t == LM_VTK_WEDGE || t == LM_VTK_TRIANGLE || t == LM_VTK_QUAD || t <= LM_VTK_POLY_LINE, PETSC_COMM_SELF, PETSC_ERR_SUP, "%s: cell %lld has VTK type %d: lumen takes tetrahedra, wedges, triangles and quads", path, (long long)c, t);
  }
  PetscCheck(n[0] + n[1] > 0, PETSC_COMM_SELF, LM_IO_ERR_NOT_VOLUME, "%s: no tetrahedra or wedges in this file (a surface mesh? %d triangles)", path, (int)n[2]);
  PetscCall(LmVolumeReserve(v, (LmInt)d->np, n[0], n[1], n[2], n[3]));
  if (d->np) PetscCall(PetscArraycpy(v->xyz, d->xyz, 3 * (size_t)d->np));
  v->np = (LmInt)d->np;
  for (int64_t c = 0; c < d->ncell; c++) {
    const int64_t *p   = d->conn + d->off[c];
    int64_t        m   = d->off[c + 1] - d->off[c];
    LmInt          tag = d->tag ? d->tag[c] : 0, reg = d->region ? d->region[c] : tag, q[6];
    int            t   = d->type[c];
    int            need = t == LM_VTK_TETRA ? 4 : t == LM_VTK_WEDGE ? 6 : t == LM_VTK_TRIANGLE ? 3 : t == LM_VTK_QUAD ? 4 : -1;
    if (need < 0) continue;
    PetscCheck(m == need, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "%s: cell %lld of VTK type %d has %lld points, not %d", path, (long long)c, t, (long long)m, need);
    for (int k = 0; k < need; k++) q[k] = (LmInt)p[k];
    if (t == LM_VTK_TETRA) PetscCall(LmVolumeAddTet(v, q, reg, NULL));
    else if (t == LM_VTK_WEDGE) {
      LmInt w[6] = {q[0], q[2], q[1], q[3], q[5], q[4]};
      PetscCall(LmVolumeAddPrism(v, w, reg, NULL));
    } else if (t == LM_VTK_TRIANGLE) PetscCall(LmVolumeAddBoundaryTri(v, q, tag, NULL));
    else PetscCall(LmVolumeAddBoundaryQuad(v, q, tag, NULL));
  }
  PetscCall(names_from(d->tag_names, &v->face_tags));
  PetscCall(names_from(d->region_names, &v->region_tags));
  PetscCall(standard_names(&v->face_tags, v->btri_tag, v->nbtri));
  PetscCall(standard_names(&v->face_tags, v->bquad_tag, v->nbquad));
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeReadVTK(const char *path, LmVolume *out)
{
  LmVtkData      d;
  LmVolume       v;
  PetscErrorCode ierr;

  PetscFunctionBegin;
  *out = NULL;
  PetscCall(vtk_load(path, kind_of(path), &d));
  PetscCall(LmVolumeCreate(&v));
  PetscCall(PetscStrncpy(v->name, path, sizeof(v->name)));
  ierr = volume_from(path, &d, v);
  LmVtkDataFree(&d);
  if (ierr) {
    PetscCall(LmVolumeDestroy(&v));
    PetscCall(ierr);
  }
  *out = v;
  PetscFunctionReturn(0);
}

/* ---- writers ---------------------------------------------------------------------------------- */
static PetscErrorCode names_to(const LmTagTable *t, char **out)
{
  size_t n = 1;
  char  *s;

  PetscFunctionBegin;
  *out = NULL;
  if (!t->n) PetscFunctionReturn(0);
  for (LmInt i = 0; i < t->n; i++) n += strlen(t->name[i]) + 16;
  PetscCall(PetscMalloc1(n, &s));
  s[0] = 0;
  for (LmInt i = 0; i < t->n; i++) {
    size_t l = strlen(s);
    snprintf(s + l, n - l, "%d:%s\n", (int)t->id[i], t->name[i]);
  }
  *out = s;
  PetscFunctionReturn(0);
}

static PetscErrorCode check_fields(const char *path, PetscInt nf, const LmField *f, PetscInt npt, PetscInt ncell)
{
  PetscFunctionBegin;
  PetscCheck(nf >= 0 && (nf == 0 || f), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: bad field list", path);
  for (PetscInt k = 0; k < nf; k++) {
    PetscCheck(f[k].name && f[k].name[0], PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: field %d has no name", path, (int)k);
    PetscCheck(strcmp(f[k].name, "tag") && strcmp(f[k].name, "region"), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: field name \"%s\" is reserved for lumen's tags", path, f[k].name);
    PetscCheck(f[k].ncomp >= 1 && f[k].ncomp <= 9, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "%s: field %s has %d components (1..9)", path, f[k].name, (int)f[k].ncomp);
    PetscCheck(f[k].data || !(f[k].cell ? ncell : npt), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: field %s has no data", path, f[k].name);
  }
  PetscFunctionReturn(0);
}

/* write with VTK to a temporary beside path, then rename it into place */
static PetscErrorCode vtk_write(const char *path, int kind, int64_t np, const double *xyz, int64_t ncell, const uint8_t *type, const int64_t *off, const int64_t *conn, int narr, const LmVtkArray *arr, const char *tn, const char *rn)
{
  LmOutFile f;
  char      err[1024];
  int       rc;

  PetscFunctionBegin;
  PetscCall(LmFileOpenAtomic(path, "wb", &f));
  fclose(f.fp);
  f.fp = NULL;
  rc   = LmVtkWrite(f.tmp, kind, np, xyz, ncell, type, off, conn, narr, arr, tn, rn, err, sizeof(err));
  if (rc) {
    PetscCall(LmFileAbort(&f));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "%s: %s", path, strstr(err, ": ") ? strstr(err, ": ") + 2 : err);
  }
  if (rename(f.tmp, f.path)) {
    int e = errno;
    PetscCall(LmFileAbort(&f));
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "%s: cannot move the finished file into place (%s)", path, strerror(e));
  }
  f.tmp[0] = 0;
  PetscFunctionReturn(0);
}

PetscErrorCode LmSurfaceWriteVTP(LmSurface s, const char *path, PetscInt nfields, const LmField *fields)
{
  PetscFunctionBegin;
  PetscCheck(LmFormatFromPath(path) == LM_FORMAT_VTP, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: LmSurfaceWriteVTP writes .vtp files", path);
  PetscCall(LmSurfaceWriteVTKXML(s, path, nfields, fields));
  PetscFunctionReturn(0);
}

/* a surface as VTP (PolyData) or VTU (UnstructuredGrid of triangles), by the extension */
PetscErrorCode LmSurfaceWriteVTKXML(LmSurface s, const char *path, PetscInt nfields, const LmField *fields)
{
  uint8_t    *type;
  int64_t    *off, *conn;
  LmVtkArray *arr;
  char       *tn;
  int        *tag;

  PetscFunctionBegin;
  PetscCall(LmSurfaceCheck(s));
  PetscCall(check_fields(path, nfields, fields, s->np, s->ntri));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &type));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &off));
  PetscCall(PetscMalloc1(3 * (size_t)s->ntri + 1, &conn));
  PetscCall(PetscMalloc1((size_t)s->ntri + 1, &tag));
  PetscCall(PetscMalloc1(nfields + 1, &arr));
  for (LmInt t = 0; t <= s->ntri; t++) off[t] = 3 * (int64_t)t;
  for (LmInt t = 0; t < s->ntri; t++) type[t] = LM_VTK_TRIANGLE, tag[t] = s->tag[t];
  for (size_t k = 0; k < 3 * (size_t)s->ntri; k++) conn[k] = s->tri[k];
  arr[0] = (LmVtkArray){"tag", 1, NULL, tag, 1};
  for (PetscInt k = 0; k < nfields; k++) arr[k + 1] = (LmVtkArray){fields[k].name, (int)fields[k].ncomp, fields[k].data, NULL, fields[k].cell ? 1 : 0};
  PetscCall(names_to(&s->tags, &tn));
  {
    PetscErrorCode ierr = vtk_write(path, LmFormatFromPath(path) == LM_FORMAT_VTU ? 2 : 0, s->np, s->xyz, s->ntri, type, off, conn, (int)nfields + 1, arr, tn, NULL);
    PetscCall(PetscFree(type));
    PetscCall(PetscFree(off));
    PetscCall(PetscFree(conn));
    PetscCall(PetscFree(tag));
    PetscCall(PetscFree(arr));
    PetscCall(PetscFree(tn));
    PetscCall(ierr);
  }
  PetscFunctionReturn(0);
}

PetscErrorCode LmVolumeWriteVTU(LmVolume v, const char *path, PetscInt nfields, const LmField *fields)
{
  PetscBool   bnd = PETSC_TRUE;
  int64_t     nc, ncv = (int64_t)v->ntet + v->nprism, *off, *conn, k = 0, c = 0;
  uint8_t    *type;
  LmVtkArray *arr;
  int        *tag, *reg;
  double    **pad;
  char       *tn, *rn;

  PetscFunctionBegin;
  PetscCheck(LmFormatFromPath(path) == LM_FORMAT_VTU, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s: LmVolumeWriteVTU writes .vtu files", path);
  PetscCall(LmVolumeCheck(v));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-vtu_boundary", &bnd, NULL));
  PetscCall(check_fields(path, nfields, fields, v->np, (PetscInt)ncv));
  nc = ncv + (bnd ? (int64_t)v->nbtri + v->nbquad : 0);
  PetscCall(PetscMalloc1((size_t)nc + 1, &type));
  PetscCall(PetscMalloc1((size_t)nc + 1, &off));
  PetscCall(PetscMalloc1(4 * (size_t)v->ntet + 6 * (size_t)v->nprism + (bnd ? 3 * (size_t)v->nbtri + 4 * (size_t)v->nbquad : 0) + 1, &conn));
  PetscCall(PetscMalloc1((size_t)nc + 1, &tag));
  PetscCall(PetscMalloc1((size_t)nc + 1, &reg));
  PetscCall(PetscMalloc1(nfields + 2, &arr));
  PetscCall(PetscCalloc1(nfields + 1, &pad));
  off[0] = 0;
  for (LmInt i = 0; i < v->ntet; i++, c++) {
    for (int j = 0; j < 4; j++) conn[k++] = v->tet[4 * (size_t)i + j];
    type[c] = LM_VTK_TETRA, reg[c] = v->tet_region[i], tag[c] = 0, off[c + 1] = k;
  }
  for (LmInt i = 0; i < v->nprism; i++, c++) {
    static const int perm[6] = {0, 2, 1, 3, 5, 4};
    for (int j = 0; j < 6; j++) conn[k++] = v->prism[6 * (size_t)i + perm[j]];
    type[c] = LM_VTK_WEDGE, reg[c] = v->prism_region[i], tag[c] = 0, off[c + 1] = k;
  }
  if (bnd) {
    for (LmInt i = 0; i < v->nbtri; i++, c++) {
      for (int j = 0; j < 3; j++) conn[k++] = v->btri[3 * (size_t)i + j];
      type[c] = LM_VTK_TRIANGLE, reg[c] = 0, tag[c] = v->btri_tag[i], off[c + 1] = k;
    }
    for (LmInt i = 0; i < v->nbquad; i++, c++) {
      for (int j = 0; j < 4; j++) conn[k++] = v->bquad[4 * (size_t)i + j];
      type[c] = LM_VTK_QUAD, reg[c] = 0, tag[c] = v->bquad_tag[i], off[c + 1] = k;
    }
  }
  arr[0] = (LmVtkArray){"region", 1, NULL, reg, 1};
  arr[1] = (LmVtkArray){"tag", 1, NULL, tag, 1};
  for (PetscInt f = 0; f < nfields; f++) {
    const double *d = fields[f].data;
    if (fields[f].cell && nc > ncv) { /* cell fields are given per volume cell: zero on the faces */
      PetscCall(PetscCalloc1((size_t)nc * fields[f].ncomp, &pad[f]));
      if (ncv) PetscCall(PetscArraycpy(pad[f], d, (size_t)ncv * fields[f].ncomp));
      d = pad[f];
    }
    arr[f + 2] = (LmVtkArray){fields[f].name, (int)fields[f].ncomp, d, NULL, fields[f].cell ? 1 : 0};
  }
  PetscCall(names_to(&v->face_tags, &tn));
  PetscCall(names_to(&v->region_tags, &rn));
  {
    PetscErrorCode ierr = vtk_write(path, 2, v->np, v->xyz, nc, type, off, conn, (int)nfields + 2, arr, tn, rn);
    for (PetscInt f = 0; f < nfields; f++) PetscCall(PetscFree(pad[f]));
    PetscCall(PetscFree(pad));
    PetscCall(PetscFree(type));
    PetscCall(PetscFree(off));
    PetscCall(PetscFree(conn));
    PetscCall(PetscFree(tag));
    PetscCall(PetscFree(reg));
    PetscCall(PetscFree(arr));
    PetscCall(PetscFree(tn));
    PetscCall(PetscFree(rn));
    PetscCall(ierr);
  }
  PetscFunctionReturn(0);
}
