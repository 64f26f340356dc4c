lumen_sources += files('cli.c')
lumen_cli_sources += files('main.c', 'commands.c', 'cmd_info.c', 'cmd_repair.c')
lumen_cli_sources += files('cmd_adapt.c')
