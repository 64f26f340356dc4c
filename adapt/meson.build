# sources of adapt/ (append to lumen_sources)
lumen_sources += files('metric.c', 'quality.c', 'topology.c', 'split.c', 'collapse.c', 'swap.c', 'smooth.c',
                       'adapt.c', 'transfer.c', 'hessian.c', 'blmetric.c', 'loop.c')
# until the robust predicates land in src/mesh, a conservative floating-point LmOrient3d
if not import('fs').exists(meson.project_source_root() / 'src/mesh/predicates.c')
  lumen_sources += files('orient_fallback.c')
endif
