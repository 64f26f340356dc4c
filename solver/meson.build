# sources of solver/ (append to lumen_sources)
lumen_sources += files('p2p1_basis.c', 'p2mesh.c', 'p2p1_kernels.c', 'assemble.c', 'bc_inlet.c', 'ns.c', 'forces.c', 'precond.c', 'pcd.c', 'wss.c', 'wss_recovery.c', 'output.c', 'section.c', 'isogeom.c', 'curved_wall.c', 'quadric_normals.c', 'p2p1_iso.c', 'expr.c', 'p2mg.c', 'graddiv_weak.c', 'star_smoother.c', 'supg.c')
