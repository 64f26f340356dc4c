# sources of solver/ (append to lumen_sources)
lumen_sources += files('p2p1_basis.c', 'p2mesh.c', 'p2p1_kernels.c', 'assemble.c', 'bc_inlet.c', 'ns.c', 'forces.c', 'precond.c', 'pcd.c', 'wss.c', 'output.c', 'section.c', 'isogeom.c', 'curved_wall.c', 'p2p1_iso.c', 'expr.c')
