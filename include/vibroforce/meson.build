# include/vibroforce/meson.build - the generated version header
vf_version_parts = meson.project_version().split('.')
vf_version_h = configure_file(input: 'version.h.in', output: 'version.h',
  configuration: {
    'VERSION': meson.project_version(),
    'MAJOR': vf_version_parts[0],
    'MINOR': vf_version_parts[1],
    'PATCH': vf_version_parts[2],
  },
  install: not meson.is_subproject(),
  install_dir: get_option('includedir') / 'vibroforce')
