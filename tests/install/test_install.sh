#!/usr/bin/env bash
# The installed granfem, away from its checkout (ctest -L install).
#   test_install.sh prefix  SRC BUILD VERSION
#     installs into a temporary prefix, moves the prefix, checks that no file
#     names the source or build tree, then, with both trees hidden (a private
#     mount namespace with empty folders mounted over them when we may, an
#     empty environment and another working folder in any case): runs
#     default.json for 200 steps, `granfem init` and the starter's nightly.
#   test_install.sh package SRC BUILD VERSION
#     builds the Debian package (CPack), checks that its Depends is exactly
#     what dpkg-shlibdeps derives from its binaries plus the font, with no
#     -dev package, installs it with apt, runs /usr/bin/granfem, removes it.
#     Needs root and a machine without granfem installed; skipped (77) else.
set -euo pipefail
mode=$1 src=$(realpath "$2") build=$(realpath "$3") version=$4

tmp=$(mktemp -d /tmp/granfem_install.XXXXXX)
cleanup() { rm -rf "$tmp"; }
trap cleanup EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }
# The value of "granfem_version" in a JSON file.
json_version() { sed -n 's/^ *"granfem_version": "\([^"]*\)".*/\1/p' "$1"; }
expect_version() {  # what (the text that should read "granfem VERSION")
  [ "$1" = "granfem $version" ] || fail "version: '$1', expected 'granfem $version'"
}

# Runs "$@" with the checkout out of reach: in a mount namespace of its own
# with empty folders over the source and build trees where unshare allows it,
# always with an empty environment and the working folder in $tmp.
hidden() {
  local cmd="cd '$tmp/work' && exec env -i PATH=/usr/bin:/bin HOME='$tmp/work' $*"
  if unshare -m true 2>/dev/null; then
    # The build tree first: it may lie inside the source tree.
    unshare -m sh -c "mount -t tmpfs tmpfs '$build' && mount -t tmpfs tmpfs '$src' && $cmd"
  else
    sh -c "$cmd"
  fi
}

case "$mode" in
prefix)
  cmake --install "$build" --prefix "$tmp/staged" >/dev/null
  mv "$tmp/staged" "$tmp/prefix"  # a prefix that is not the one it was installed for
  p=$tmp/prefix
  for f in bin/granfem bin/granfem-bench share/man/man1/granfem.1 share/granfem/configs/default.json \
           share/granfem/configs/_paper_base.json share/granfem/configs/paper/fig6_round.json \
           share/granfem/configs/schema.json share/granfem/configs/README.md; do
    [ -f "$p/$f" ] || fail "$f not installed"
  done
  # No installed file names the source or the build tree.
  if grep -r -l -a -F -e "$src" -e "$build" "$p"; then fail "the files above name $src or $build"; fi
  echo "no installed file names $src or $build"
  mkdir "$tmp/work"
  if unshare -m true 2>/dev/null; then
    hidden "test ! -e '$src/CMakeLists.txt' && test ! -e '$build/CMakeCache.txt'" || fail "checkout still visible"
    echo "checkout hidden (mount namespace)"
  fi

  expect_version "$(hidden "$p/bin/granfem" --version)"
  hidden "$p/bin/granfem" run "$p/share/granfem/configs/default.json" --out "$tmp/out" --steps 200 --quiet \
    || fail "granfem run default.json from the moved prefix"
  grep -q '"status": "ok"' "$tmp/out/report.json" || fail "report.json status: $(cat "$tmp/out/report.json")"
  [ "$(json_version "$tmp/out/report.json")" = "$version" ] || fail "report.json granfem_version"
  [ -s "$tmp/out/movie.mp4" ] || fail "no movie"
  ls "$tmp/out/fringes/"*.png >/dev/null || fail "no fringe image"
  echo "default.json, 200 steps: ok, version $version"

  mkdir "$tmp/work/not_empty" && touch "$tmp/work/not_empty/keep"
  set +e
  msg=$(hidden "$p/bin/granfem" init not_empty 2>&1)
  rc=$?
  set -e
  [ "$rc" = 2 ] || fail "init of a non-empty folder: exit $rc, expected 2"
  [[ "$msg" == *"not an empty folder"* ]] || fail "init of a non-empty folder: '$msg'"
  [ "$(ls "$tmp/work/not_empty")" = keep ] || fail "init wrote into a non-empty folder"

  hidden "$p/bin/granfem" init starter || fail "granfem init"
  grep -q '"extends": "granfem:paper/' "$tmp/work/starter/configs/shear_cell.json" || fail "starter extends"
  [ -s "$tmp/work/starter/README.md" ] || fail "starter README"
  hidden "$p/bin/granfem" validate starter/configs/shear_cell.json || fail "starter does not validate"
  hidden "$p/bin/granfem" nightly starter/configs --out starter/out --steps 20 --quiet \
    || fail "starter nightly"
  [ "$(json_version "$tmp/work/starter/out/nightly.json")" = "$version" ] || fail "nightly.json granfem_version"
  grep -q '"status": "ok"' "$tmp/work/starter/out/shear_cell/report.json" || fail "starter report.json"
  echo "granfem init: starter validates, nightly --steps 20: ok"
  ;;

package)
  [ "$(id -u)" = 0 ] || skip "apt needs root"
  for t in cpack dpkg-deb dpkg-shlibdeps apt-get; do command -v $t >/dev/null || skip "no $t"; done
  if dpkg-query -W -f='${Status}' granfem 2>/dev/null | grep -q 'ok installed'; then
    skip "granfem is installed on this machine already"
  fi
  cpack -G DEB --config "$build/CPackConfig.cmake" -B "$tmp/pkg" >"$tmp/cpack.log" 2>&1 \
    || { cat "$tmp/cpack.log"; fail "cpack"; }
  deb=$(ls "$tmp"/pkg/granfem_*.deb)
  [ "$(dpkg-deb -f "$deb" Package)" = granfem ] || fail "package name"
  [ "$(dpkg-deb -f "$deb" Version)" = "$version" ] || fail "package version $(dpkg-deb -f "$deb" Version)"
  depends=$(dpkg-deb -f "$deb" Depends)
  echo "Depends: $depends"

  # What the binaries need, derived again from the package's own files.
  dpkg-deb -x "$deb" "$tmp/root"
  mkdir -p "$tmp/shlibs/debian" && printf 'Source: granfem\n\nPackage: granfem\nArchitecture: any\n' >"$tmp/shlibs/debian/control"
  derived=$(cd "$tmp/shlibs" && dpkg-shlibdeps -O "$tmp/root/usr/bin/granfem" "$tmp/root/usr/bin/granfem-bench" 2>/dev/null \
            | sed -n 's/^shlibs:Depends=//p')
  [ -n "$derived" ] || fail "dpkg-shlibdeps derived nothing"
  list() { tr ',' '\n' | sed 's/^ *//; s/ *$//' | sort -u; }
  if ! diff <(echo "$depends" | list) <(echo "$derived, fonts-dejavu-core" | list); then
    fail "Depends (<) is not what the binaries need (>)"
  fi
  if echo "$depends" | list | grep -E '^[^ ]+-dev( |$)'; then fail "a -dev package in Depends"; fi
  for lib in libvtk libosmesa libavcodec libavformat libgmsh fonts-dejavu-core; do
    echo "$depends" | grep -q "$lib" || fail "Depends names no $lib"
  done
  echo "Depends is dpkg-shlibdeps' derivation plus fonts-dejavu-core, no -dev package"

  remove() { apt-get remove -y -o DPkg::Lock::Timeout=120 granfem >/dev/null 2>&1 || true; cleanup; }
  trap remove EXIT
  apt-get install -y -o DPkg::Lock::Timeout=120 "$deb" >"$tmp/apt.log" 2>&1 \
    || { cat "$tmp/apt.log"; fail "apt-get install"; }
  expect_version "$(cd / && env -i PATH=/usr/bin:/bin granfem --version)"
  [ "$(command -v granfem)" = /usr/bin/granfem ] || fail "granfem is not /usr/bin/granfem"
  (cd / && env -i PATH=/usr/bin:/bin granfem validate /usr/share/granfem/configs/paper/fig6_round.json) \
    || fail "the installed paper config"
  (cd "$tmp" && env -i PATH=/usr/bin:/bin granfem run /usr/share/granfem/configs/default.json --out "$tmp/usr_out" \
     --steps 20 --quiet) || fail "/usr/bin/granfem run"
  [ "$(json_version "$tmp/usr_out/report.json")" = "$version" ] || fail "report.json of /usr/bin/granfem: version"
  [ -f /usr/share/man/man1/granfem.1 ] || fail "no man page"
  echo "apt-get install $(basename "$deb"): /usr/bin/granfem --version: granfem $version"
  ;;
*)
  fail "mode '$mode': prefix or package"
  ;;
esac
