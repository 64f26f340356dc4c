lumen_sources += files('sizefield.c')
lumen_vdb_sources += files('vdb_bridge.cxx') # the lazily loaded OpenVDB module
# (OpenVDB's headers use Imath's half type: the module links it explicitly, see ../../meson.build)
