# python/vibroforce/meson.build - the package vibroforce: the extension
# module _vibroforce over the library (vibroforce_dep, static) and the CLI's
# readers (vf_cli_core), and the Python modules. Read by the main project
# (meson.build) and by the pip build (python/meson.build), which both define
# py, vibroforce_dep and vf_cli_core first. In the build tree the modules
# are copied next to the extension, so that the build's python/ folder is
# importable as it is (the tests use it).
numpy_inc = run_command(py, ['-c', 'import numpy; print(numpy.get_include())'],
  check: true).stdout().strip()

vf_py_ext = py.extension_module('_vibroforce',
  files('_ext/module.c', '_ext/params.c', '_ext/columns.c', '_ext/compute.c',
        '_ext/simulate.c', '_ext/sweep.c', '_ext/fit.c'),
  # numpy's C API is a table of function pointers: its macros trip -Wpedantic
  c_args: ['-isystem', numpy_inc, '-Wno-pedantic'],
  link_with: vf_cli_core,
  dependencies: [vibroforce_dep, py.dependency()],
  gnu_symbol_visibility: 'hidden',
  install: true,
  subdir: 'vibroforce')

vf_py_sources = ['__init__.py', '_params.py', '_result.py', '_compute.py', '_sweep.py',
                 '_fit.py']
py.install_sources(vf_py_sources, subdir: 'vibroforce')
foreach f : vf_py_sources
  configure_file(input: f, output: f, copy: true)
endforeach
