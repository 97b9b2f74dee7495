# python/balloon/meson.build — the extension and the package's Python
# files, copied beside it in the build (so build/python imports) and
# installed under the interpreter's site-packages.
fs = import('fs')
# libballoon's and libcont's objects linked in (position independent: they
# are the shared libraries' own), so the module needs no libballoon.so at
# run time and a wheel holds the module alone
balloon_ext = py.extension_module('_balloon', '_balloon.c',
  objects: [libballoon.extract_all_objects(recursive: true), libcont.extract_all_objects(recursive: true)],
  include_directories: [inc, numpy_inc],
  dependencies: [py.dependency(), m_dep, jansson_dep, inih_dep, lapack_dep, thread_dep] + sundials_deps,
  install: true,
  subdir: 'balloon')
balloon_py = ['__init__.py', '_options.py', '_results.py', '_errors.py']
foreach f : balloon_py
  fs.copyfile(f)
endforeach
py.install_sources(balloon_py, subdir: 'balloon')
