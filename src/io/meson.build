lumen_sources += files('dispatch_placeholder.c')
