# python/meson.build - the build of `pip install ./python` (meson-python):
# the package alone, with the library and the CLI's readers built from the
# repository as a subproject (subprojects/vibroforce links to the
# repository's root) and linked statically, so the wheel needs no
# libvibroforce.so. The main project (../meson.build) builds the same
# package from the same python/vibroforce/meson.build.
project('vibroforce', ['c', 'cpp'],
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 0.63',
  default_options: ['c_std=c11', 'cpp_std=c++17', 'warning_level=3',
                    'buildtype=release', 'b_ndebug=if-release'])

vf = subproject('vibroforce')
if vf.get_variable('vf_python_version') != meson.project_version()
  error('python/meson.build has version ' + meson.project_version() + ', the library ' +
        vf.get_variable('vf_python_version') + ': change both')
endif
vibroforce_dep = vf.get_variable('vibroforce_dep')
vf_cli_core = vf.get_variable('vf_cli_core')
py = import('python').find_installation(pure: false)
subdir('vibroforce')
