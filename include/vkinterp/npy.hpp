#pragma once
// NumPy .npy arrays: float32/float64 matrices in, float32 matrices out.

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace vkinterp {

struct npy_matrix {
  std::uint64_t rows = 0;
  std::uint64_t columns = 0;  // 1 for a 1-D array
  std::vector<float> values;  // row-major, converted to float32
};

// Reads a little-endian, C-order float32 or float64 array of 1 or 2 dimensions. Throws
// input_error naming the file and the problem (dtype, order, shape, truncation, a float64
// value that overflows float32).
npy_matrix read_npy(const std::filesystem::path& path);

// The header of a float32 C-order (rows, columns) array, padded as the format requires.
std::string npy_header(std::uint64_t rows, std::uint64_t columns);
// The same for any shape, such as (height, width, 4).
std::string npy_header(const std::vector<std::uint64_t>& shape);

}  // namespace vkinterp
