#!/bin/sh
# Regenerates the pictures in docs/images with the tool itself (after the default build).
set -eu
cd "$(dirname "$0")/.."
v=build/default/vkinterp
$v -q plot --job examples/jobs/parameterization.json --out docs/images/parameterization.svg
$v -q replan --job examples/jobs/obstacle.json --curve 0 --at 1.3 --points "[[4.2, 2.6], [6, 0.5], [8, 0]]" \
  --out /tmp/vkinterp-replanned.json --plot docs/images/obstacle.svg
$v -q plot-basis --type cardinal --out docs/images/basis-cardinal.svg
$v -q plot-basis --type hermite --out docs/images/basis-hermite.svg
$v -q plot-basis --type bspline --out docs/images/basis-bspline.svg
$v -q demo --segments 20000 --out docs/images/demo.svg
$v -q compare --stops "0:#1a2a6c,0.3:#b21f1f,0.35:#fdbb2d,0.7:#22c1c3,1:#fdfdfd" --out docs/images/compare.png
$v -q compare --in examples/images/small.png --scale 16 --out docs/images/compare-upscale.png
$v -q plot --job examples/jobs/surfaces.json --out docs/images/surfaces.png
$v -q sweep --job examples/jobs/tubes.json --profile circle:0.22:48 --caps --out docs/images/tubes.png
