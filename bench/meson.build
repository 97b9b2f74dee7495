# bench/meson.build — benchmarks: `meson test -C build --benchmark -v`.
# They print figures and never fail on timing.
bench_solve = executable('bench_solve', 'bench_solve.c', dependencies: [balloon_dep])
benchmark('solve', bench_solve, timeout: 600, verbose: true)
