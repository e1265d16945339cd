#!/bin/sh
# Installs the package from a build tree into a fresh prefix, then configures, builds and runs
# the example application against it, as a user of the installed package would:
#   cmake/check_example.sh BUILD_DIR SOURCE_DIR WORK_DIR CXX CXX_FLAGS LINKER_FLAGS [keep-modules]
# (the compiler and flags of the build tree, so that a sanitizer build links its runtime). With
# keep-modules (LeakSanitizer builds), the application links the package's installed
# keep_loaded_modules.cpp, as docs/RELIABILITY.md tells an application under LeakSanitizer to do.
set -eu
build=$1 source=$2 work=$3 cxx=$4 cxx_flags=$5 linker_flags=$6 keep_modules=${7:-}
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
if [ "$keep_modules" = keep-modules ]; then
  # shellcheck disable=SC2086
  "$cxx" $cxx_flags -c "$work/prefix/share/vkinterp/keep_loaded_modules.cpp" -o "$work/keep_loaded_modules.o"
  linker_flags="$linker_flags $work/keep_loaded_modules.o -Wl,--export-dynamic-symbol=dlclose"
fi
cmake -S "$source/examples/embedding" -B "$work/build" -G Ninja -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$work/prefix" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_CXX_FLAGS="$cxx_flags" \
  -DCMAKE_EXE_LINKER_FLAGS="$linker_flags" >/dev/null
cmake --build "$work/build" >/dev/null
"$work/build/embedding"
rm -rf "$work"
