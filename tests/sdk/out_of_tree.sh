#!/usr/bin/env bash
# The SDK as a third party sees it: installs the build tree to a fresh prefix, builds
# examples/out_of_tree_plugin against it with find_package(Saccade) in a fresh build directory,
# checks that the plugin exports only `saccade_entry`, and runs `saccade validate` and
# `saccade inspect` (the installed ones) on the result.
set -euo pipefail

usage() { echo "usage: $0 --build-dir DIR --source DIR --work DIR [--cmake EXE] [--generator G]" \
  "[--build-type T] [--cxx EXE] [--launcher EXE] [--cxx-flags F] [--link-flags F]" >&2; exit 2; }

build_dir= source_dir= work= cmake_exe=cmake generator=Ninja build_type=Release cxx= launcher=
cxx_flags= link_flags=
while [ $# -gt 0 ]; do
  case "$1" in
    --build-dir) build_dir=$2 ;;
    --source) source_dir=$2 ;;
    --work) work=$2 ;;
    --cmake) cmake_exe=$2 ;;
    --generator) generator=$2 ;;
    --build-type) build_type=$2 ;;
    --cxx) cxx=$2 ;;
    --launcher) launcher=$2 ;;
    --cxx-flags) cxx_flags=$2 ;;
    --link-flags) link_flags=$2 ;;
    *) echo "$0: unknown argument '$1'" >&2; usage ;;
  esac
  shift 2 || usage
done
[ -n "$build_dir" ] && [ -n "$source_dir" ] && [ -n "$work" ] || usage

step() { echo "== sdk.out_of_tree: $*"; }
fail() { echo "sdk.out_of_tree: FAILED: $*" >&2; exit 1; }

# A fresh prefix and build directory every run: nothing may leak in from an earlier attempt.
rm -rf "$work"
prefix="$work/prefix"
oot_build="$work/build"
mkdir -p "$work"

step "install $build_dir to $prefix"
"$cmake_exe" --install "$build_dir" --prefix "$prefix" >"$work/install.log" ||
  { cat "$work/install.log" >&2; fail "cmake --install $build_dir failed"; }
[ -f "$prefix/include/saccade/saccade.h" ] || fail "saccade.h not installed under $prefix/include"
config=$(find "$prefix" -name SaccadeConfig.cmake -print -quit)
[ -n "$config" ] || fail "SaccadeConfig.cmake not installed under $prefix"

step "configure $source_dir against $prefix"
configure_args=(-S "$source_dir" -B "$oot_build" -G "$generator"
  "-DCMAKE_PREFIX_PATH=$prefix"
  # Only the fresh prefix may satisfy find_package: no user or system package registry.
  -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF -DCMAKE_FIND_USE_SYSTEM_PACKAGE_REGISTRY=OFF
  "-DCMAKE_BUILD_TYPE=$build_type"
  "-DCMAKE_CXX_FLAGS=$cxx_flags" "-DCMAKE_MODULE_LINKER_FLAGS=$link_flags"
  "-DCMAKE_SHARED_LINKER_FLAGS=$link_flags")
[ -n "$cxx" ] && configure_args+=("-DCMAKE_CXX_COMPILER=$cxx")
[ -n "$launcher" ] && configure_args+=("-DCMAKE_CXX_COMPILER_LAUNCHER=$launcher")
"$cmake_exe" "${configure_args[@]}" >"$work/configure.log" 2>&1 ||
  { cat "$work/configure.log" >&2; fail "configuring $source_dir failed"; }
found_dir=$(sed -n 's/^Saccade_DIR:PATH=//p' "$oot_build/CMakeCache.txt")
case "$found_dir" in
  "$prefix"/*) ;;
  *) fail "find_package(Saccade) found '$found_dir', not the installed SDK under $prefix" ;;
esac

step "build"
"$cmake_exe" --build "$oot_build" >"$work/build.log" 2>&1 ||
  { cat "$work/build.log" >&2; fail "building $source_dir against the installed SDK failed"; }

mapfile -t plugins < <(find "$oot_build" -name 'lib*.so' -type f)
[ ${#plugins[@]} -eq 1 ] || fail "expected one plugin library in $oot_build, found ${#plugins[@]}"
plugin=${plugins[0]}
echo "plugin: $plugin"

step "exported symbols"
exported=$(nm -D --defined-only "$plugin" | awk '{print $NF}' | sort -u | tr '\n' ' ')
echo "exported: $exported"
[ "$exported" = "saccade_entry " ] ||
  fail "$plugin must export only saccade_entry, but exports: $exported"

saccade="$prefix/bin/saccade"
[ -x "$saccade" ] || fail "the saccade executable was not installed at $saccade"

step "saccade validate"
"$saccade" validate "$plugin" || fail "saccade validate $plugin reported problems"

step "saccade inspect"
"$saccade" inspect "$plugin" || fail "saccade inspect $plugin failed"

echo "sdk.out_of_tree: passed"
