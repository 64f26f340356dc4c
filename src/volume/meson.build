# src/volume: TetGen core and the volume pipeline (public header lmvolume.h)
lumen_sources += files('tetgen_bridge.cxx', 'core.c', 'sliver.c', 'volume.c')
