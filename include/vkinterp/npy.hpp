#pragma once
// NumPy .npy arrays: float32/float64 arrays and int64/int32 indices in, float32 arrays out.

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
// value that overflows float32); for another dtype or Fortran order, the message says how
// numpy converts it.
npy_matrix read_npy(const std::filesystem::path& path);

struct npy_array {
  std::vector<std::uint64_t> shape;  // at least one dimension
  std::vector<float> values;         // C order, converted to float32
};

// The same for any number of dimensions (at least one).
npy_array read_npy_array(const std::filesystem::path& path);

// A 1-dimensional float64 (or float32) array kept in double, such as sample parameters.
std::vector<double> read_npy_doubles(const std::filesystem::path& path);

// A float64 (or float32) array of up to `max_rank` dimensions kept in double, such as
// abscissae: (n,) or (curves, n).
struct npy_doubles {
  std::vector<std::uint64_t> shape;
  std::vector<double> values;  // C order
};
npy_doubles read_npy_double_array(const std::filesystem::path& path, std::size_t max_rank = 2);

// A 1-dimensional little-endian int64 (or int32) array, such as the offsets of a ragged batch.
std::vector<std::int64_t> read_npy_indices(const std::filesystem::path& path);

// The header of a float32 C-order (rows, columns) array, padded as the format requires.
std::string npy_header(std::uint64_t rows, std::uint64_t columns);
// The same for any shape, such as (height, width, 4), and a dtype other than float32 ('<f2').
std::string npy_header(const std::vector<std::uint64_t>& shape, const char* descr = "<f4");

}  // namespace vkinterp
