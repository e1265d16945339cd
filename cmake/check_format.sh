#!/bin/sh
# Fails when clang-format would change a C++ or GLSL source (the style is .clang-format).
set -eu
cd "$(dirname "$0")/.."
if git rev-parse --is-inside-work-tree >/dev/null 2>&1; then
  files=$(git ls-files '*.cpp' '*.hpp' '*.h' '*.comp' '*.glsl')
else
  files=$(find src shaders tests bench examples -name '*.cpp' -o -name '*.hpp' -o -name '*.h' -o -name '*.comp' -o -name '*.glsl' 2>/dev/null)
fi
# shellcheck disable=SC2086
clang-format --dry-run --Werror $files
echo "format: $(echo "$files" | wc -w) files clean"
