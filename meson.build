# meson.build — the balloon toolkit: library, `balloon` program, tests, benchmarks.
project('balloon', 'c',
  version: '0.1.0',
  license: 'MIT',
  meson_version: '>= 1.0',
  default_options: ['c_std=c17', 'warning_level=2', 'buildtype=debugoptimized'])

cc = meson.get_compiler('c')
m_dep = cc.find_library('m')

# Debian's libsundials-dev ships no pkg-config files: find the libraries.
sundials_deps = []
foreach lib : ['sundials_cvodes', 'sundials_kinsol', 'sundials_nvecserial',
               'sundials_sunmatrixdense', 'sundials_sunlinsoldense',
               'sundials_sunnonlinsolfixedpoint', 'sundials_sunmatrixsparse',
               'sundials_sunlinsolklu', 'klu']
  sundials_deps += cc.find_library(lib, required: true)
endforeach
# sunlinsol_klu.h includes <klu.h>, which Debian puts under suitesparse/
klu_inc = include_directories('/usr/include/suitesparse')
if not cc.has_header('cvodes/cvodes.h') or not cc.has_header('kinsol/kinsol.h')
  error('SUNDIALS headers not found: apt-get install libsundials-dev')
endif
jansson_dep = dependency('jansson')
inih_dep = dependency('inih')   # the scene files (src/scene/)
lapack_dep = cc.find_library('lapack', required: true)   # the spectrum's eigenvalues (dgeev)

# libcont: the generic continuation layer (continuation/), its own library
# with its own headers (<cont/...>) and pkg-config file; it knows nothing of
# balloons.  libballoon (src/, <balloon/...>) is built on it.
cont_inc = [include_directories('continuation', 'continuation/cont'), klu_inc]
thread_dep = dependency('threads')
subdir('continuation/cont')   # cont/version.h, made from the project's version
cont_src = files('continuation/fastvec.c', 'continuation/newton.c', 'continuation/dense.c',
  'continuation/sparse.c', 'continuation/tracer.c', 'continuation/locate.c', 'continuation/refine.c',
  'continuation/pool.c', 'continuation/branch.c', 'continuation/foldcont.c')
# From an install under a prefix of the user's own (not /usr, where the
# loader looks anyway), the libraries and the programs built against them
# find libcont and libballoon without LD_LIBRARY_PATH: the installed
# libraries carry an rpath to the libdir, and the .pc files' Libs add one
# for the programs linked with them.
libdir_abs = get_option('prefix') / get_option('libdir')
# -Dwheel=true (pyproject.toml's, for meson-python): install the Python
# module alone; the libraries, headers and programs are built, not installed
install_c = not get_option('wheel')
install_rpath = get_option('prefix') == '/usr' ? '' : libdir_abs
pc_rpath = install_rpath == '' ? [] : ['-Wl,-rpath,' + install_rpath]

libcont = library('cont', cont_src,
  include_directories: cont_inc,
  dependencies: [m_dep, thread_dep] + sundials_deps,
  version: meson.project_version(),
  soversion: '0',
  install_rpath: install_rpath,
  install: install_c)
# what a program of the tree sees of each library: its public headers
# (<cont/...>, <balloon/...>), as from an install; the tests that check
# internals add src/ and continuation/ themselves (tests/meson.build)
cont_public_inc = [include_directories('continuation'), klu_inc]
cont_dep = declare_dependency(link_with: libcont, include_directories: cont_public_inc,
  dependencies: [m_dep] + sundials_deps)

# libballoon's rooms: each folder one capability, its private headers with it
balloon_rooms = ['src/common', 'src/physics', 'src/steady', 'src/curve', 'src/stability', 'src/motion', 'src/engine', 'src/record', 'src/config', 'src/scene']
inc = [include_directories(['include'] + balloon_rooms), cont_inc]
balloon_src = files(
  'src/common/status.c',
  'src/physics/material.c', 'src/physics/model.c', 'src/physics/rhs.c',
  'src/steady/shoot.c', 'src/steady/shoot_core.c', 'src/steady/shoot_dense.c', 'src/steady/shoot_quadrature.c',
  'src/steady/profile.c', 'src/steady/residual.c', 'src/steady/solve.c', 'src/steady/multishoot.c',
  'src/curve/curve.c', 'src/curve/curve_pool.c', 'src/curve/solve_all.c',
  'src/stability/stability.c', 'src/stability/stability_eigen.c', 'src/stability/stability_grid.c',
  'src/stability/stability_linear.c', 'src/stability/stability_shoot.c', 'src/stability/stability_check.c',
  'src/stability/curve_stability.c',
  'src/stability/mode_tracks.c',
  'src/motion/motion.c', 'src/motion/simulation.c', 'src/motion/hopf_form.c', 'src/motion/criticality.c',
  'src/engine/trace.c', 'src/engine/folds.c', 'src/engine/find.c', 'src/engine/boundary.c', 'src/engine/map.c',
  'src/record/record.c', 'src/config/settings.c',
  'src/scene/scene_file.c', 'src/scene/shape_file.c')

libballoon = library('balloon', balloon_src,
  # complex products inline (the finite case of C's rule, the same bits:
  # C's recovery of NaN + iNaN is a libgcc call per product, most of the
  # spectra's complex arithmetic), complex quotients still range-reduced
  c_args: ['-DBALLOON_LIB_VERSION="' + meson.project_version() + '"'] + cc.get_supported_arguments('-fcx-fortran-rules'),
  include_directories: inc,
  dependencies: [m_dep, cont_dep, lapack_dep, thread_dep, jansson_dep, inih_dep] + sundials_deps,
  version: meson.project_version(),
  soversion: '0',
  install_rpath: install_rpath,
  install: install_c)

balloon_dep = declare_dependency(link_with: libballoon, include_directories: include_directories('include'),
  dependencies: [m_dep, cont_dep] + sundials_deps)

if install_c
install_headers(
  'include/balloon/balloon.h', 'include/balloon/status.h', 'include/balloon/material.h',
  'include/balloon/model.h', 'include/balloon/shoot.h', 'include/balloon/solve.h',
  'include/balloon/profile.h', 'include/balloon/curve.h', 'include/balloon/stability.h', 'include/balloon/curve_stability.h',
  'include/balloon/motion.h', 'include/balloon/criticality.h', 'include/balloon/residual.h', 'include/balloon/trace.h', 'include/balloon/folds.h', 'include/balloon/boundary.h', 'include/balloon/map.h', 'include/balloon/find.h',
  'include/balloon/settings.h', 'include/balloon/simulation.h', subdir: 'balloon')
install_headers('continuation/cont/cont.h', 'continuation/cont/system.h', 'continuation/cont/newton.h',
  'continuation/cont/problem.h', 'continuation/cont/dense.h', 'continuation/cont/tracer.h',
  'continuation/cont/locate.h', 'continuation/cont/refine.h', 'continuation/cont/pool.h',
  'continuation/cont/branch.h', 'continuation/cont/foldcont.h',
  cont_version_h, subdir: 'cont')

endif

pkg = import('pkgconfig')
if install_c
pkg.generate(libcont, name: 'cont', description: 'Pseudo-arclength continuation with exact Jacobians (libcont)',
  libraries: pc_rpath, subdirs: ['.'])
pkg.generate(libballoon, name: 'balloon', description: 'Steady balloons of a rotating rubber string',
  libraries: pc_rpath, requires: ['cont'], subdirs: ['.'])
endif

# the programs (not in a wheel: meson-python builds the module alone)
if not get_option('wheel')
plplot_dep = dependency('plplot', required: get_option('plots'))
mpi_dep = dependency('mpi', language: 'c', required: get_option('mpi'))
cli_src = files('src/cli/main.c', 'src/cli/cmd_solve.c', 'src/cli/cmd_trace.c', 'src/cli/cmd_folds.c', 'src/cli/cmd_simulate.c', 'src/cli/start.c', 'src/cli/options.c', 'src/cli/common.c',
  'src/cli/report.c', 'src/cli/optable.c')
cli_src += files('src/cli/cmd_batch.c', 'src/cli/scene.c', 'src/cli/cmd_stability.c')
# the program's rooms beside its command line: files written whole in
# checked folders (src/files/, shared with balloon-plot), commands run as
# jobs (src/jobs/, under batch), the pictures asked of balloon-plot
cli_src += files('src/files/atomic.c', 'src/files/outdir.c', 'src/jobs/jobs.c', 'src/plot/pictures.c')
cli_inc = [inc, include_directories('src/cli', 'src/files', 'src/jobs', 'src/plot')]
cli_args = ['-DBALLOON_VERSION="' + meson.project_version() + '"',
  '-DBALLOON_SCENES_DIR="' + meson.project_source_root() / 'data' / 'scenes' + '"']
if mpi_dep.found()
  cli_args += ['-DBALLOON_HAVE_MPI=1']
endif
if plplot_dep.found()
  cli_args += ['-DBALLOON_HAVE_PLOT=1']
  # animated GIFs (`balloon plot --gif`, `simulate --animate`): giflib
  gif_dep = dependency('libgif', required: false)
  # the picture program (src/plot/) shares the command line's option and file helpers
  plot_src = files('src/plot/plot_main.c', 'src/plot/cmd_plot.c', 'src/cli/options.c', 'src/files/atomic.c',
    'src/files/outdir.c', 'src/cli/optable.c')
  plot_args = cli_args
  if gif_dep.found()
    plot_src += files('src/plot/gif.c')
    plot_args += ['-DBALLOON_HAVE_GIF=1']
    cli_args += ['-DBALLOON_HAVE_GIF=1']
  endif
  # `balloon plot` execs balloon-plot (src/cli/plot_main.c): only it loads PLplot
  executable('balloon-plot', plot_src,
    c_args: plot_args,
    include_directories: include_directories('src/cli', 'src/files'),
    dependencies: [balloon_dep, jansson_dep, plplot_dep, gif_dep],
    install: install_c)
endif
# The program links the library's objects and, where Debian ships them, the
# static SUNDIALS and KLU archives: a command starts without loading a
# dozen shared objects (measured: 5.3 → 3.8 ms for `balloon --version`,
# 1.8 ms of it before PLplot moved out).  Tests and other programs link
# the shared library.
exe_sundials = []
foreach lib : ['sundials_cvodes', 'sundials_kinsol', 'sundials_nvecserial',
               'sundials_sunmatrixdense', 'sundials_sunlinsoldense',
               'sundials_sunnonlinsolfixedpoint', 'sundials_sunmatrixsparse',
               'sundials_sunlinsolklu', 'klu', 'amd', 'colamd', 'btf', 'suitesparseconfig']
  exe_sundials += cc.find_library(lib, static: true, required: false)
endforeach
static_ok = true
foreach d : exe_sundials
  static_ok = static_ok and d.found()
endforeach
if not static_ok
  exe_sundials = sundials_deps
endif
balloon_exe = executable('balloon', cli_src,
  c_args: cli_args,
  objects: [libballoon.extract_all_objects(recursive: true), libcont.extract_all_objects(recursive: true)],
  include_directories: cli_inc,
  dependencies: [m_dep, jansson_dep, inih_dep, thread_dep, mpi_dep, lapack_dep] + exe_sundials,
  install: install_c)
endif

# the Python module (python/): libballoon's objects linked into it
subdir('python')
if not get_option('wheel')
  subdir('tests')
  subdir('bench')
  subdir('examples')
endif
