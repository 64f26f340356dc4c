# sources of src/repair (append to lumen_sources)
lumen_sources += files('halfedge.c', 'weld.c', 'degenerate.c', 'nonmanifold.c', 'components.c', 'orient.c',
                       'holes.c', 'caps.c', 'handles.c', 'intersect.c', 'repair.c')
