# bench/meson.build — benchmarks: `meson test -C build --benchmark -v`.
# They print figures and never fail on timing.
bench_solve = executable('bench_solve', 'bench_solve.c', dependencies: [balloon_dep])
benchmark('solve', bench_solve, timeout: 600, verbose: true)
benchmark('trace', find_program('python3'), args: [files('bench_trace.py'), balloon_exe],
  timeout: 1200, verbose: true)
benchmark('work-precision', find_program('python3'), args: [files('work_precision.py'), balloon_exe],
  timeout: 3600, verbose: true)
benchmark('boundary', find_program('python3'), args: [files('bench_boundary.py'), balloon_exe],
  timeout: 600, verbose: true)
bench_sparse = executable('bench_sparse', 'bench_sparse.c', dependencies: [cont_dep, m_dep],
  include_directories: include_directories('../examples'))
benchmark('sparse', bench_sparse, timeout: 600, verbose: true)
bench_stability = executable('bench_stability', 'bench_stability.c', dependencies: [balloon_dep, m_dep])
benchmark('stability', bench_stability, timeout: 600, verbose: true)
bench_motion = executable('bench_motion', 'bench_motion.c', dependencies: [balloon_dep, m_dep])
benchmark('motion', bench_motion, timeout: 600, verbose: true)
bench_criticality = executable('bench_criticality', 'bench_criticality.c', dependencies: [balloon_dep, m_dep])
benchmark('criticality', bench_criticality, timeout: 600, verbose: true)
bench_find = executable('bench_find', 'bench_find.c', dependencies: [balloon_dep, m_dep])
benchmark('find', bench_find, timeout: 600, verbose: true)
# a solve from Python against the same in C (the Python module's cost)
if is_variable('balloon_ext')
  benchmark('python', py, args: [files('bench_python.py'), bench_find],
    env: {'PYTHONPATH': meson.project_build_root() / 'python'}, timeout: 1200, verbose: true,
    depends: [balloon_ext])
endif
