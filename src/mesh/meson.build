lumen_sources += files('tags.c', 'util.c', 'surface.c', 'adjacency.c', 'volume.c', 'predicates.c', 'aabb.c', 'tritri.c',
                       'selfintersect.c', 'quality.c', 'tasks.c')
