project('vibroforce', ['c', 'cpp'],
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 0.63',
  default_options: [
    'c_std=c11',
    'cpp_std=c++17',
    'warning_level=3',
    'buildtype=debugoptimized',
    'b_ndebug=if-release',
  ])

cc = meson.get_compiler('c')
cxx = meson.get_compiler('cpp')

add_project_arguments('-D_POSIX_C_SOURCE=200809L', language: 'c')
add_project_arguments('-DVF_VERSION="' + meson.project_version() + '"', language: ['c', 'cpp'])

m_dep = cc.find_library('m')
thread_dep = dependency('threads')

# Ceres 2.1 from Debian: the cmake package links the static libceres.a
# without SuiteSparse, so the SuiteSparse libraries are added explicitly
# (see docs/build.md).
suitesparse_deps = []
foreach lib : ['spqr', 'cholmod', 'cxsparse', 'ccolamd', 'camd', 'colamd',
               'amd', 'suitesparseconfig']
  suitesparse_deps += cxx.find_library(lib)
endforeach
ceres_dep = dependency('Ceres', method: 'cmake', modules: ['Ceres::ceres'])
eigen_dep = dependency('eigen3')
nlopt_dep = dependency('nlopt')
# only the Joe-Kuo table of Boost.Random (solvers/sobol_table.cc); header-only
boost_dep = dependency('boost')
inih_dep = dependency('inih')
# SUNDIALS CVODE (BDF with root finding): the slips of the planar
# platform (src/planar_sim.c); the tests' reference integrations use it too
cvode_dep = cc.find_library('sundials_cvode')
nvec_dep = cc.find_library('sundials_nvecserial')
sundials_deps = [cvode_dep, nvec_dep]

inc = include_directories('include')
subdir('include/vibroforce')

lib_sources = files(
  'src/status.c',
  'src/version.c',
  'src/params.c',
  'src/signal.c',
  'src/root1d.c',
  'src/phase.c',
  'src/phase_paper.c',
  'src/onset.c',
  'src/locomotion.c',
  'src/sim.c',
  'src/steady_eqs.c',
  'src/steady.c',
  'src/cycle.c',
  'src/subharmonic.c',
  'src/inverse.c',
  'src/kc_curve.c',
  'src/flexure.c',
  'src/grid.c',
  'src/study.c',
  'src/design.c',
  'src/fit.c',
  'src/fit_trace.c',
  'src/planar.c',
  'src/planar_model.c',
  'src/planar_limit.c',
    'src/planar_pivot.c',
  'src/planar_sim.c',
  'src/uq.c',
)

# The solvers the library itself links: Ceres' header-only TinySolver
# (Eigen), NLopt and the Sobol' table. What needs the full ceres::Solver
# (the calibration on SuiteSparse, eq 31's DENSE_QR system) is the plugin
# below, which ceres_plugin.c loads on first use.
solver_sources = files(
  'solvers/version.cc',
  'solvers/ceres_lsq.cc',
  'solvers/nlopt_opt.c',
  'solvers/sobol_table.cc',
)
plugin_sources = files('solvers/ceres_full.cc', 'solvers/ceres_fit.cc')
# Ceres' headers without its libraries (TinySolver, version.h)
ceres_headers_dep = ceres_dep.partial_dependency(compile_args: true, includes: true)
dl_dep = cc.find_library('dl', required: false)

# The shared library exports the VF_API declarations only (hidden
# visibility, and a version script that keeps the C++ template instances
# of Ceres, Eigen and the standard library local): tests/exports.txt.
# In a subproject (the Python package built by pip, python/meson.build)
# nothing of it is installed: the extension links the static library.
vf_map = meson.current_source_dir() / 'src' / 'vibroforce.map'
# The library's C++ (TinySolver, the Sobol' table) needs only operator new,
# bad_alloc and the exception runtime of libstdc++: linked in statically
# (and kept local by the version script), a process that never fits does
# not map and relocate libstdc++.so, 1.1 of the 2.2 ms a call of the
# command spent starting up beyond /bin/true (tests/bench: startup_ms).
# (Not under a sanitizer, whose runtime must see every operator new.)
cxx = meson.get_compiler('cpp')
static_cxx_runtime = []
if get_option('b_sanitize') == 'none'
  foreach a : ['-static-libstdc++', '-static-libgcc']
    if cxx.has_link_argument(a)
      static_cxx_runtime += a
    endif
  endforeach
endif
libvibroforce = library('vibroforce',
  lib_sources, solver_sources, 'solvers/ceres_plugin.c', vf_version_h,
  include_directories: inc,
  c_args: ['-DVF_CERES_PLUGIN'],
  dependencies: [m_dep, thread_dep, dl_dep, ceres_headers_dep, eigen_dep, nlopt_dep, boost_dep] + sundials_deps,
  gnu_symbol_visibility: 'hidden',
  link_args: (cc.get_linker_id().startswith('ld.') ? ['-Wl,--version-script=' + vf_map] : []) +
    static_cxx_runtime,
  link_depends: vf_map,
  version: meson.project_version(),
  install: not meson.is_subproject())

# The plugin: the full Ceres with SuiteSparse, BLAS, LAPACK and glog behind
# it, mapped only by a process that fits or solves eq 31. Beside
# libvibroforce.so in the build tree, in libdir/vibroforce/ when installed
# (solvers/ceres_plugin.c looks in both).
libvibroforce_ceres = shared_module('vibroforce-ceres',
  plugin_sources,
  include_directories: inc,
  name_prefix: 'lib',
  dependencies: [m_dep, thread_dep, ceres_dep, eigen_dep] + suitesparse_deps,
  gnu_symbol_visibility: 'hidden',
  install: not meson.is_subproject(),
  install_dir: get_option('libdir') / 'vibroforce')

# The same objects as a static library, for what is built here and may use
# internal functions: the tests, the benchmark, the fuzzers and the Python
# extension (whose wheel then needs no libvibroforce.so). Its Ceres is
# linked in: the plugin's table directly, no dlopen.
libvibroforce_static = static_library('vibroforce_static',
  'solvers/ceres_plugin.c', plugin_sources, vf_version_h,
  objects: libvibroforce.extract_objects(lib_sources, solver_sources),
  include_directories: inc,
  dependencies: [m_dep, thread_dep, ceres_dep, eigen_dep, nlopt_dep] + suitesparse_deps + sundials_deps,
  pic: true,
  install: false)

# the command links the shared library, as a C user would (and so that
# tests/fault can interpose its public functions with LD_PRELOAD)
vibroforce_shared_dep = declare_dependency(
  link_with: libvibroforce,
  sources: vf_version_h,
  include_directories: inc,
  dependencies: [m_dep, thread_dep])

vibroforce_dep = declare_dependency(
  link_with: libvibroforce_static,
  sources: vf_version_h,
  include_directories: inc,
  dependencies: [m_dep, thread_dep, ceres_dep, nlopt_dep] + suitesparse_deps + sundials_deps)

if not meson.is_subproject()
  install_subdir('include/vibroforce', install_dir: get_option('includedir'),
    exclude_files: ['version.h.in', 'meson.build'])
  # what the main job needs beside the binary: the studies, the figure
  # scripts and the model and build documents
  install_subdir('studies', install_dir: get_option('datadir') / 'vibroforce')
  install_subdir('plots', install_dir: get_option('datadir') / 'vibroforce')
  install_data('docs/model.md', 'docs/build.md', 'README.md',
    install_dir: get_option('datadir') / 'doc' / 'vibroforce')

  pkg = import('pkgconfig')
  # Cflags and Libs only: the headers need no Eigen, Ceres or NLopt
  # headers, and the shared library brings its own run-time libraries
  # (tests/pkgconfig_test.sh builds a C program with it alone)
  pkg.generate(
    name: 'vibroforce',
    description: 'Design of the manipulator of a vibration-driven microrobot',
    version: meson.project_version(),
    libraries: ['-L${libdir}', '-lvibroforce'],
    subdirs: [])
endif

subdir('src/cli')

# The Python package (python/), an extension module over the library. In a
# subproject it is the pip build's own (python/meson.build).
vf_python_version = meson.project_version()
py_enabled = false
if not meson.is_subproject()
  py = import('python').find_installation(required: get_option('python'))
  if py.found()
    numpy_check = run_command(py, ['-c', 'import numpy; print(numpy.get_include())'],
      check: false)
    if numpy_check.returncode() == 0
      py_enabled = true
      subdir('python/vibroforce')
    elif get_option('python').enabled()
      error('the Python package needs numpy (python3-numpy): ' + numpy_check.stderr())
    endif
  endif
endif

if not meson.is_subproject()
  subdir('tests')
endif

# The Python package's tests (pytest on the build tree's python/ folder,
# against the CLI's JSON and CSV) and its doctests
if py_enabled
  pytest_check = run_command(py, ['-c', 'import pytest'], check: false)
  if pytest_check.returncode() == 0
    test('python', py,
      args: ['-m', 'pytest', '-q', '-p', 'no:cacheprovider',
             meson.project_source_root() / 'python' / 'tests'],
      env: ['PYTHONPATH=' + meson.project_build_root() / 'python',
            'VIBROFORCE_CLI=' + vibroforce_exe.full_path(),
            'VIBROFORCE_SOURCE=' + meson.project_source_root(),
            'PYTHONDONTWRITEBYTECODE=1'],
      depends: [vf_py_ext, vibroforce_exe], timeout: 900, is_parallel: false)
  elif get_option('python').enabled()
    error('the Python package\'s tests need pytest (python3-pytest)')
  endif
endif

# studies/paper.ipynb executed headless: fails if any cell fails
nbconvert = find_program('jupyter-nbconvert', required: false)
if py_enabled and nbconvert.found()
  test('notebook', nbconvert,
    args: ['--to', 'notebook', '--execute', '--ExecutePreprocessor.timeout=600',
           '--output-dir', meson.project_build_root() / 'studies-out',
           meson.project_source_root() / 'studies' / 'paper.ipynb'],
    env: ['PYTHONPATH=' + meson.project_build_root() / 'python',
          'PYDEVD_DISABLE_FILE_VALIDATION=1', 'MPLBACKEND=Agg'],
    depends: vf_py_ext, timeout: 900, is_parallel: false)
endif
