lumen_sources += files('cotmatrix.c', 'cholesky.c', 'harmonic.c', 'lscm.c', 'partition.c', 'planar_delaunay.c', 'planar_frontal.c', 'mapback.c', 'optimise.c', 'guard.c', 'smooth.c', 'remesh.c')
