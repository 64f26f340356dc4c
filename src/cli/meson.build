lumen_sources += files('cli.c')
lumen_cli_sources += files('main.c', 'commands.c', 'cmd_info.c', 'cmd_repair.c', 'cmd_quality.c', 'cmd_convert.c', 'cmd_phantom.c', 'cmd_remesh.c', 'cmd_volume.c', 'cmd_mesh.c')
lumen_cli_sources += files('cmd_solve.c', 'cmd_section.c')
