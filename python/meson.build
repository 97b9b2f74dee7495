# python/meson.build — the Python module `balloon`: a C extension
# (_balloon, CPython's C API and numpy's) over libballoon's objects, and
# the package's Python half.  From a build it imports as
#   PYTHONPATH=build/python python3 -c 'import balloon'
# (the module and the package's files are laid out in build/python/balloon/).
# The interpreter: -Dpython3=PATH, or Debian's /usr/bin/python3 where it is
# (a python3 earlier on PATH, pyenv's say, has no Debian numpy)
# (meson-python names its own, the venv's, in a native file: -Dwheel=true
# takes that one)
py_mod = import('python')
py_name = get_option('python3')
if get_option('wheel')
  py = py_mod.find_installation(required: true)
else
  if py_name == ''
    py_name = import('fs').exists('/usr/bin/python3') ? '/usr/bin/python3' : 'python3'
  endif
  py = py_mod.find_installation(py_name, required: get_option('python'))
endif
if py.found()
  # meson 1.0 has no numpy dependency object: its headers from the interpreter
  numpy_inc_run = run_command(py, '-c', 'import numpy; print(numpy.get_include())', check: false)
  if numpy_inc_run.returncode() != 0
    if get_option('python').enabled()
      error('numpy not found for ' + py.full_path() + ': apt-get install python3-numpy')
    endif
    message('Python module not built: no numpy for ' + py.full_path())
  else
    numpy_inc = include_directories(numpy_inc_run.stdout().strip())
    subdir('balloon')
  endif
endif
