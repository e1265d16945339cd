#pragma once
// vkinterp: batch spline evaluation in Vulkan compute shaders, checked against a CPU reference.
//
// Threads (docs/EMBEDDING.md): each class states its rule. The free functions (parse_job,
// parse_stops, validate, compare, list_devices, read_npy, ...) keep no state between calls and
// may run on any threads at once; replan() and analyze_upscale() use the engine they are given
// by its rule. Value types (curve, batch, samples, image, the specs) follow the standard
// library's: any number of readers, or one writer.

#include "vkinterp/agreement.hpp"
#include "vkinterp/analysis.hpp"
#include "vkinterp/batch.hpp"
#include "vkinterp/colour.hpp"
#include "vkinterp/context.hpp"
#include "vkinterp/curve.hpp"
#include "vkinterp/devices.hpp"
#include "vkinterp/error.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/frames.hpp"
#include "vkinterp/gpu_evaluator.hpp"
#include "vkinterp/image.hpp"
#include "vkinterp/replan.hpp"
#include "vkinterp/samples.hpp"
#include "vkinterp/surface.hpp"
#include "vkinterp/values.hpp"
#include "vkinterp/version.hpp"
