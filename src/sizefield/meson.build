lumen_sources += files('vdb_bridge.cxx')
# OpenVDB's headers use Imath's half type: link it explicitly (Debian's libopenvdb does not pull it in)
deps += dependency('Imath')
