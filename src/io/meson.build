lumen_sources += files('atomic.c', 'ioutil.c', 'dispatch.c', 'stl.c')
