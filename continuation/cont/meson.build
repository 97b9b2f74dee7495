# continuation/cont/meson.build — cont/version.h from the project's version.
cont_version_h = configure_file(input: 'version.h.in', output: 'version.h',
  configuration: {'VERSION': meson.project_version(),
                  'MAJOR': meson.project_version().split('.')[0],
                  'MINOR': meson.project_version().split('.')[1],
                  'PATCH': meson.project_version().split('.')[2]})
