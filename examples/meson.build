# examples/meson.build — the examples, built here against the libraries in
# the tree and run as tests; the test command also builds them from an
# install with pkg-config alone (tests/test_install.sh).
examples = {
  'balloon_trace': [files('balloon_trace.c'), balloon_dep],
  'balloon_fig3': [files('balloon_fig3.c'), balloon_dep],
  'balloon_stability': [files('balloon_stability.c'), balloon_dep],
  'balloon_motion': [files('balloon_motion.c'), balloon_dep],
  'bratu_sparse': [files('bratu_sparse.c'), cont_dep],
  'elastica': [files('elastica.c'), cont_dep],
}
example_exe = {}
foreach name, e : examples
  exe = executable('example_' + name, e[0], dependencies: [e[1], m_dep], include_directories: include_directories('.'))
  test('example-' + name, exe, timeout: 300, suite: 'examples')
  example_exe += {name: exe}
endforeach
# the trace object with NULL options is `balloon trace` with its defaults:
# the example's folds and stability changes are special.json's, to the bit
test('example-fig3-is-trace', find_program('bash'), args: [meson.project_source_root() / 'tests' / 'test_trace_object.sh',
  balloon_exe, example_exe['balloon_fig3']], timeout: 300, protocol: 'tap', suite: 'examples')
if add_languages('cpp', required: false, native: false)
  exe = executable('example_balloon_cpp', files('balloon_cpp.cpp'), dependencies: [balloon_dep])
  test('example-balloon-cpp', exe, timeout: 120, suite: 'examples')
endif
