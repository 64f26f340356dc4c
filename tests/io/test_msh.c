/* Gmsh MSH 4.1: ASCII and binary round trips (bitwise) of surfaces and mixed volumes with tags and
   region names; gmsh 4.x and meshio read what lumen writes, and lumen reads what gmsh writes. */
#include "iotest.h"

static PetscErrorCode write_with(PetscBool binary, PetscErrorCode (*fn)(void *, const char *), void *obj, const char *path)
{
  PetscFunctionBegin;
  PetscCall(PetscOptionsSetValue(NULL, "-msh_binary", binary ? "1" : "0"));
  PetscCall(fn(obj, path));
  PetscCall(PetscOptionsClearValue(NULL, "-msh_binary"));
  PetscFunctionReturn(0);
}
static PetscErrorCode ws(void *o, const char *p) { return LmSurfaceWrite((LmSurface)o, p); }
static PetscErrorCode wv(void *o, const char *p) { return LmVolumeWrite((LmVolume)o, p); }

int main(int argc, char **argv)
{
  LmSurface   s = NULL, r = NULL;
  LmVolume    v = NULL, w = NULL;
  char        why[256], p[512], cmd[2048];
  const char *dir;
  int         have_gmsh = IoTestRun("command -v gmsh > /dev/null 2>&1");
  int         have_meshio = access("/usr/bin/python3", X_OK) == 0 && access("/usr/lib/python3/dist-packages/meshio", R_OK) == 0;

  LM_TEST_BEGIN(argc, argv);
  dir = IoTestTmpDir();
  LM_EXPECT(dir != NULL, "temporary folder");
  if (!dir) goto lm_test_end;
  LM_TRY(IoTestSurface(0.1, &s));
  LM_TRY(IoTestVolume(0.3, &v));
  for (int b = 0; b < 2; b++) {
    snprintf(p, sizeof(p), "%s/s%d.msh", dir, b);
    LM_TRY(write_with((PetscBool)b, ws, s, p));
    LM_TRY(LmSurfaceRead(p, &r));
    LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "%s surface MSH round trip: %s", b ? "binary" : "ASCII", why);
    LM_TRY(LmSurfaceDestroy(&r));
    snprintf(p, sizeof(p), "%s/v%d.msh", dir, b);
    LM_TRY(write_with((PetscBool)b, wv, v, p));
    LM_TRY(LmVolumeRead(p, &w));
    LM_EXPECT(IoTestSameVolume(v, w, why, sizeof(why)), "%s volume MSH round trip: %s", b ? "binary" : "ASCII", why);
    LM_TRY(LmVolumeDestroy(&w));
    /* the volume read as a surface: its boundary triangles */
    LM_TRY(LmSurfaceRead(p, &r));
    LM_EXPECT(r->ntri == v->nbtri + 2 * v->nbquad, "boundary of the volume (quads split): %d triangles", (int)r->ntri);
    LM_TRY(LmSurfaceDestroy(&r));
    if (have_meshio) { /* meshio reads the volume, and lumen reads what meshio writes of the surface
                          (meshio cannot write entities holding two element types, such as the wall's
                          triangles and quads) */
      snprintf(cmd, sizeof(cmd),
               "/usr/bin/python3 -c \"\nimport meshio,sys\nm=meshio.read('%s')\nc={}\nfor b in m.cells: c[b.type]=c.get(b.type,0)+len(b.data)\n"
               "assert c=={'triangle':12,'quad':4,'tetra':6,'wedge':2}, c\nassert len(m.points)==12\n"
               "n={k:v[0] for k,v in m.field_data.items()}\nassert n=={'wall':1,'inlet':2,'outlet_1':3,'fluid':1,'fluid_layer':2}, n\n"
               "ph=[list(x) for x in m.cell_data['gmsh:physical']]\nassert sorted(set(sum(ph,[])))==[1,2,3], ph\n"
               "m=meshio.read('%s/s%d.msh'); meshio.write('%s/s%d.meshio.msh', m, file_format='gmsh', binary=%s)\n\"",
               p, dir, b, dir, b, b ? "True" : "False");
      LM_EXPECT(IoTestRun(cmd), "meshio reads %s with the right cells and physical names, and re-writes s%d.msh", p, b);
      snprintf(cmd, sizeof(cmd), "%s/s%d.meshio.msh", dir, b);
      LM_TRY(LmSurfaceRead(cmd, &r));
      LM_EXPECT(r->np == s->np && r->ntri == s->ntri && !memcmp(r->xyz, s->xyz, sizeof(double) * 3 * s->np) && !memcmp(r->tri, s->tri, sizeof(LmInt) * 3 * s->ntri), "lumen reads meshio's MSH: %d points %d triangles", (int)r->np, (int)r->ntri);
      {
        int ok = 1;
        for (LmInt i = 0; i < s->ntri; i++) ok &= r->tag[i] == s->tag[i];
        LM_EXPECT(ok, "tags survive meshio");
      }
      LM_TRY(LmSurfaceDestroy(&r));
    }
    if (have_gmsh) {
      char q[600];
      snprintf(q, sizeof(q), "%s/g%d.msh", dir, b);
      /* gmsh opens lumen's file and re-saves it (MSH 4.1, same binary-ness); lumen reads that back */
      snprintf(cmd, sizeof(cmd), "gmsh -v 1 '%s' -0 -save_all -format msh41 %s -o '%s' > '%s.log' 2>&1", p, b ? "-bin" : "", q, q);
      LM_EXPECT(IoTestRun(cmd), "gmsh opens and re-saves %s", p);
      LM_TRY(LmVolumeRead(q, &w));
      LM_EXPECT(w->ntet == 6 && w->nprism == 2 && w->nbtri == 12 && w->nbquad == 4, "gmsh's re-save: %d tets %d prisms %d triangles %d quads", (int)w->ntet, (int)w->nprism, (int)w->nbtri, (int)w->nbquad);
      {
        int ok = 1;
        for (LmInt i = 0; i < w->nbtri; i++) ok &= w->btri_tag[i] >= 1 && w->btri_tag[i] <= 3;
        for (LmInt i = 0; i < w->ntet; i++) ok &= w->tet_region[i] == 1;
        LM_EXPECT(ok && LmTagTableFind(&w->face_tags, "outlet_1") == 3 && LmTagTableFind(&w->region_tags, "fluid") == 1, "gmsh keeps tags and names");
      }
      LM_TRY(LmVolumeDestroy(&w));
    }
  }
  if (have_gmsh) { /* a file gmsh meshes itself (with points and lines, which lumen skips); gmsh's
                      binary files were read above (its re-saves) */
    const char *geo = "SetFactory(\"OpenCASCADE\");\nBox(1)={0,0,0,1,1,2};\nPhysical Surface(\"wall\")={1,2,3,4};\nPhysical Surface(\"inlet\")={5};\nPhysical Surface(\"outlet_1\")={6};\nPhysical Volume(\"fluid\")={1};\nMesh.MeshSizeMax=0.4;\n";
    char        g[600], m2[600];
    snprintf(g, sizeof(g), "%s/box.geo", dir);
    LM_EXPECT(IoTestWriteBytes(g, geo, strlen(geo)), "write");
    for (int b = 0; b < 2; b++) { /* MSH 4.1 ASCII, then MSH 2.2 ASCII */
      snprintf(m2, sizeof(m2), "%s/box%d.msh", dir, b);
      snprintf(cmd, sizeof(cmd), "gmsh -v 1 -3 '%s' -format %s -o '%s' > /dev/null 2>&1", g, b ? "msh22" : "msh41", m2);
      LM_EXPECT(IoTestRun(cmd), "gmsh meshes a box");
      LM_TRY(LmVolumeRead(m2, &w));
      {
        int    ok = w->ntet > 10 && w->nbtri > 10;
        double vol = 0;
        for (LmInt i = 0; i < w->ntet; i++) vol += IoTestTetVol(&w->xyz[3 * w->tet[4 * i]], &w->xyz[3 * w->tet[4 * i + 1]], &w->xyz[3 * w->tet[4 * i + 2]], &w->xyz[3 * w->tet[4 * i + 3]]) / 6;
        for (LmInt i = 0; i < w->nbtri; i++) ok &= w->btri_tag[i] == LmTagTableFind(&w->face_tags, "wall") || w->btri_tag[i] == LmTagTableFind(&w->face_tags, "inlet") || w->btri_tag[i] == LmTagTableFind(&w->face_tags, "outlet_1");
        LM_EXPECT(ok && PetscAbsReal(vol - 2.0) < 1e-9, "gmsh %s box: %d tets, volume %.12g, tags named", b ? "MSH 2.2" : "MSH 4.1", (int)w->ntet, vol);
      }
      LM_TRY(LmVolumeDestroy(&w));
    }
  }
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmVolumeDestroy(&v));
  IoTestRemoveDir(dir);
  LM_TEST_END();
}
