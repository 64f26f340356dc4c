/* Malformed inputs: each of the files generated here must fail with an error that names the file and
   the problem, both through the library (LmMeshRead) and through `lumen convert BAD -o out.stl`
   (env LUMEN_EXE; 25 of them, covering every format and kind of damage), which must exit non-zero and
   leave nothing in its output folder.  The command runs go 4 at a time (start-up dominates). */
#include "iotest.h"
#include "iopriv.h"
#include <sys/stat.h>

typedef struct {
  char        name[64];
  const char *expect; /* substring of the message ("" = any message naming the file) */
  int         cli;    /* also run through `lumen convert` */
} Case;

/* the files also run through the executable (start-up costs ~0.2 s of CPU each): every format and
   every kind of damage, 25 files */
static const char *cli_cases[] = {"empty.stl", "truncated.stl", "wrongcount.stl", "huge.stl", "nan.stl", "inf_ascii.stl", "unterminated.stl", "random.stl", "image.stl", "image.obj", "range.obj", "badheader.ply", "range.ply",
                                  "nan.ply", "range.msh", "nan.msh", "noelements.msh", "huge.msh", "v22.msh", "range.mesh", "negative.mesh", "range.vtu", "nan.vtu", "huge.vtk", "truncated.vtu", NULL};

static Case cases[64];
static int  ncase = 0;

static void add(const char *dir, const char *name, const void *b, size_t n, const char *expect)
{
  char p[512];
  snprintf(p, sizeof(p), "%s/%s", dir, name);
  if (!IoTestWriteBytes(p, b, n)) fprintf(stderr, "cannot write %s\n", p);
  snprintf(cases[ncase].name, sizeof(cases[ncase].name), "%s", name);
  cases[ncase].cli = 0;
  for (int k = 0; cli_cases[k]; k++) cases[ncase].cli |= !strcmp(cli_cases[k], name);
  cases[ncase++].expect = expect;
}
static void addtxt(const char *dir, const char *name, const char *txt, const char *expect) { add(dir, name, txt, strlen(txt), expect); }

/* binary STL with n declared triangles and m records; coordinate value x in record 0 */
static void stl_bin(const char *dir, const char *name, uint32_t n, uint32_t m, float x, const char *expect)
{
  size_t len = 84 + 50 * (size_t)m;
  char  *b   = calloc(len, 1);
  memcpy(b, "binary test", 11);
  lm_st_u32(b + 80, n, 0);
  for (uint32_t t = 0; t < m; t++) {
    float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    if (t == 0) v[4] = x;
    for (int k = 0; k < 9; k++) lm_st_f32(b + 84 + 50 * t + 12 + 4 * k, v[k] + (float)t, 0);
  }
  add(dir, name, b, len, expect);
  free(b);
}

static const char *msh_ok_head = "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n";

int main(int argc, char **argv)
{
  const char *dir, *exe = getenv("LUMEN_EXE");
  char        p[1024];
  static char cmd[1 << 16];

  LM_TEST_BEGIN(argc, argv);
  dir = IoTestTmpDir();
  LM_EXPECT(dir != NULL, "temporary folder");
  if (!dir) goto lm_test_end;
  /* ---- STL ---- */
  addtxt(dir, "empty.stl", "", "empty file");
  stl_bin(dir, "truncated.stl", 100, 30, 1, "truncated or wrong count");
  stl_bin(dir, "wrongcount.stl", 5, 10, 1, "declares 5 triangles");
  stl_bin(dir, "huge.stl", 2147483648u, 2, 1, "declares 2147483648 triangles");
  stl_bin(dir, "nan.stl", 3, 3, NAN, "non-finite");
  addtxt(dir, "inf_ascii.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 inf 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid x\n", "not finite");
  addtxt(dir, "unterminated.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\nendloop\nendfacet\n", "unterminated");
  addtxt(dir, "cutfacet.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0\n", "vertex coordinate");
  addtxt(dir, "quadfacet.stl", "solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n", "more than 3 vertices");
  {
    unsigned char r[1000];
    unsigned      x = 12345;
    for (int i = 0; i < 1000; i++) x = x * 1103515245u + 12345u, r[i] = (unsigned char)(x >> 16);
    add(dir, "random.stl", r, sizeof(r), "not a valid STL");
    add(dir, "random.msh", r, sizeof(r), "not a Gmsh MSH file");
  }
  {
    const unsigned char png[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13, 'I', 'H', 'D', 'R', 0, 0, 0, 1, 0, 0, 0, 1, 8, 6, 0, 0, 0, 0x1f, 0x15, 0xc4, 0x89};
    add(dir, "image.stl", png, sizeof(png), "not an STL file");
    add(dir, "image.obj", png, sizeof(png), "binary data");
    add(dir, "image.vtp", png, sizeof(png), "not a VTK XML file");
  }
  /* ---- OBJ ---- */
  addtxt(dir, "range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 4\n", "out of range");
  addtxt(dir, "negrange.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -4\n", "out of range");
  addtxt(dir, "nan.obj", "v 0 0 0\nv 1 nan 0\nv 0 1 0\nf 1 2 3\n", "not finite");
  addtxt(dir, "nofaces.obj", "# only points\nv 0 0 0\nv 1 0 0\n", "no faces");
  /* ---- PLY ---- */
  addtxt(dir, "badheader.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty floot z\nend_header\n", "unknown property type");
  addtxt(dir, "noformat.ply", "ply\nelement vertex 0\nend_header\n", "no format line");
  addtxt(dir, "range.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n", "out of range");
  addtxt(dir, "inf.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 -inf 0\n0 1 0\n3 0 1 2\n", "non-finite");
  addtxt(dir, "huge.ply", "ply\nformat binary_little_endian 1.0\nelement vertex 2147483648\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\nabc", "declares 2147483648 records");
  addtxt(dir, "negative.ply", "ply\nformat ascii 1.0\nelement vertex -3\nproperty float x\nend_header\n", "negative element count");
  {
    char   b[512];
    size_t n = (size_t)snprintf(b, sizeof(b), "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 1\nproperty list uchar int vertex_indices\nend_header\n");
    size_t h = n;
    float  v[9] = {0, 0, 0, 1, 0, 0, 0, NAN, 0};
    for (int k = 0; k < 9; k++) lm_st_f32(b + n + 4 * k, v[k], 0);
    n += 36;
    b[n++] = 3;
    for (int k = 0; k < 3; k++) lm_st_u32(b + n + 4 * k, (uint32_t)k, 0);
    n += 12;
    add(dir, "nan.ply", b, n, "non-finite");
    add(dir, "truncated.ply", b, h + 20, "truncated");
  }
  /* ---- MSH ---- */
  {
    char b[2048];
    snprintf(b, sizeof(b), "%s$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 9\n$EndElements\n", msh_ok_head);
    addtxt(dir, "range.msh", b, "refers to node 9");
    snprintf(b, sizeof(b), "%s$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 nan 0\n0 1 0\n$EndNodes\n$Elements\n1 1 1 1\n2 1 2 1\n1 1 2 3\n$EndElements\n", msh_ok_head);
    addtxt(dir, "nan.msh", b, "not finite");
    snprintf(b, sizeof(b), "%s$Nodes\n1 3 1 3\n2 1 0 3\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n", msh_ok_head);
    addtxt(dir, "noelements.msh", b, "no $Elements section");
    snprintf(b, sizeof(b), "%s$Nodes\n1 3000000000 1 3\n2 1 0 3\n1\n$EndNodes\n", msh_ok_head);
    addtxt(dir, "huge.msh", b, "declares 3000000000 nodes");
    snprintf(b, sizeof(b), "%s$Nodes\n1 -3 1 3\n$EndNodes\n", msh_ok_head);
    addtxt(dir, "negative.msh", b, "out of range");
    snprintf(b, sizeof(b), "%s$Nodes\n1 4 1 4\n2 1 0 4\n1\n2\n3\n0 0 0\n1 0 0\n0 1 0\n$EndNodes\n", msh_ok_head);
    addtxt(dir, "shortnodes.msh", b, "node tag");
    addtxt(dir, "v22.msh", "$MeshFormat\n2.2 1 8\n$EndMeshFormat\n", "binary MSH 2.2 is not supported");
    addtxt(dir, "v10.msh", "$MeshFormat\n1.0 0 8\n$EndMeshFormat\n", "version 1.0 is not supported");
    addtxt(dir, "v22range.msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n3\n1 0 0 0\n2 1 0 0\n3 0 1 0\n$EndNodes\n$Elements\n1\n1 2 2 1 1 1 2 4\n$EndElements\n", "refers to node 4");
    addtxt(dir, "stl_named.msh", "solid x\nendsolid x\n", "not a Gmsh MSH file");
    /* binary MSH cut inside $Nodes */
    {
      size_t   n = (size_t)snprintf(b, sizeof(b), "$MeshFormat\n4.1 1 8\n");
      uint32_t one = 1;
      uint64_t hdr[4] = {1, 3, 1, 3};
      memcpy(b + n, &one, 4), n += 4;
      n += (size_t)snprintf(b + n, sizeof(b) - n, "\n$EndMeshFormat\n$Nodes\n");
      memcpy(b + n, hdr, sizeof(hdr)), n += sizeof(hdr);
      add(dir, "truncated_bin.msh", b, n + 6, "truncated");
    }
  }
  /* ---- medit ---- */
  addtxt(dir, "range.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\nTriangles\n1\n1 2 4 1\nEnd\n", "refers to vertex 4");
  addtxt(dir, "inf.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 inf 0\n0 1 0 0\nTriangles\n1\n1 2 3 1\nEnd\n", "not finite");
  addtxt(dir, "negative.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n-3\nEnd\n", "negative count");
  addtxt(dir, "huge.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n2147483648\n0 0 0 0\nEnd\n", "declares 2147483648 records");
  addtxt(dir, "noend.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n3\n0 0 0 0\n1 0 0 0\n0 1 0 0\nTriangles\n1\n1 2 3 1\n", "no End");
  /* ---- VTK ---- */
  {
    const char *vtu = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid><Piece NumberOfPoints=\"4\" NumberOfCells=\"1\">\n"
                      "<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">0 0 0 1 0 0 0 1 0 0 0 %s</DataArray></Points>\n"
                      "<Cells><DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">0 1 2 %s</DataArray>\n"
                      "<DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">4</DataArray>\n<DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">10</DataArray></Cells>\n"
                      "</Piece></UnstructuredGrid></VTKFile>\n";
    char b[4096];
    snprintf(b, sizeof(b), vtu, "1", "7");
    addtxt(dir, "range.vtu", b, "refers to point 7");
    snprintf(b, sizeof(b), vtu, "nan", "3");
    addtxt(dir, "nan.vtu", b, "");
    snprintf(b, sizeof(b), "%s", vtu);
    {
      char *q = strstr(b, "NumberOfPoints=\"4\"");
      char  c[4096];
      snprintf(c, sizeof(c), "%.*sNumberOfPoints=\"9000000000\"%s", (int)(q - b), b, q + strlen("NumberOfPoints=\"4\""));
      snprintf(b, sizeof(b), c, "1", "3");
      addtxt(dir, "huge.vtu", b, "impossible in a file");
    }
    addtxt(dir, "huge.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 4000000000 float\n0 0 0\n", "impossible in a file");
    addtxt(dir, "nan.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 nan 0\nPOLYGONS 1 4\n3 0 1 2\n", "");
    addtxt(dir, "range.vtk", "# vtk DataFile Version 3.0\nx\nASCII\nDATASET POLYDATA\nPOINTS 3 float\n0 0 0 1 0 0 0 1 0\nPOLYGONS 1 4\n3 0 1 5\n", "refers to point 5");
    addtxt(dir, "notvtk.vtk", "hello\n", "not a legacy VTK file");
    /* lumen's own VTU/VTP cut in half (raw appended data ends early) */
    {
      LmVolume  v = NULL;
      LmSurface s = NULL;
      char     *buf = NULL;
      size_t    len = 0;
      snprintf(p, sizeof(p), "%s/whole.vtu", dir);
      if (!IoTestVolume(1.0, &v) && !LmVolumeWrite(v, p) && !LmIoReadFile(p, &buf, &len)) add(dir, "truncated.vtu", buf, len / 2, "VTK cannot read it");
      PetscFree(buf);
      unlink(p);
      LmVolumeDestroy(&v);
      snprintf(p, sizeof(p), "%s/whole.vtp", dir);
      if (!IoTestSurface(1.0, &s) && !LmSurfaceWrite(s, p) && !LmIoReadFile(p, &buf, &len)) add(dir, "truncated.vtp", buf, len - 100, "VTK cannot read it");
      PetscFree(buf);
      unlink(p);
      LmSurfaceDestroy(&s);
    }
  }
  printf("%d malformed files\n", ncase);
  LM_EXPECT(ncase >= 25, "at least 25 malformed files (%d)", ncase);
  snprintf(p, sizeof(p), "%s/folder.stl", dir);
  mkdir(p, 0755);
  {
    LmSurface s = NULL;
    IO_EXPECT_FAIL(LmSurfaceRead(p, &s), p, "is a folder");
  }
  /* library: each error names the file and the problem; nothing is returned */
  for (int i = 0; i < ncase; i++) {
    LmSurface s = NULL;
    LmVolume  v = NULL;
    snprintf(p, sizeof(p), "%.400s/%.60s", dir, cases[i].name);
    IO_EXPECT_FAIL(LmMeshRead(p, &s, &v), p, cases[i].expect);
    LM_EXPECT(!s && !v, "%s: no mesh returned on error", cases[i].name);
  }
  /* .sol */
  {
    LmInt   np;
    int     nc;
    double *d = NULL;
    snprintf(p, sizeof(p), "%s/nan.sol", dir);
    IoTestWriteBytes(p, "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n2\n1 1\n1.0\nnan\nEnd\n", 63);
    IO_EXPECT_FAIL(LmSolRead(p, &np, &nc, &d), p, "not finite");
    snprintf(p, sizeof(p), "%s/huge.sol", dir);
    IoTestWriteBytes(p, "MeshVersionFormatted 2\nDimension 3\nSolAtVertices\n2000000000\n1 3\n1.0\nEnd\n", 72);
    IO_EXPECT_FAIL(LmSolRead(p, &np, &nc, &d), p, "declares 2000000000 vertices");
  }
  /* the executable: non-zero exit, a message naming the file, no output or temporary left */
  if (!exe) {
    LM_EXPECT(exe != NULL, "LUMEN_EXE is not set");
  } else {
    size_t n = 0;
    /* one.sh I: convert case I into its own output folder (retried once if MPI fails to start on an
       overloaded machine), 4 at a time */
    n = (size_t)snprintf(cmd, sizeof(cmd),
                         "export OMPI_MCA_ess_singleton_isolated=1\ni=$1; f=$2; mkdir -p out$i\n"
                         "for try in 1 2; do '%s' convert \"$f\" -o out$i/out.stl > log$i.txt 2>&1; echo $? > rc$i.txt\n"
                         "  grep -q 'MPI_INIT failed\\|orte_init failed' log$i.txt || break; done\n",
                         exe);
    snprintf(p, sizeof(p), "%s/one.sh", dir);
    IoTestWriteBytes(p, cmd, n);
    n = 0;
    int ncli = 0;
    for (int i = 0; i < ncase; i++)
      if (cases[i].cli) n += (size_t)snprintf(cmd + n, sizeof(cmd) - n, "%d %s/%s\n", i, dir, cases[i].name), ncli++;
    LM_EXPECT(ncli >= 25, "at least 25 files through the executable (%d)", ncli);
    snprintf(p, sizeof(p), "%s/list.txt", dir);
    IoTestWriteBytes(p, cmd, n);
    snprintf(cmd, sizeof(cmd), "cd '%s' && xargs -P 4 -n 2 sh one.sh < list.txt", dir);
    LM_EXPECT(IoTestRun(cmd), "the command runs");
    for (int i = 0; i < ncase; i++) {
      char   f[600], *log = NULL;
      size_t len = 0;
      int    rc  = -1;
      FILE  *fp;
      if (!cases[i].cli) continue;
      snprintf(f, sizeof(f), "%s/rc%d.txt", dir, i);
      if ((fp = fopen(f, "r"))) {
        if (fscanf(fp, "%d", &rc) != 1) rc = -1;
        fclose(fp);
      }
      snprintf(f, sizeof(f), "%s/log%d.txt", dir, i);
      if (LmIoReadFile(f, &log, &len)) log = NULL;
      snprintf(f, sizeof(f), "%s/out%d", dir, i);
      LM_EXPECT(rc > 0 && rc < 128, "lumen convert %s: exit code %d (a clean failure expected)", cases[i].name, rc);
      LM_EXPECT(log && strstr(log, "lumen: error: ") && strstr(log, cases[i].name) && strstr(log, cases[i].expect), "lumen convert %s: message %s", cases[i].name, log ? log : "(none)");
      LM_EXPECT(IoTestCountFiles(f) == 0, "lumen convert %s left %d files in its output folder", cases[i].name, IoTestCountFiles(f));
      PetscFree(log);
      rmdir(f);
    }
  }
  snprintf(p, sizeof(p), "%s/folder.stl", dir);
  rmdir(p);
  IoTestRemoveDir(dir);
  LM_TEST_END();
}
