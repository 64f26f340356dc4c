/* VTK formats: VTP/VTU round trips (bitwise) with tags, names and fields; VTK (python, the library
   ParaView is built on) reads lumen's files and their arrays; lumen reads VTK's legacy .vtk
   (ASCII and binary, polydata and unstructured grids) and triangle strips. */
#include "iotest.h"

#define PY "/usr/bin/python3"

int main(int argc, char **argv)
{
  LmSurface   s = NULL, r = NULL;
  LmVolume    v = NULL, w = NULL;
  char        why[256], p[512], cmd[4096];
  static char py[16384];
  const char *dir;
  int         have_pyvtk = access(PY, X_OK) == 0 && access("/usr/lib/python3/dist-packages/vtkmodules", R_OK) == 0;

  LM_TEST_BEGIN(argc, argv);
  dir = IoTestTmpDir();
  LM_EXPECT(dir != NULL, "temporary folder");
  if (!dir) goto lm_test_end;
  LM_TRY(IoTestSurface(0.1, &s));
  s->tag[3] = LM_IO_TAG_CUSTOM0;
  LM_TRY(LmTagTableSet(&s->tags, LM_IO_TAG_CUSTOM0, "sac"));
  LM_TRY(IoTestVolume(0.3, &v));
  snprintf(p, sizeof(p), "%s/s.vtp", dir);
  {
    double *pr, *vel, *q;
    LmField f[3];
    LM_TRY(PetscMalloc1(s->np, &pr));
    LM_TRY(PetscMalloc1(3 * s->np, &vel));
    LM_TRY(PetscMalloc1(s->ntri, &q));
    for (LmInt i = 0; i < s->np; i++) pr[i] = i + 0.5, vel[3 * i] = 1, vel[3 * i + 1] = -2, vel[3 * i + 2] = i;
    for (LmInt t = 0; t < s->ntri; t++) q[t] = 2.0 * t;
    f[0] = (LmField){"pressure", 1, pr, PETSC_FALSE};
    f[1] = (LmField){"velocity", 3, vel, PETSC_FALSE};
    f[2] = (LmField){"wss", 1, q, PETSC_TRUE};
    LM_TRY(LmSurfaceWriteVTP(s, p, 3, f));
    LM_TRY(PetscFree(pr));
    LM_TRY(PetscFree(vel));
    LM_TRY(PetscFree(q));
  }
  LM_TRY(LmSurfaceRead(p, &r));
  LM_EXPECT(IoTestSameSurface(s, r, why, sizeof(why)), "VTP round trip: %s", why);
  LM_TRY(LmSurfaceDestroy(&r));
  if (have_pyvtk) /* checked by python VTK below, in one run with the VTU */
    snprintf(py, sizeof(py),
             "import vtk\nr=vtk.vtkXMLPolyDataReader(); r.SetFileName('%s'); r.Update(); d=r.GetOutput()\n"
                "assert d.GetNumberOfPoints()==%d and d.GetNumberOfPolys()==%d\n"
                "pd=d.GetPointData(); cd=d.GetCellData()\n"
                "assert abs(sum(pd.GetArray('pressure').GetValue(i) for i in range(%d))-%.17g)<1e-9\n"
                "assert pd.GetArray('velocity').GetNumberOfComponents()==3 and pd.GetArray('velocity').GetTuple3(5)==(1.0,-2.0,5.0)\n"
                "assert cd.GetArray('wss').GetValue(7)==14.0 and cd.GetArray('tag').GetValue(3)==1000 and cd.GetArray('tag').GetValue(31)==3\n"
                "n=d.GetFieldData().GetAbstractArray('tag_names'); assert '1000:sac' in [n.GetValue(i) for i in range(n.GetNumberOfValues())]\n",
             p, (int)s->np, (int)s->ntri, (int)s->np, 0.5 * s->np * s->np);
  snprintf(p, sizeof(p), "%s/v.vtu", dir);
  {
    double *u, *c;
    LmField f[2];
    LM_TRY(PetscMalloc1(3 * v->np, &u));
    LM_TRY(PetscMalloc1(v->ntet + v->nprism, &c));
    for (LmInt i = 0; i < 3 * v->np; i++) u[i] = 0.25 * i;
    for (LmInt i = 0; i < v->ntet + v->nprism; i++) c[i] = 10 + i;
    f[0] = (LmField){"velocity", 3, u, PETSC_FALSE};
    f[1] = (LmField){"quality", 1, c, PETSC_TRUE};
    LM_TRY(LmVolumeWriteVTU(v, p, 2, f));
    LM_TRY(PetscFree(u));
    LM_TRY(PetscFree(c));
  }
  LM_TRY(LmVolumeRead(p, &w));
  LM_EXPECT(IoTestSameVolume(v, w, why, sizeof(why)), "VTU round trip: %s", why);
  LM_TRY(LmVolumeDestroy(&w));
  LM_TRY(LmSurfaceRead(p, &r));
  LM_EXPECT(r->ntri == v->nbtri + 2 * v->nbquad, "the VTU's boundary as a surface (quads split): %d triangles", (int)r->ntri);
  LM_TRY(LmSurfaceDestroy(&r));
  if (have_pyvtk) { /* VTK sees 6 tets, 2 wedges of positive volume, 12 triangles, 4 quads */
    size_t n = strlen(py);
    snprintf(py + n, sizeof(py) - n,
             "r=vtk.vtkXMLUnstructuredGridReader(); r.SetFileName('%s'); r.Update(); g=r.GetOutput()\n"
                "t=[g.GetCellType(i) for i in range(g.GetNumberOfCells())]\n"
                "assert t.count(10)==6 and t.count(13)==2 and t.count(5)==12 and t.count(9)==4, t\n"
                "cd=g.GetCellData(); assert cd.GetArray('region').GetValue(6)==2 and cd.GetArray('quality').GetValue(7)==17.0\n"
                "assert g.GetPointData().GetArray('velocity').GetTuple3(1)==(0.75,1.0,1.25)\n"
                "import numpy as np\nP=lambda c,k: np.array(g.GetPoint(g.GetCell(c).GetPointId(k)))\n"
                "tv=[np.dot(P(c,1)-P(c,0),np.cross(P(c,2)-P(c,0),P(c,3)-P(c,0)))/6 for c in range(6)]\n"
                "assert min(tv)>0 and abs(sum(tv)-0.0135)<1e-12, tv\n"
                "wd=[np.dot(np.cross(P(c,1)-P(c,0),P(c,2)-P(c,0)),P(c,3)-P(c,0)) for c in (6,7)]\n"
                "assert max(wd)<0, wd  # VTK wedge: (0,1,2) faces away from (3,4,5)\n"
             /* legacy files and strips written by VTK itself, read by lumen below */
             "s=vtk.vtkSphereSource(); s.SetThetaResolution(16); s.SetPhiResolution(9); s.Update()\n"
                "for b in (0,1):\n  w=vtk.vtkPolyDataWriter(); w.SetInputData(s.GetOutput()); w.SetFileName('%s/leg%%d.vtk'%%b)\n  w.SetFileTypeToBinary() if b else w.SetFileTypeToASCII(); w.Write()\n"
                "st=vtk.vtkStripper(); st.SetInputData(s.GetOutput()); st.Update(); w=vtk.vtkXMLPolyDataWriter(); w.SetInputData(st.GetOutput()); w.SetFileName('%s/strips.vtp'); w.Write()\n"
                "d=vtk.vtkDelaunay3D(); d.SetInputData(s.GetOutput()); d.Update(); w=vtk.vtkUnstructuredGridWriter(); w.SetInputData(d.GetOutput()); w.SetFileName('%s/ug.vtk'); w.Write()\n"
                "print(d.GetOutput().GetNumberOfCells())\n",
             p, dir, dir, dir);
    snprintf(cmd, sizeof(cmd), "%s/check.py", dir);
    IoTestWriteBytes(cmd, py, strlen(py));
    snprintf(cmd, sizeof(cmd), PY " '%s/check.py' > '%s/py.log' 2>&1", dir, dir);
    LM_EXPECT(IoTestRun(cmd), "python VTK reads lumen's VTP (points, polys, arrays, tag names) and VTU (cell types, arrays, positive tets, VTK-oriented wedges), and writes legacy files");
    for (int b = 0; b < 2; b++) {
      LmSurfaceTopology t;
      snprintf(p, sizeof(p), "%s/leg%d.vtk", dir, b);
      LM_TRY(LmSurfaceRead(p, &r));
      LM_TRY(LmSurfaceComputeTopology(r, &t));
      LM_EXPECT(r->np == 2 + 16 * 7 && r->ntri == 2 * 16 * 7 && t.nboundary_edges == 0 && t.volume > 0, "legacy %s polydata sphere: %d points %d triangles", b ? "binary" : "ASCII", (int)r->np, (int)r->ntri);
      LM_TRY(LmSurfaceDestroy(&r));
    }
    snprintf(p, sizeof(p), "%s/strips.vtp", dir);
    LM_TRY(LmSurfaceRead(p, &r));
    {
      LmSurfaceTopology t;
      LM_TRY(LmSurfaceComputeTopology(r, &t));
      LM_EXPECT(r->ntri == 2 * 16 * 7 && t.nboundary_edges == 0 && t.ninconsistent_edges == 0, "triangle strips: %d triangles, %d inconsistent edges", (int)r->ntri, (int)t.ninconsistent_edges);
    }
    LM_TRY(LmSurfaceDestroy(&r));
    snprintf(p, sizeof(p), "%s/ug.vtk", dir);
    LM_TRY(LmVolumeRead(p, &w));
    LM_EXPECT(w->ntet > 100 && w->np == 2 + 16 * 7, "legacy unstructured grid: %d tets", (int)w->ntet);
    LM_TRY(LmVolumeDestroy(&w));
  }
  LM_TRY(LmSurfaceDestroy(&s));
  LM_TRY(LmVolumeDestroy(&v));
  IoTestRemoveDir(dir);
  LM_TEST_END();
}
