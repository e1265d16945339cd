// The wire layout between the host and the kernels, in one place: binding numbers,
// specialization-constant ids, the bits of a table entry, of a kernel's variant and of a curve's
// flags, the push constants, and the numbers of the enums the kernels switch on. The shaders
// include it as GLSL; the library as C++ through src/core/wire.hpp, which adds the checks C++
// can make (the enums' values, the push constants' sizes). A value changed here changes both
// sides; nothing else may spell these numbers.
#ifndef VKINTERP_WIRE_H
#define VKINTERP_WIRE_H

#ifdef __cplusplus
#define VKI_UINT std::uint32_t
#define VKI_VEC2 std::array<float, 2>
#else
#define VKI_UINT uint
#define VKI_VEC2 vec2
#endif

// ---- the curve kernels (common/chunk.glsl, natural.comp; src/core/chunking.hpp) ----

// Bindings of set 0: the packed chunk, read as uniform texel buffers...
#define VKI_BINDING_TABLE 0       // uvec4 per entry: (point, row, lc | entry bits, tension bits)
#define VKI_BINDING_CURVES 1      // 2 uvec4 per curve
#define VKI_BINDING_POINTS 2      // vec4 per point
#define VKI_BINDING_POINT_DATA 3  // tangents, or (t, c, b, 0) per point
#define VKI_BINDING_PARAMS 4      // matrix rows, given end tangents
#define VKI_BINDING_AT 5          // explicit samples: (segment, bits of u), or (0, bits of x)
#define VKI_BINDING_ABSCISSAE 6   // one float per point, indexed like the points: its x
// ...and the results, one vec4 a row: position, d/du, d2/du2 (d/dx, d2/dx2 for curves with
// abscissae; natural.comp: the solved tangents and its scratch in the first two).
#define VKI_BINDING_POSITION 7
#define VKI_BINDING_FIRST 8
#define VKI_BINDING_SECOND 9
#define VKI_CURVE_BINDINGS 10

// Specialization constants of every curve kernel.
#define VKI_CONSTANT_LOCAL_SIZE 0  // invocations a work group
#define VKI_CONSTANT_S 1           // samples per segment
#define VKI_CONSTANT_B 2           // samples per invocation (a block of one segment)
#define VKI_CONSTANT_DERIVATIVES 3
#define VKI_CONSTANT_MODE 4     // VKI_MODE_*
#define VKI_CONSTANT_VARIANT 5  // VKI_VARIANT_* bits
// The bits of u = k / S for k < min(S, VKI_U_BITS_COUNT), divided on the host, correctly
// rounded: ids VKI_CONSTANT_U_BITS + k.
#define VKI_CONSTANT_U_BITS 6
#define VKI_U_BITS_COUNT 16
// 0: a vec4 row per sample; 1-4: packed rows of that many floats (storage-buffer build only).
#define VKI_CONSTANT_ROW_COMPONENTS 22
#define VKI_CURVE_CONSTANTS 23

#define VKI_MODE_PER_SEGMENT 0u  // S samples per segment
#define VKI_MODE_EXPLICIT 1u     // explicit (segment, u) per sample

// A kernel's variant: bits 0-1 its own (cardinal.comp: the knot exponent), bit 2 where an entry
// of the dispatch takes a given end tangent, bit 3 for a dispatch of group records.
#define VKI_VARIANT_KERNEL_MASK 3u
#define VKI_VARIANT_UNIFORM 0u      // cardinal: knot exponent 0
#define VKI_VARIANT_KNOTS 1u        // cardinal: any other exponent
#define VKI_VARIANT_CENTRIPETAL 2u  // cardinal: 0.5
#define VKI_VARIANT_CHORDAL 3u      // cardinal: 1
#define VKI_VARIANT_LINEAR 1u       // hermite_x: straight segments
#define VKI_VARIANT_SEARCH 2u       // hermite_x: explicit samples at x, the interval searched
#define VKI_VARIANT_END_TANGENTS 4u
#define VKI_VARIANT_GROUPED 8u
// natural.comp: one invocation a curve (0), or a long curve's blocks (src/core/natural_blocks.hpp):
// each block's first and last unknown in terms of its separators, or its rows given them.
#define VKI_VARIANT_NATURAL_REDUCE 1u
#define VKI_VARIANT_NATURAL_BLOCKS 2u

// The third word of a table entry: the curve's index in the chunk (lc) and these bits.
#define VKI_ENTRY_START_TANGENT (1u << 28)  // the curve's given start tangent replaces m0 here
#define VKI_ENTRY_END_TANGENT (1u << 29)    // the curve's given end tangent replaces m1 here
#define VKI_ENTRY_FIRST (1u << 30)          // the curve's first segment
#define VKI_ENTRY_LAST (1u << 31)           // the curve's last segment
#define VKI_ENTRY_CURVE_MASK (VKI_ENTRY_START_TANGENT - 1u)

// The flags of a curve record (the last word of its second texel).
#define VKI_CURVE_FLAG_START_TANGENT 1u
#define VKI_CURVE_FLAG_END_TANGENT 2u
#define VKI_CURVE_FLAG_CLOSED 4u           // natural.comp: solve the cyclic system
#define VKI_CURVE_FLAG_BOUNDED 8u          // hermite_x.comp: positions kept within their segment's points
#define VKI_CURVE_FLAG_ABSCISSAE 16u       // natural.comp: a curve on x, its x at the record's .z
#define VKI_CURVE_FLAG_NOT_A_KNOT 32u      // natural.comp: a curve on x whose first end is not-a-knot
#define VKI_CURVE_FLAG_NOT_A_KNOT_END 64u  // natural.comp: ... whose last end is not-a-knot
#define VKI_CURVE_FLAG_END_VALUES 128u     // natural.comp: the two params texels hold each end's value

// hermite_x.comp: what a query outside [x[0], x[n-1]] takes (the second word of the curve
// record's second texel; vkinterp::extrapolation). Periodic queries are wrapped on the host.
#define VKI_EXTRAPOLATE_CLAMP 0u   // the nearest end's value; derivatives 0
#define VKI_EXTRAPOLATE_LINEAR 1u  // the end's value and slope continued
#define VKI_EXTRAPOLATE_CUBIC 2u   // the end interval's polynomial continued

// Push constants: this dispatch's section of the table, and the row of each output binding that
// holds the chunk's first sample (non-zero only where a storage buffer's descriptor offset was
// rounded down to the device's alignment; for packed rows, the float instead of the row).
#define VKI_CHUNK_CONSTANTS \
  VKI_UINT table_begin;     \
  VKI_UINT table_count;     \
  VKI_UINT row_base[3];

// ---- the image kernels (gradient.comp, upscale.comp; src/gpu/gpu_image_engine.cpp) ----

#define VKI_BINDING_STOPS 0    // uniform texel buffer: the stop table
#define VKI_BINDING_SOURCE 1   // uniform texel buffer: the input rows an upscale reads
#define VKI_BINDING_OUT8 2     // storage texel buffer r32ui: 8-bit pixels
#define VKI_BINDING_OUT16 3    // storage texel buffer rg32ui: 16-bit pixels
#define VKI_BINDING_RAW 4      // storage texel buffer rgba32f: the colours before quantizing
#define VKI_BINDING_COUNTER 5  // storage buffer: the clipped channel values
#define VKI_BINDING_BETWEEN 6  // storage texel buffer rgba32f: an upscale's first pass
#define VKI_BINDING_SOURCE8 7  // uniform texel buffer r32ui: a recorded upscale's 8-bit sRGB input pixels
#define VKI_IMAGE_BINDINGS 8

// Specialization constants (0 is VKI_CONSTANT_LOCAL_SIZE).
#define VKI_CONSTANT_METHOD 1   // VKI_METHOD_* (gradients), VKI_UPSCALE_* (upscales)
#define VKI_CONSTANT_SPACE 2    // VKI_SPACE_*
#define VKI_CONSTANT_SHAPE 3    // gradients: VKI_SHAPE_*
#define VKI_CONSTANT_PASS 3     // upscales: 0 along the rows, 1 down the columns
#define VKI_CONSTANT_SPREAD 4   // gradients: VKI_SPREAD_*
#define VKI_CONSTANT_BITS16 5   // 1: 16-bit pixels
#define VKI_CONSTANT_RAW 6      // 1: also the raw colours
#define VKI_CONSTANT_GAMUT 7    // VKI_GAMUT_*
#define VKI_CONSTANT_SOURCE8 8  // upscales: 1, the input as 8-bit sRGB pixels, decoded by the stops table
#define VKI_IMAGE_CONSTANTS 9

// vkinterp::colour_space, gamut_mapping, colour_method, gradient_shape, gradient_spread,
// upscale_method.
#define VKI_SPACE_SRGB 0u
#define VKI_SPACE_LINEAR 1u
#define VKI_SPACE_OKLAB 2u
#define VKI_SPACE_OKLCH 3u
#define VKI_SPACE_LAB 4u
#define VKI_SPACE_LCH 5u
#define VKI_SPACE_HSL 6u
#define VKI_SPACE_HWB 7u
#define VKI_SPACE_DISPLAY_P3 8u
#define VKI_SPACE_A98_RGB 9u
#define VKI_SPACE_PROPHOTO_RGB 10u
#define VKI_SPACE_REC2020 11u
#define VKI_SPACE_XYZ_D65 12u
#define VKI_SPACE_XYZ_D50 13u
#define VKI_STOP_TEXELS 5u  // a gradient's stop table: texels a stop (src/colour/stop_table.hpp)
#define VKI_GAMUT_CLIP 0u
#define VKI_GAMUT_CSS 1u
#define VKI_METHOD_LINEAR 0u
#define VKI_METHOD_CUBIC 1u
#define VKI_METHOD_TRIGONOMETRIC 2u
#define VKI_METHOD_SMOOTHSTEP 3u
#define VKI_METHOD_COSINE 4u
#define VKI_METHOD_ARTIFACT_FREE 5u
#define VKI_METHOD_MONOTONE 6u
#define VKI_METHOD_ARTIFACT_FREE_DIRECTION 7u
#define VKI_SHAPE_LINEAR 0u
#define VKI_SHAPE_RADIAL 1u
#define VKI_SPREAD_PAD 0u
#define VKI_SPREAD_REPEAT 1u
#define VKI_SPREAD_REFLECT 2u
#define VKI_UPSCALE_NEAREST 0u
#define VKI_UPSCALE_LINEAR 1u
#define VKI_UPSCALE_CUBIC 2u
#define VKI_UPSCALE_ARTIFACT_FREE 3u

// Push constants of a gradient dispatch: rows [first_row, first_row + rows) of the picture, the
// stop table's size, and the shape's origin and axis (pad0 keeps origin at its 8-byte alignment).
#define VKI_GRADIENT_CONSTANTS \
  VKI_UINT width;              \
  VKI_UINT first_row;          \
  VKI_UINT rows;               \
  VKI_UINT stop_count;         \
  VKI_UINT coefficients;       \
  VKI_UINT pad0;               \
  VKI_VEC2 origin;             \
  VKI_VEC2 axis;

// Push constants of an upscale pass. first_row: the first output row (pass 1); rows: band rows
// (pass 0) or output rows (pass 1); band_first: the first input row of the band; source_offset:
// (8-bit input) the texels of the source view before the band's first pixel; ratio: input pixels
// per output pixel.
#define VKI_UPSCALE_CONSTANTS \
  VKI_UINT in_width;          \
  VKI_UINT in_height;         \
  VKI_UINT out_width;         \
  VKI_UINT first_row;         \
  VKI_UINT rows;              \
  VKI_UINT band_first;        \
  VKI_UINT source_offset;     \
  VKI_UINT pad0;              \
  VKI_VEC2 ratio;

// ---- the surface kernel (surface.comp; src/gpu/gpu_surface_engine.cpp) ----
// Set 0: uniform texel buffers of the chunk's pieces (3 uvec4 each), the patches' geometry (16
// vec4 a patch, src/surface/surface_job.hpp), the sample parameters (floats) and the at_uv pairs
// (uvec4 each), then storage texel buffers of one vec4 a sample for each result.
#define VKI_SURFACE_BINDING_PIECES 0
#define VKI_SURFACE_BINDING_GEOMETRY 1
#define VKI_SURFACE_BINDING_PARAMETERS 2
#define VKI_SURFACE_BINDING_PAIRS 3
#define VKI_SURFACE_BINDING_POSITION 4
#define VKI_SURFACE_BINDING_SU 5
#define VKI_SURFACE_BINDING_SV 6
#define VKI_SURFACE_BINDING_SUU 7
#define VKI_SURFACE_BINDING_SUV 8
#define VKI_SURFACE_BINDING_SVV 9
#define VKI_SURFACE_BINDING_NORMAL 10
#define VKI_SURFACE_BINDINGS 11
// Specialization constants (0 is VKI_CONSTANT_LOCAL_SIZE).
#define VKI_SURFACE_CONSTANT_DERIVATIVES 1
#define VKI_SURFACE_CONSTANT_NORMALS 2
#define VKI_SURFACE_CONSTANTS 3
// A piece: a band of one surface's sample rows, or a range of its at_uv pairs, in three uvec4:
//   (first sample in the chunk, samples a row (0: pairs), patches along u, patches along v)
//   (first row or pair of the piece, samples a patch along u, along v, first patch row uploaded)
//   (first patch vector in the chunk, first parameter or pair, first invocation in the chunk, 0)
// A piece's invocations: one a patch along each grid row (its samples along the row), or one a pair.
#define VKI_PIECE_TEXELS 3u
// Push constants of a surface dispatch: the chunk's pieces and invocations, and the invocations
// of one row of work groups (a dispatch is two-dimensional past the device's group count).
#define VKI_SURFACE_CONSTANTS_BLOCK \
  VKI_UINT piece_count;             \
  VKI_UINT invocation_count;        \
  VKI_UINT row_width;               \
  VKI_UINT row_base[7];

// ---- series on one abscissa (series.comp; src/gpu/series_runner.cpp, src/core/series.hpp) ----
// Set 0: uniform texel buffers of the chunk's values (one float each), the factored rows (vec4
// each), the series' end values (two floats each), the slopes (one float each), the queries'
// intervals (one uint each) and weights (vec4 each); then storage texel buffers of the slopes
// (the solve's results and scratch) and of the values evaluated (one float each).
#define VKI_SERIES_BINDING_Y 0
#define VKI_SERIES_BINDING_ROWS 1
#define VKI_SERIES_BINDING_ENDS 2
#define VKI_SERIES_BINDING_SLOPES 3
#define VKI_SERIES_BINDING_INTERVALS 4
#define VKI_SERIES_BINDING_WEIGHTS 5
#define VKI_SERIES_BINDING_SOLVED 6
#define VKI_SERIES_BINDING_OUT 7
#define VKI_SERIES_BINDINGS 8
// Specialization constants (0 is VKI_CONSTANT_LOCAL_SIZE): 1 for the solve, 0 for the values.
#define VKI_SERIES_CONSTANT_SOLVE 1
#define VKI_SERIES_CONSTANTS 2
// Push constants of a series dispatch: points a series, series in the chunk, queries, the first
// query of the dispatch, and the end rows' weights of the end values.
#define VKI_SERIES_CONSTANTS_BLOCK \
  VKI_UINT n;                      \
  VKI_UINT series;                 \
  VKI_UINT queries;                \
  VKI_UINT query_base;             \
  VKI_VEC2 end_weights;

#endif
