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
inih_dep = dependency('inih')

inc = include_directories('include')

lib_sources = files(
  'src/status.c',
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
  'src/planar_radau.c',
  'src/planar_pivot.c',
  'src/planar_sim.c',
)

solver_sources = files(
  'solvers/version.cc',
  'solvers/ceres_lsq.cc',
  'solvers/nlopt_opt.c',
  'solvers/ceres_fit.cc',
)

libvibroforce = library('vibroforce',
  lib_sources, solver_sources,
  include_directories: inc,
  dependencies: [m_dep, thread_dep, ceres_dep, eigen_dep, nlopt_dep] + suitesparse_deps,
  version: meson.project_version(),
  install: true)

vibroforce_dep = declare_dependency(
  link_with: libvibroforce,
  include_directories: inc,
  dependencies: [m_dep])

install_subdir('include/vibroforce', install_dir: get_option('includedir'))

pkg = import('pkgconfig')
pkg.generate(libvibroforce,
  name: 'vibroforce',
  description: 'Design of the manipulator of a vibration-driven microrobot',
  subdirs: [])

subdir('src/cli')
subdir('tests')
