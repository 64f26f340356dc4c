lumen_sources += files('tags.c', 'util.c', 'surface.c', 'adjacency.c', 'volume.c', 'predicates.c')
