# src/volume: TetGen core and the volume pipeline (public header lmvolume.h)
lumen_tetgen_sources += files('tetgen_bridge.cxx') # the lazily loaded TetGen module
lumen_sources += files('core.c', 'sliver.c', 'volume.c')
