cli_sources = files(
  'main.c',
  'cli_common.c',
  'ini_file.c',
  'cmd_onset.c',
  'cmd_simulate.c',
  'cmd_steady.c',
  'cmd_flexure.c',
  'steady_out.c',
)

vibroforce_exe = executable('vibroforce', cli_sources,
  c_args: ['-DVF_VERSION="' + meson.project_version() + '"'],
  dependencies: [vibroforce_dep, inih_dep, nlopt_dep],
  install: true)
