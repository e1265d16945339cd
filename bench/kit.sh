#!/bin/sh
# Packs the built command-line tool, benchmark program and GPU test program, with the shared
# libraries and the validation layer they load, into one folder that runs on another x86-64
# Linux machine with a Vulkan driver and no build tools (docs/PERFORMANCE.md, "On another
# machine"). Build the default preset first.
#
#   sh bench/kit.sh [folder [build-folder]]  # default build/kit from build/default
#   folder/run.sh [results-folder]           # there: devices, GPU tests under validation, benchmarks
set -eu

root=$(cd "$(dirname "$0")/.." && pwd)
kit=${1:-"$root/build/kit"}
build=${2:-"$root/build/default"}
binaries="$build/vkinterp $build/bench/vkinterp_bench $build/tests/vkinterp_gpu_tests"
for b in $binaries; do
  [ -x "$b" ] || { echo "kit: $b is missing: build the default preset first" >&2; exit 1; }
done
layer_json=/usr/share/vulkan/explicit_layer.d/VkLayer_khronos_validation.json
[ -f "$layer_json" ] || { echo "kit: $layer_json is missing (Debian package vulkan-validationlayers)" >&2; exit 1; }

rm -rf "$kit"
mkdir -p "$kit/bin" "$kit/lib" "$kit/layers"
for b in $binaries; do
  strip -o "$kit/bin/$(basename "$b")" "$b"
done
# Every library the binaries load except the C and C++ runtimes, which the target's own (newer)
# ones replace: the Vulkan loader, Google Benchmark, fmt.
for b in $binaries; do ldd "$b"; done | awk '$3 ~ /^\// { print $3 }' | sort -u | while read -r lib; do
  case $(basename "$lib") in
    libc.so.* | libm.so.* | libstdc++.so.* | libgcc_s.so.* | ld-linux*.so.* | libpthread.so.* | libdl.so.*) ;;
    *) cp -L "$lib" "$kit/lib/" ;;
  esac
done
# The validation layer, its manifest pointing next to itself.
layer_lib=$(sed -n 's/.*"library_path": *"\([^"]*\)".*/\1/p' "$layer_json")
case $layer_lib in
  /*) ;;
  *) layer_lib=$(cd "$(dirname "$layer_json")" && cd "$(dirname "$layer_lib")" && pwd)/$(basename "$layer_lib") ;;
esac
[ -f "$layer_lib" ] || layer_lib=$(ldconfig -p | awk '/libVkLayer_khronos_validation.so/ { print $NF; exit }')
cp -L "$layer_lib" "$kit/layers/libVkLayer_khronos_validation.so"
sed 's|"library_path": *"[^"]*"|"library_path": "./libVkLayer_khronos_validation.so"|' "$layer_json" \
  >"$kit/layers/VkLayer_khronos_validation.json"

cat >"$kit/run.sh" <<'EOF'
#!/bin/sh
# Runs vkinterp on this machine's default Vulkan device (VKINTERP_DEVICE chooses another):
# the device list, the demo, the GPU tests under the validation layer, and the benchmarks
# (BENCH_FILTER, a Google Benchmark filter, narrows them). Writes its logs, the tests' XML and
# the benchmarks' JSON into the folder given (default: results beside this script).
# A driver installed outside the loader's usual folders: set VK_DRIVER_FILES to its manifest.
set -u
here=$(cd "$(dirname "$0")" && pwd)
out=${1:-"$here/results"}
mkdir -p "$out"
export LD_LIBRARY_PATH="$here/lib${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
export VK_LAYER_PATH="$here/layers"
status=0
"$here/bin/vkinterp" devices >"$out/devices.txt" 2>&1 || status=1
cat "$out/devices.txt"
(cd "$out" && "$here/bin/vkinterp" demo >"$out/demo.txt" 2>&1) || status=1
tail -n 5 "$out/demo.txt"
"$here/bin/vkinterp_gpu_tests" --gtest_output="xml:$out/gpu_tests.xml" >"$out/gpu_tests.txt" 2>&1 || status=1
grep -E '^\[  (PASSED|FAILED) |^\[==========\]' "$out/gpu_tests.txt"
"$here/bin/vkinterp_bench" --benchmark_filter="${BENCH_FILTER:-^(memcpy|catmull_rom_3d|centripetal_3d|natural_3d|gradient_4k|upscale_4x|sweep_catmull_rom_3d|submit_1000)/}" \
  --benchmark_out="$out/bench.json" --benchmark_out_format=json >"$out/bench.txt" 2>&1 || status=1
cat "$out/bench.txt"
exit $status
EOF
chmod +x "$kit/run.sh"
du -sh "$kit"
