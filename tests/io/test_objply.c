/* OBJ and PLY: round trips (bitwise; ASCII with %.17g) with tags; hand-made inputs exercising polygon
   triangulation, negative and v/t/n indices, groups, big-endian binary PLY with float coordinates,
   extra properties and elements; meshio reads lumen's PLY. */
#include "iotest.h"
#include "iopriv.h"

static PetscErrorCode rt(LmSurface s, const char *path, const char *opt, LmSurface *r)
{
  PetscFunctionBegin;
  if (opt) PetscCall(PetscOptionsSetValue(NULL, opt, "1"));
  PetscCall(LmSurfaceWrite(s, path));
  if (opt) PetscCall(PetscOptionsClearValue(NULL, opt));
  PetscCall(LmSurfaceRead(path, r));
  PetscFunctionReturn(0);
}

int main(int argc, char **argv)
{
  LmSurface   s = NULL, r = NULL;
  char        why[256], p[512], q[512], cmd[2048];
  const char *dir;
  int         have_meshio = access("/usr/bin/python3", X_OK) == 0 && access("/usr/lib/python3/dist-packages/meshio", R_OK) == 0;

  LM_TEST_BEGIN(argc, argv);
  dir = IoTestTmpDir();
  LM_EXPECT(dir != NULL, "temporary folder");
  if (!dir) goto lm_test_end;
  LM_TRY(IoTestSurface(0.1, &s));
  /* interleave tags so that order preservation is tested */
  s->tag[1] = LM_TAG_INLET;
  s->tag[5] = LM_IO_TAG_CUSTOM0;
  LM_TRY(LmTagTableSet(&s->tags, LM_IO_TAG_CUSTOM0, "aneurysm_sac"));
  snprintf(p, sizeof(p), "%s/a.obj", dir);
  LM_TRY(rt(s, p, NULL, &r));
  LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "OBJ round trip: %s", why);
  LM_TRY(LmSurfaceDestroy(&r));
  snprintf(p, sizeof(p), "%s/a.ply", dir);
  LM_TRY(rt(s, p, "-ply_binary", &r));
  LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "binary PLY round trip: %s", why);
  LM_TRY(LmSurfaceDestroy(&r));
  /* (meshio 5.0's binary PLY reader cannot take a face property beside vertex_indices, such as "tag";
     lumen leaves it out of untagged surfaces, checked below) */
  snprintf(p, sizeof(p), "%s/b.ply", dir);
  LM_TRY(rt(s, p, NULL, &r));
  LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "ASCII PLY round trip: %s", why);
  LM_TRY(LmSurfaceDestroy(&r));
  snprintf(q, sizeof(q), "%s", p); /* meshio reads it below */
  for (LmInt t = 0; t < s->ntri; t++) s->tag[t] = 0;
  LM_TRY(LmTagTableClear(&s->tags));
  snprintf(p, sizeof(p), "%s/c.ply", dir);
  LM_TRY(rt(s, p, "-ply_binary", &r));
  LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "untagged binary PLY round trip: %s", why);
  LM_TRY(LmSurfaceDestroy(&r));
  if (have_meshio) {
    snprintf(cmd, sizeof(cmd), "/usr/bin/python3 -c \"import meshio\nfor f in ('%s','%s'):\n  m=meshio.read(f); assert len(m.points)==%d and sum(len(b.data) for b in m.cells)==%d\" 2> /dev/null", q, p, (int)s->np, (int)s->ntri);
    LM_EXPECT(IoTestRun(cmd), "meshio reads lumen's ASCII PLY with tags and untagged binary PLY");
  }
  LM_TRY(LmSurfaceDestroy(&s));

  /* OBJ from elsewhere: a cube of quads, negative indices, v/t/n entries, groups */
  {
    const char *txt = "# cube\nmtllib x.mtl\no cube\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\nvt 0 0\nvn 0 0 1\n"
                      "g inlet\nusemtl m\ns 1\nf 1/1/1 4/1/1 3/1/1 2/1/1\ng wall\nf 1//1 2//1 6//1 5//1\nf -7 -6 -2 -3\nf 3 4 8 7\nf 4 1 5 8\n"
                      "g outlet_2\nf 5 6 7 8\n";
    snprintf(p, sizeof(p), "%s/cube.obj", dir);
    LM_EXPECT(IoTestWriteBytes(p, txt, strlen(txt)), "write");
    LM_TRY(LmSurfaceRead(p, &r));
    {
      LmSurfaceTopology t;
      LM_TRY(LmSurfaceComputeTopology(r, &t));
      LM_EXPECT(r->np == 8 && r->ntri == 12 && t.nboundary_edges == 0 && t.ninconsistent_edges == 0 && PetscAbsReal(t.volume - 1) < 1e-14, "OBJ cube: %d points %d triangles, volume %g", (int)r->np, (int)r->ntri, t.volume);
      LM_EXPECT(r->tag[0] == LM_TAG_INLET && r->tag[2] == LM_TAG_WALL && r->tag[11] == LM_TAG_OUTLET0 + 2, "OBJ groups as tags: %d %d %d", (int)r->tag[0], (int)r->tag[2], (int)r->tag[11]);
      LM_EXPECT(r->tri[12] == 1 && r->tri[13] == 2 && r->tri[14] == 6, "negative indices: %d %d %d", (int)r->tri[12], (int)r->tri[13], (int)r->tri[14]);
    }
    LM_TRY(LmSurfaceDestroy(&r));
  }
  /* PLY from elsewhere: big-endian, float coordinates with normals and colours, a quad, an extra
     element with a list, uchar counts and int indices */
  {
    char   b[4096];
    size_t n = 0;
    n += (size_t)snprintf(b + n, sizeof(b) - n, "ply\r\nformat binary_big_endian 1.0\ncomment made by hand\nobj_info test\nelement vertex 4\nproperty float x\nproperty float y\nproperty float z\n"
                                               "property float nx\nproperty uchar red\nelement face 1\nproperty list uchar int vertex_indices\nproperty uchar flags\n"
                                               "element material 1\nproperty list uchar float params\nend_header\n");
    for (int i = 0; i < 4; i++) {
      float x[4] = {(float)(i == 1 || i == 2), (float)(i >= 2), 0.25f, 1};
      for (int c = 0; c < 4; c++) {
        lm_st_f32(b + n, x[c], 1);
        n += 4;
      }
      b[n++] = (char)200;
    }
    b[n++] = 4;
    for (int i = 0; i < 4; i++) {
      lm_st_u32(b + n, (uint32_t)i, 1);
      n += 4;
    }
    b[n++] = 7;
    b[n++] = 2;
    lm_st_f32(b + n, 1.5f, 1), n += 4;
    lm_st_f32(b + n, 2.5f, 1), n += 4;
    snprintf(p, sizeof(p), "%s/be.ply", dir);
    LM_EXPECT(IoTestWriteBytes(p, b, n), "write");
    LM_TRY(LmSurfaceRead(p, &r));
    LM_EXPECT(r->np == 4 && r->ntri == 2 && r->xyz[3] == 1 && r->xyz[2] == 0.25 && r->tri[3] == 0 && r->tri[4] == 2 && r->tri[5] == 3, "big-endian PLY quad: %d points %d triangles", (int)r->np, (int)r->ntri);
    LM_TRY(LmSurfaceDestroy(&r));
  }
  IoTestRemoveDir(dir);
  LM_TEST_END();
}
