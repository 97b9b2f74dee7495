# examples/meson.build — the examples, built here against the libraries in
# the tree and run as tests; .ci/run also builds them from an install with
# pkg-config alone (scripts/examples-from-install).
examples = {
  'balloon_trace': [files('balloon_trace.c'), balloon_dep],
  'balloon_stability': [files('balloon_stability.c'), balloon_dep],
  'balloon_motion': [files('balloon_motion.c'), balloon_dep],
  'bratu_sparse': [files('bratu_sparse.c'), cont_dep],
  'elastica': [files('elastica.c'), cont_dep],
}
foreach name, e : examples
  exe = executable('example_' + name, e[0], dependencies: [e[1], m_dep], include_directories: include_directories('.'))
  test('example-' + name, exe, timeout: 120, suite: 'examples')
endforeach
if add_languages('cpp', required: false, native: false)
  exe = executable('example_balloon_cpp', files('balloon_cpp.cpp'), dependencies: [balloon_dep])
  test('example-balloon-cpp', exe, timeout: 120, suite: 'examples')
endif
