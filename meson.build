project('lumen', ['c', 'cpp'],
  version : '0.1.0',
  meson_version : '>=1.0',
  license : 'BSD-2-Clause',
  default_options : ['c_std=c11', 'cpp_std=c++17', 'warning_level=2',
                     'buildtype=debugoptimized', 'b_ndebug=if-release'])

cc = meson.get_compiler('c')
cxx = meson.get_compiler('cpp')
add_project_arguments('-D_POSIX_C_SOURCE=200809L', language : 'c')
add_project_arguments('-Wno-unused-parameter', language : ['c', 'cpp'])

# --- dependencies (Debian 12 packages; see scripts/setup.sh) -------------------------------
mpi = dependency('mpi', language : 'c')
petsc = dependency('PETSc')
m = cc.find_library('m')
vtk_libs = []
foreach n : ['CommonCore', 'CommonDataModel', 'CommonExecutionModel', 'IOXML', 'IOLegacy',
             'IOCore', 'FiltersCore', 'FiltersGeneral', 'ImagingCore', 'CommonMisc', 'CommonSystem', 'IOXMLParser']
  vtk_libs += cxx.find_library('vtk' + n + '-9.1')
endforeach
vtk = declare_dependency(include_directories : include_directories('/usr/include/vtk-9.1', is_system : true),
                         dependencies : vtk_libs)
openvdb = declare_dependency(dependencies : [cxx.find_library('openvdb'), dependency('tbb')])
tetgen = declare_dependency(dependencies : cxx.find_library('tet'), compile_args : ['-DTETLIBRARY'])
deps = [petsc, mpi, m, vtk, openvdb, tetgen]

# --- the library: every stage appends its sources ----------------------------------------
lumen_sources = []
lumen_inc = [include_directories('src/mesh', 'src/io', 'src/repair', 'src/phantom', 'src/remesh',
                                 'src/sizefield', 'src/layers', 'src/volume', 'src/cli', 'solver', 'adapt')]
subdir('src')
subdir('solver')
subdir('adapt')

liblumen = static_library('lumen', lumen_sources, include_directories : lumen_inc, dependencies : deps)
lumen_dep = declare_dependency(link_with : liblumen, include_directories : lumen_inc, dependencies : deps)

lumen_exe = executable('lumen', lumen_cli_sources, dependencies : lumen_dep, install : true)

subdir('tests')
