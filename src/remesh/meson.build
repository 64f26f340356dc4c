lumen_sources += files('cotmatrix.c', 'harmonic.c', 'lscm.c', 'partition.c', 'planar_delaunay.c', 'planar_frontal.c', 'mapback.c', 'optimise.c', 'smooth.c', 'remesh.c')
# until the exact predicates of src/mesh (branch geom) land
if not import('fs').exists(meson.project_source_root() / 'src/mesh/predicates.c')
  lumen_sources += files('predicates_fallback.c')
endif
