lumen_sources += files('atomic.c', 'ioutil.c', 'dispatch.c', 'stl.c', 'msh.c', 'medit.c', 'obj.c', 'ply.c', 'vtk.c', 'vtk_bridge.cxx')
