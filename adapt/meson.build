# sources of adapt/ (append to lumen_sources)
lumen_sources += files('metric.c', 'quality.c', 'topology.c', 'split.c', 'collapse.c', 'swap.c', 'smooth.c', 'relocate.c', 'reorder.c',
                       'adapt.c', 'transfer.c', 'hessian.c', 'blmetric.c', 'loop.c',
                       'surface.c')
