// .npy input: float32 and float64, 1-D and 2-D, and the ways a file can be wrong.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "vkinterp/error.hpp"
#include "vkinterp/npy.hpp"

namespace vkinterp::test {
namespace {

namespace fs = std::filesystem;

// A header as NumPy writes it, spelled out here rather than made by npy_header().
std::string numpy_file(const std::string& dict, const std::string& data) {
  std::string header = dict;
  while ((10 + header.size() + 1) % 64 != 0) header += ' ';
  header += '\n';
  std::string out("\x93NUMPY\x01\x00", 8);
  out += static_cast<char>(header.size() & 0xff);
  out += static_cast<char>(header.size() >> 8);
  return out + header + data;
}

template <typename T>
std::string bytes(const std::vector<T>& v) {
  return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
}

class Npy : public ::testing::Test {
 protected:
  fs::path write(const std::string& content) {
    const fs::path p = fs::temp_directory_path() /
                       ("vkinterp_npy_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                        std::to_string(count_++) + ".npy");
    std::ofstream(p, std::ios::binary) << content;
    files_.push_back(p);
    return p;
  }
  void TearDown() override {
    for (const auto& f : files_) fs::remove(f);
  }
  std::string error_of(const std::string& content) {
    try {
      read_npy(write(content));
    } catch (const input_error& e) {
      return e.what();
    }
    return "(accepted)";
  }
  std::vector<fs::path> files_;
  int count_ = 0;
};

TEST_F(Npy, ReadsFloat64AndFloat32Matrices) {
  const auto m = read_npy(write(numpy_file("{'descr': '<f8', 'fortran_order': False, 'shape': (3, 2), }",
                                           bytes(std::vector<double>{0.5, 1, 2, 3, 4, 5.25}))));
  EXPECT_EQ(m.rows, 3u);
  EXPECT_EQ(m.columns, 2u);
  EXPECT_EQ(m.values, (std::vector<float>{0.5f, 1, 2, 3, 4, 5.25f}));
  const auto v = read_npy(write(
      numpy_file("{'descr': '<f4', 'fortran_order': False, 'shape': (4,), }", bytes(std::vector<float>{1, 2, 3, 4}))));
  EXPECT_EQ(v.rows, 4u);
  EXPECT_EQ(v.columns, 1u);
}

TEST_F(Npy, OurHeaderIsTheOneNumPyWrites) {
  const std::string ours = npy_header(3, 2);
  const std::string numpy = numpy_file("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 2), }", "");
  EXPECT_EQ(ours, numpy);
  EXPECT_EQ(ours.size() % 64, 0u);
}

TEST_F(Npy, RejectsWhatItCannotRead) {
  EXPECT_NE(error_of("hello").find("not a .npy file"), std::string::npos);
  EXPECT_NE(
      error_of(numpy_file("{'descr': '<i4', 'fortran_order': False, 'shape': (2,), }", bytes(std::vector<int>{1, 2})))
          .find("dtype '<i4' is not supported"),
      std::string::npos);
  EXPECT_NE(
      error_of(numpy_file("{'descr': '>f4', 'fortran_order': False, 'shape': (2,), }", bytes(std::vector<float>{1, 2})))
          .find("dtype '>f4' is not supported"),
      std::string::npos);
  EXPECT_NE(error_of(numpy_file("{'descr': '<f4', 'fortran_order': True, 'shape': (2, 2), }",
                                bytes(std::vector<float>{1, 2, 3, 4})))
                .find("Fortran-order"),
            std::string::npos);
  EXPECT_NE(
      error_of(numpy_file("{'descr': '<f4', 'fortran_order': False, 'shape': (2, 2, 2), }", "")).find("3 dimensions"),
      std::string::npos);
  EXPECT_NE(error_of(numpy_file("{'descr': '<f4', 'fortran_order': False, 'shape': (3, 2), }",
                                bytes(std::vector<float>{1, 2, 3})))
                .find("truncated: shape (3, 2) needs 24 bytes of data, the file has 12"),
            std::string::npos);
  EXPECT_NE(error_of(numpy_file("{'descr': '<f8', 'fortran_order': False, 'shape': (2,), }",
                                bytes(std::vector<double>{1, 1e300})))
                .find("row 1, column 0: 1e+300 overflows float32"),
            std::string::npos);
  EXPECT_NE(error_of(std::string("\x93NUMPY\x01\x00\x40", 9)).find("truncated header"), std::string::npos);
  EXPECT_NE(error_of(numpy_file("{'descr': '<f4', 'fortran_order': False, 'shape': (-1, 2), }", ""))
                .find("cannot read shape (-1, 2)"),
            std::string::npos);
  EXPECT_NE(
      error_of(numpy_file("{'descr': '<f4', 'shape': (1,), }", bytes(std::vector<float>{1}))).find("no fortran_order"),
      std::string::npos);
}

// As strict as numpy's own reader, with the cause named: the three keys and no other, the last of
// a repeated key (a Python dict), a bool and a tuple of integers; and no data past the shape.
TEST_F(Npy, ReadsTheHeaderAsNumPyDoes) {
  const std::string two = bytes(std::vector<float>{1, 2});
  const auto m =
      read_npy(write(numpy_file("{'descr': '<i4', 'fortran_order': True, 'shape': (2,), 'descr': '<f4', "
                                "'fortran_order': False}",
                                two)));
  EXPECT_EQ(m.values, (std::vector<float>{1, 2})) << "a repeated key: the last one counts";
  const auto d = read_npy(write(numpy_file("{\"descr\": \"<f4\", \"fortran_order\": False, \"shape\": (2,)}", two)));
  EXPECT_EQ(d.rows, 2u) << "double quotes";
  const auto error = [&](const std::string& dict, const std::string& data) {
    const std::string e = error_of(numpy_file(dict, data));
    return e.substr(e.find(".npy: ") + 6);
  };
  EXPECT_EQ(error("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), 'extra': 1, }", two),
            "unknown header key 'extra' (a .npy header has 'descr', 'fortran_order' and 'shape')");
  EXPECT_EQ(error("{'descr': '<f4', 'fortran_order': 'False', 'shape': (2,), }", two),
            "'fortran_order' must be True or False, got 'False'");
  EXPECT_EQ(error("{'descr': '<f4', 'fortran_order': False, 'shape': '4,2', }", two),
            "'shape' must be a tuple of integers, got '4,2'");
  EXPECT_EQ(error("{'descr': '<f4', 'fortran_order': False, 'shape': (2), }", two),
            "cannot read shape (2): a 1-tuple is written (n,)");
  EXPECT_EQ(error("{'descr': '<f4', 'fortran_order': False, 'shape': (2,,), }", two), "cannot read shape (2,,)");
  EXPECT_EQ(error("{'descr': '<f4', 'fortran_order': False, 'shape': (2,), }", two + bytes(std::vector<float>{3})),
            "shape (2,) needs 8 bytes of data, the file has 4 more after them");
  EXPECT_EQ(error("['<f4', False, (2,)]", two), "the header is not a dictionary");
  EXPECT_EQ(error("{'descr': '<f4', 'fortran_order': False, 'shape': (2,)} x", two),
            "the header has text after its dictionary");
}

}  // namespace
}  // namespace vkinterp::test
