# src/layers: boundary-layer extrusion (public header lmlayers.h)
lumen_sources += files('layers.c', 'normals.c', 'extrude.c', 'collide.c', 'prism_split.c', 'capsmooth.c')
