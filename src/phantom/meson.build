# src/phantom: synthetic segmentation-like vessel surfaces (one public header: lmphantom.h)
lumen_sources += files('phantom.c', 'centerline.c', 'implicit.c', 'noise.c', 'voxelize.c', 'clip.c',
                       'components.c', 'arch.c', 'pipe.c', 'bifurcation.c', 'aneurysm.c')
lumen_vtk_sources += files('mc_vtk.cxx')
