cmocka_dep = dependency('cmocka')

ref_lib = static_library('vfref', 'reference/hybrid_ref.c', 'reference/planar_ref.c',
  include_directories: inc,
  dependencies: [cvode_dep, nvec_dep, m_dep])

test_deps = [vibroforce_dep, cmocka_dep, m_dep]
test_env = ['CMOCKA_MESSAGE_OUTPUT=stdout']

foreach t : ['signal', 'sim', 'onset', 'steady', 'cycle', 'kc_curve', 'grid', 'design', 'fit', 'uq', 'planar']
  exe = executable('test_' + t, 'test_' + t + '.c',
    include_directories: [inc, include_directories('.')],
    link_with: ref_lib,
    dependencies: test_deps + [cvode_dep, nvec_dep])
  test(t, exe, env: test_env, timeout: 300)
endforeach

# our Sobol' points against Boost.Random's generator
test('sobol_boost', executable('test_sobol_boost', 'test_sobol_boost.cc',
    dependencies: [vibroforce_dep, boost_dep]))

executable('vibroforce-bench', 'bench/bench.c',
  c_args: ['-DVF_CLI_PATH="' + vibroforce_exe.full_path() + '"'],
  dependencies: [vibroforce_dep, thread_dep],
  install: false)

test('cli', find_program('bash'),
  args: [files('cli_test.sh'), vibroforce_exe.full_path()],
  depends: vibroforce_exe, timeout: 300)

test('sweep', find_program('bash'),
  args: [files('sweep_test.sh'), vibroforce_exe.full_path()],
  depends: vibroforce_exe, timeout: 600)

# what every ok promises, over random points of the whole input domain
test('property', executable('test_property', 'test_property.c',
    include_directories: [inc, include_directories('.')],
    dependencies: test_deps),
  env: test_env, timeout: 600)

# the extreme inputs of every command, under timeout, with their invariants
test('extreme', find_program('bash'),
  args: [files('extreme_test.sh'), vibroforce_exe.full_path()],
  depends: vibroforce_exe, timeout: 600)

# faults on demand (LD_PRELOAD) for the catalogue of bad input and faults
fault_lib = shared_module('vffault', 'fault/fault.c',
  include_directories: inc,
  dependencies: [cc.find_library('dl', required: false), thread_dep])

test('files', find_program('bash'),
  args: [files('files_test.sh'), vibroforce_exe.full_path(), fault_lib.full_path()],
  depends: [vibroforce_exe, fault_lib], timeout: 900)

# vibroforce fit from the command line: bad input, outputs, traces
test('fit_cli', find_program('bash'),
  args: [files('fit_cli_test.sh'), vibroforce_exe.full_path()],
  depends: vibroforce_exe, timeout: 300)

# vibroforce uq, sweep --points, design --robust from the command line
test('uq_cli', find_program('bash'),
  args: [files('uq_test.sh'), vibroforce_exe.full_path()],
  depends: vibroforce_exe, timeout: 300)

# the C packaging: only the public API exported, and a plain C program
# built from the installed headers, library and pkg-config file alone
test('exports', find_program('bash'),
  args: [files('exports_test.sh'), libvibroforce.full_path(), files('exports.txt'),
         meson.project_source_root() / 'include', meson.project_build_root() / 'include'],
  depends: libvibroforce, timeout: 60)

test('pkgconfig', find_program('bash'),
  args: [files('pkgconfig_test.sh'), meson.project_build_root(), files('pkgconfig/embed.c'),
         vibroforce_exe.full_path(), cc.cmd_array()[0], get_option('b_sanitize')],
  depends: [libvibroforce, vibroforce_exe], timeout: 120, is_parallel: false)

# meson install: the binary, library, headers, man page, completion,
# studies, plots and docs land where they belong
test('install', find_program('install_test.sh'),
  args: [meson.project_build_root()],
  depends: vibroforce_exe, timeout: 300)

test('planar_cli', find_program('bash'),
  args: [files('planar_test.sh'), vibroforce_exe.full_path()],
  depends: vibroforce_exe, timeout: 300)
