#!/usr/bin/env bash
# test_install.sh — the libraries as a user gets them: configure a build
# of its own without sanitizers, `meson install` it to a temporary prefix,
# then compile every program of examples/ (C and C++) against the install
# with pkg-config alone, and run them (each checks its own numbers).
# TAP on stdout.   tests/test_install.sh [WORKDIR]
set -uo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
work=${1:-$(mktemp -d)}
mkdir -p "$work"
prefix=$work/prefix
n=0
ok() { n=$((n + 1)); echo "ok $n - $1"; }
notok() { n=$((n + 1)); echo "not ok $n - $1"; sed 's/^/# /' "$work/log" | tail -20; }
rm -rf "$prefix"
if meson setup "$work/build" "$top" --prefix="$prefix" --libdir=lib -Dbuildtype=release -Dtests=disabled \
     -Dplots=disabled >"$work/log" 2>&1 && meson install -C "$work/build" >>"$work/log" 2>&1; then
  ok "meson install to a temporary prefix"
else
  notok "meson install to a temporary prefix"; echo "1..$n"; exit 1
fi
export PKG_CONFIG_PATH=$prefix/lib/pkgconfig
# no LD_LIBRARY_PATH: the installed .pc files and libraries carry the rpath
unset LD_LIBRARY_PATH
for pc in cont balloon; do
  if pkg-config --exists "$pc" && [[ $(pkg-config --modversion "$pc") == $(sed -n "s/^  version: '\\(.*\\)',/\\1/p" "$top/meson.build") ]]; then
    ok "pkg-config knows $pc $(pkg-config --modversion "$pc")"
  else
    notok "pkg-config knows $pc"
  fi
done
# every installed header compiles on its own, in C and in C++
for h in "$prefix"/include/cont/*.h "$prefix"/include/balloon/*.h; do
  rel=${h#"$prefix/include/"}
  lib=${rel%%/*}
  printf '#include <%s>\nint main(void) { return 0; }\n' "$rel" >"$work/h.c"
  cp "$work/h.c" "$work/h.cpp"
  if cc -std=c17 -Wall -Wextra -Werror "$work/h.c" $(pkg-config --cflags --libs "$lib") -o "$work/h" >"$work/log" 2>&1 \
     && c++ -std=c++17 -Wall -Wextra -Werror "$work/h.cpp" $(pkg-config --cflags --libs "$lib") -o "$work/h" >>"$work/log" 2>&1; then
    ok "<$rel> compiles alone, in C and C++, with pkg-config --cflags $lib"
  else
    notok "<$rel> compiles alone, in C and C++, with pkg-config --cflags $lib"
  fi
done
build_run() {   # name, compiler, source, package
  local name=$1 cc=$2 src=$3 pkg=$4
  if $cc -Wall -Wextra -Werror "$top/examples/$src" $(pkg-config --cflags --libs "$pkg") -lm -o "$work/$name" >"$work/log" 2>&1; then
    if "$work/$name" >"$work/log" 2>&1; then
      ok "examples/$src from the install: $(head -c 160 "$work/log" | tr '\n' ' ')"
    else
      notok "examples/$src from the install runs and checks its numbers"
    fi
  else
    notok "examples/$src compiles with pkg-config --cflags --libs $pkg alone"
  fi
}
build_run balloon_trace "cc -std=c17" balloon_trace.c balloon
build_run balloon_fig3 "cc -std=c17" balloon_fig3.c balloon
build_run balloon_stability "cc -std=c17" balloon_stability.c balloon
build_run balloon_motion "cc -std=c17" balloon_motion.c balloon
build_run bratu_sparse "cc -std=c17" bratu_sparse.c cont
build_run elastica "cc -std=c17" elastica.c cont
build_run balloon_cpp "c++ -std=c++17" balloon_cpp.cpp balloon
# the Python module as a wheel, by the route docs/python.md gives: a venv
# that sees Debian's numpy, pip with the installed meson-python, no index
# (a copy of the tree: meson-python writes its native file into the source)
py=/usr/bin/python3
if [[ -x $py ]] && $py -c 'import mesonpy, venv, ensurepip' 2>/dev/null; then
  rm -rf "$work/src" "$work/venv"
  mkdir -p "$work/src"
  if git -C "$top" rev-parse >/dev/null 2>&1; then
    git -C "$top" ls-files -z --cached --others --exclude-standard | (cd "$top" && tar --null -T - -cf -) | tar -C "$work/src" -xf -
  else
    tar -C "$top" --exclude='./build*' -cf - . | tar -C "$work/src" -xf -
  fi
  if $py -m venv --system-site-packages "$work/venv" >"$work/log" 2>&1 &&
     (cd "$work/src" && "$work/venv/bin/pip" install --no-build-isolation --no-index . >>"$work/log" 2>&1) &&
     (cd "$work" && "$work/venv/bin/python" -c 'import balloon, sys
s = balloon.solve(pe=15, delta0_guess=-0.676)
assert "site-packages" in balloon.__file__ and abs(s.l0 - 5.9665) < 0.03, (balloon.__file__, s.l0)
print("balloon", balloon.__version__, "from", balloon.__file__, ": l0 =", s.l0)' >>"$work/log" 2>&1); then
    ok "the Python module as a wheel into a venv (pip install --no-build-isolation .): $(tail -1 "$work/log")"
  else
    notok "the Python module as a wheel into a venv (pip install --no-build-isolation .)"
  fi
else
  echo "ok $((n += 1)) - the Python module as a wheel # SKIP no /usr/bin/python3 with meson-python and venv"
fi
echo "1..$n"
