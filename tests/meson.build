# tests/meson.build — the suite is the specification: `meson test -C build`.
cmocka_dep = dependency('cmocka', required: get_option('tests'))
if not cmocka_dep.found()
  subdir_done()
endif

internal_inc = [include_directories('../continuation'), inc]
foreach t : ['material', 'jacobian', 'solve', 'continuation', 'folds', 'multishoot', 'fastvec', 'clock', 'library', 'stability', 'quadrature', 'motion', 'criticality', 'trace_object']
  exe = executable('test_' + t, 'test_' + t + '.c',
    dependencies: [balloon_dep, cmocka_dep], include_directories: internal_inc)
  test(t, exe, timeout: 300, protocol: 'tap', env: ['CMOCKA_MESSAGE_OUTPUT=TAP'])
endforeach

# the program's job runner and output folders (src/jobs/, src/files/), compiled in here
jobs_test = executable('test_jobs', 'test_jobs.c', '../src/jobs/jobs.c', '../src/files/atomic.c', '../src/files/outdir.c',
  dependencies: [cmocka_dep, thread_dep], include_directories: include_directories('../src/jobs', '../src/files', '../src/common'))
test('jobs', jobs_test, timeout: 60, protocol: 'tap', env: ['CMOCKA_MESSAGE_OUTPUT=TAP'])

test('cli', find_program('bash'), args: [files('test_cli.sh'), balloon_exe], timeout: 300,
  protocol: 'tap')

python = find_program('python3')
test('trace', python, args: [files('test_trace.py'), balloon_exe], timeout: 900, protocol: 'tap')
test('batch', find_program('bash'), args: [files('test_batch.sh'), balloon_exe,
  meson.project_source_root() / 'data' / 'scenes'], timeout: 1200, protocol: 'tap', is_parallel: false)
# the same stability changes at any step (the drag curves of Fig. 3; the whole matrix: --full, by hand)
test('stability-matrix', python, args: [files('stability_matrix.py'), balloon_exe], timeout: 900, protocol: 'tap')
test('extremes', python, args: [files('test_extremes.py'), balloon_exe], timeout: 600, protocol: 'tap')
test('robust', find_program('bash'), args: [files('test_robust.sh'), balloon_exe,
  meson.project_source_root() / 'data' / 'scenes'], timeout: 900, protocol: 'tap', is_parallel: false)
# the docs' examples: their outputs are what the program prints, and every command runs
test('docs', python, args: [meson.project_source_root() / 'scripts' / 'docs-examples', '--check',
  meson.project_build_root()], timeout: 900, protocol: 'tap', depends: [balloon_exe])
# fuzzing, short and seeded: the scene loader and the shape reader under libFuzzer (clang), command lines mutated
test('fuzz-parsers', find_program('bash'), args: [meson.project_source_root() / 'tests' / 'fuzz' / 'run', '15'],
  timeout: 300, protocol: 'tap', is_parallel: false)
test('fuzz-cli', python, args: [meson.project_source_root() / 'tests' / 'fuzz' / 'fuzz_cli.py', balloon_exe, '300', '1'],
  timeout: 600, protocol: 'tap')
test('simulate', find_program('bash'), args: [files('test_simulate.sh'), balloon_exe], timeout: 300, protocol: 'tap')
# the Python module (python/): pytest under the module's interpreter, one
# TAP line a test (tests/python/conftest.py); under the sanitizers the
# interpreter, not built with them, loads ASan's runtime first
if is_variable('balloon_ext')
  py_env = environment()
  py_env.set('PYTHONPATH', meson.project_build_root() / 'python')
  py_env.set('PYTHONDONTWRITEBYTECODE', '1')
  py_env.set('BALLOON_EXE', balloon_exe.full_path())
  if get_option('b_sanitize').contains('address')
    libasan = run_command(cc.cmd_array() + ['-print-file-name=libasan.so'], check: true).stdout().strip()
    py_env.set('LD_PRELOAD', libasan)
    # CPython keeps its own allocations to the end: no leak check of the
    # interpreter (the RSS test checks ours); no quarantine, so that RSS
    # measures what is held, not what ASan holds back
    py_env.set('ASAN_OPTIONS', 'detect_leaks=0:abort_on_error=1:quarantine_size_mb=0:thread_local_quarantine_size_kb=0')
  endif
  test('python', py, args: ['-m', 'pytest', '-p', 'no:cacheprovider', '-p', 'no:terminal',
    meson.current_source_dir() / 'python'], env: py_env, timeout: 600, protocol: 'tap', depends: [balloon_ext])
endif
