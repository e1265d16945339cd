#pragma once

#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <memory>
#include <span>
#include <utility>
#include <vector>

namespace vkinterp {

// The numbers of one field of a curve (its points, tangents, abscissae, query points): either the
// curve's own, in a std::vector, or borrowed from the caller's memory without a copy. A borrowed
// array is read in place by every back end; it may carry a keeper, a shared pointer that keeps
// the memory alive for as long as any curve borrows it (a numpy array, a mapped file). Without
// one, the memory must outlive every evaluation of the curve, as with std::span.
//
// Reading never copies: data(), operator[] and the iterators are read-only. Writing (own(),
// which gives the std::vector, or push_back, resize, insert) first makes borrowed values the
// curve's own (one copy), and the caller's memory is never written.
//
//   std::vector<float> y = ...;                   // 10,000 x 1,000 samples, C order
//   for (std::size_t k = 0; k < 10'000; ++k) {
//     vkinterp::curve c;
//     c.components = 1;
//     c.points = vkinterp::values<float>::borrow(y.data() + k * 1'000, 1'000);
//     ...
//   }
template <class T>
class values {
 public:
  using value_type = T;
  using size_type = std::size_t;

  values() = default;
  values(std::vector<T> own) : own_(std::move(own)) {}  // NOLINT: as a vector converts
  values(std::initializer_list<T> list) : own_(list) {}
  template <class It>
  values(It first, It last) : own_(first, last) {}

  // `count` values at `first`, not copied; `keeper` (if any) holds their memory.
  static values borrow(const T* first, std::size_t count, std::shared_ptr<const void> keeper = {}) {
    values v;
    v.view_ = first;
    v.count_ = count;
    v.keeper_ = std::move(keeper);
    v.borrowed_ = true;
    return v;
  }
  static values borrow(std::span<const T> s, std::shared_ptr<const void> keeper = {}) {
    return borrow(s.data(), s.size(), std::move(keeper));
  }

  values& operator=(std::vector<T> own) {
    *this = values(std::move(own));
    return *this;
  }
  values& operator=(std::initializer_list<T> list) {
    *this = values(list);
    return *this;
  }

  // True while the values are the caller's, read in place.
  bool borrowed() const noexcept { return borrowed_; }

  const T* data() const noexcept { return borrowed_ ? view_ : own_.data(); }
  std::size_t size() const noexcept { return borrowed_ ? count_ : own_.size(); }
  bool empty() const noexcept { return size() == 0; }
  const T& operator[](std::size_t i) const noexcept { return data()[i]; }
  const T* begin() const noexcept { return data(); }
  const T* end() const noexcept { return data() + size(); }
  const T& front() const noexcept { return data()[0]; }
  const T& back() const noexcept { return data()[size() - 1]; }
  std::span<const T> span() const noexcept { return {data(), size()}; }
  std::vector<T> to_vector() const { return {begin(), end()}; }

  // Writing: the curve's own values, as a vector (borrowed ones are copied first). Reading never
  // goes through here: data(), [] and the iterators are read-only, so that passing values where a
  // span is read cannot copy them.
  std::vector<T>& own() {
    if (borrowed_) {
      own_.assign(view_, view_ + count_);
      view_ = nullptr;
      count_ = 0;
      keeper_.reset();
      borrowed_ = false;
    }
    return own_;
  }
  void resize(std::size_t n) { own().resize(n); }
  void resize(std::size_t n, const T& v) { own().resize(n, v); }
  void reserve(std::size_t n) { own().reserve(n); }
  void push_back(const T& v) { own().push_back(v); }
  void pop_back() { own().pop_back(); }
  void clear() { *this = values(); }
  // The first `n` values (n <= size()); borrowed ones stay borrowed.
  void keep_first(std::size_t n) {
    if (borrowed_) {
      count_ = std::min(count_, n);
    } else {
      own_.resize(std::min(own_.size(), n));
    }
  }
  template <class It>
  void assign(It first, It last) {
    *this = values(std::vector<T>(first, last));
  }
  void assign(std::size_t n, const T& v) { *this = values(std::vector<T>(n, v)); }
  template <class It>
  void insert(const T* at, It first, It last) {
    const auto offset = at - data();
    auto& v = own();
    v.insert(v.begin() + offset, first, last);
  }
  void insert(const T* at, std::initializer_list<T> list) { insert(at, list.begin(), list.end()); }

  friend bool operator==(const values& a, const values& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }
  friend bool operator==(const values& a, const std::vector<T>& b) {
    return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin());
  }

 private:
  std::vector<T> own_;
  const T* view_ = nullptr;
  std::size_t count_ = 0;
  std::shared_ptr<const void> keeper_;
  bool borrowed_ = false;
};

}  // namespace vkinterp
