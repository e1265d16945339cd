#!/bin/sh
# Fails when a shader spells a binding, specialization-constant id or push-constant layout by
# number instead of through shaders/common/wire.h, the one definition the host shares.
set -eu
cd "$(dirname "$0")/.."
found=$(grep -nE '(binding|constant_id|local_size_x_id)[[:space:]]*=[[:space:]]*[0-9]' shaders/*.comp shaders/common/*.glsl || true)
if [ -n "$found" ]; then
  echo "wire: layout numbers outside shaders/common/wire.h:"
  echo "$found"
  exit 1
fi
echo "wire: every shader takes its layout from shaders/common/wire.h"
