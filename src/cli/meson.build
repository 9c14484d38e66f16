cli_sources = files(
  'main.c',
  'cli_common.c',
  'ini_file.c',
  'cmd_onset.c',
  'cmd_locomotion.c',
  'cmd_simulate.c',
  'cmd_steady.c',
  'cmd_flexure.c',
  'steady_out.c',
  'cmd_sweep.c',
  'sweep_run.c',
  'cmd_merge.c',
  'cmd_design.c',
  'design_opts.c',
  'cmd_fit.c',
)

vibroforce_exe = executable('vibroforce', cli_sources,
  dependencies: [vibroforce_dep, inih_dep, nlopt_dep, thread_dep],
  install: true)
