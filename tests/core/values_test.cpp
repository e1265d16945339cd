// vkinterp::values: a curve's own numbers or the caller's, borrowed without a copy.
#include <gtest/gtest.h>

#include <memory>
#include <vector>

#include "vkinterp/batch.hpp"
#include "vkinterp/evaluator.hpp"
#include "vkinterp/values.hpp"

namespace {

using vkinterp::values;

TEST(Values, BorrowedNumbersAreReadInPlaceAndCopiedBeforeAWrite) {
  std::vector<float> caller = {1, 2, 3, 4};
  values<float> v = values<float>::borrow(caller.data(), 3);
  const values<float>& read = v;
  EXPECT_TRUE(v.borrowed());
  EXPECT_EQ(read.data(), caller.data());
  EXPECT_EQ(read.size(), 3u);
  EXPECT_EQ(read[2], 3.0f);
  EXPECT_EQ(read, (std::vector<float>{1, 2, 3}));
  const values<float> copy = v;  // copies of a borrowed array borrow it too
  EXPECT_EQ(copy.data(), caller.data());

  v.own()[0] = 10;  // a write: the curve's own copy first
  EXPECT_FALSE(v.borrowed());
  EXPECT_NE(v.data(), caller.data());
  EXPECT_EQ(caller[0], 1.0f) << "the caller's array was written";
  EXPECT_EQ(v, (std::vector<float>{10, 2, 3}));
  EXPECT_EQ(copy, (std::vector<float>{1, 2, 3}));
}

TEST(Values, AKeeperHoldsTheMemoryWhileAnyCurveBorrowsIt) {
  auto array = std::make_shared<const std::vector<double>>(std::vector<double>{0, 1, 2});
  const std::weak_ptr<const std::vector<double>> watch = array;
  values<double> a = values<double>::borrow(array->data(), array->size(), array);
  values<double> b = a;
  array.reset();
  EXPECT_FALSE(watch.expired());
  a = std::vector<double>{5};
  EXPECT_FALSE(watch.expired()) << "b still borrows it";
  EXPECT_EQ(b, (std::vector<double>{0, 1, 2}));
  b.keep_first(2);  // borrowed ones stay borrowed
  EXPECT_TRUE(b.borrowed());
  EXPECT_EQ(b, (std::vector<double>{0, 1}));
  b.clear();
  EXPECT_TRUE(watch.expired());
}

TEST(Values, OwnNumbersBehaveAsAVector) {
  values<float> v = {1, 2};
  v.push_back(3);
  v.insert(v.end(), {4, 5});
  v.resize(6, 6.0f);
  EXPECT_EQ(v, (std::vector<float>{1, 2, 3, 4, 5, 6}));
  float sum = 0;
  for (float f : v) sum += f;
  EXPECT_EQ(sum, 21.0f);
  EXPECT_EQ(v.to_vector(), (std::vector<float>{1, 2, 3, 4, 5, 6}));
}

// The same curves, owned and borrowed, give the same rows on the CPU reference: the back end
// reads the caller's memory, wherever it lies.
TEST(Values, ABorrowedBatchEvaluatesAsAnOwnedOne) {
  std::vector<float> y = {0, 1, 4, 9, 16, 25, 3, 1, 4, 1, 5, 9};
  std::vector<double> x = {0, 0.5, 2, 2.25, 3, 5}, at = {0.1, 4.9, 2.1, 0.0};
  vkinterp::batch owned, borrowed;
  for (int k = 0; k < 2; ++k) {
    for (vkinterp::curve_type t : {vkinterp::curve_type::natural, vkinterp::curve_type::pchip}) {
      vkinterp::curve c;
      c.type = t;
      c.components = 1;
      c.points = std::vector<float>(y.begin() + 6 * k, y.begin() + 6 * k + 6);
      c.x = x;
      c.at_x = at;
      owned.curves.push_back(c);
      c.points = values<float>::borrow(y.data() + 6 * k, 6);
      c.x = values<double>::borrow(x.data(), x.size());
      c.at_x = values<double>::borrow(at.data(), at.size());
      borrowed.curves.push_back(c);
    }
  }
  auto cpu = vkinterp::make_cpu_evaluator();
  vkinterp::eval_options o;
  o.derivatives = 2;
  const vkinterp::samples a = cpu->evaluate(owned, o), b = cpu->evaluate(borrowed, o);
  ASSERT_EQ(a.position.size(), 16u);
  EXPECT_EQ(a.position, b.position);
  EXPECT_EQ(a.derivative, b.derivative);
  EXPECT_EQ(a.second, b.second);
}

}  // namespace
