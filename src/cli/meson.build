cli_sources = files(
  'main.c',
  'cli_common.c',
  'cli_opts.c',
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
  'out_file.c',
  'sweep_file.c',
  'cmd_verify.c',
  'cmd_fit.c',
  'cmd_uq.c',
  'cmd_planar.c',
  'uq_opts.c',
)

# the command links the shared library and inih only: Ceres' full solver
# is the library's plugin, loaded when a fit or eq 31 needs it
vibroforce_exe = executable('vibroforce', cli_sources,
  dependencies: [vibroforce_shared_dep, inih_dep, thread_dep],
  install: true)

# the man page, made by help2man from the command's own --help (every
# command's help a section of it), and bash completion from the same help;
# not in a subproject (the pip build of the Python package ships neither)
help2man = find_program('help2man', required: false)
if help2man.found() and not meson.is_subproject()
  custom_target('vibroforce.1',
    output: 'vibroforce.1',
    command: [find_program('../../share/make-man.sh'), vibroforce_exe, '@OUTPUT@'],
    depends: vibroforce_exe,
    build_by_default: true,
    install: true,
    install_dir: get_option('mandir') / 'man1')
endif
if not meson.is_subproject()
  install_data('../../share/vibroforce.bash', rename: 'vibroforce',
    install_dir: get_option('datadir') / 'bash-completion' / 'completions')
endif

# libFuzzer targets, one per parser (fuzz/; run by .ci/fuzz.sh): only in a
# clang build, and only built when asked for by name
if cc.get_id() == 'clang'
  fuzz_flags = ['-fsanitize=fuzzer']
  fuzz_cli = files('cli_common.c', 'cli_opts.c', 'ini_file.c', 'out_file.c', 'design_opts.c', 'sweep_file.c')
  fuzz_targets = {
    'fuzz_ini': [],
    'fuzz_grid': [],
    'fuzz_csv': [],
    'fuzz_study': files('cmd_sweep.c', '../../fuzz/stub_sweep_run.c'),
  }
  foreach name, extra : fuzz_targets
    executable(name, files('../../fuzz/' + name + '.c') + fuzz_cli + extra,
      c_args: fuzz_flags, link_args: fuzz_flags,
      dependencies: [vibroforce_dep, inih_dep, nlopt_dep, thread_dep],
      build_by_default: false)
  endforeach
endif

# The CLI's readers and checks as a library, for the Python extension
# (python/vibroforce/meson.build): it reads params files and studies with
# them, and runs a study through cmd_sweep() with its own sweep_run().
vf_cli_core = static_library('vfcli',
  files('cli_common.c', 'cli_opts.c', 'ini_file.c', 'out_file.c', 'design_opts.c',
        'sweep_file.c', 'cmd_sweep.c'),
  dependencies: [vibroforce_dep, inih_dep, nlopt_dep, thread_dep],
  pic: true, build_by_default: false, install: false)
