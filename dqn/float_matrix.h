// Owned float storage viewed through Eigen maps.
//
// Why not Eigen::Matrix members: the network's files are compiled with -march=native, and
// there Eigen allocates its own matrices 64-byte aligned with a hand-made allocator,
// while translation units built for plain x86-64 (tests, CLI, service) use std::malloc.
// A matrix created on one side and freed on the other corrupts the heap. Keeping the
// memory in std::vector and computing through Eigen::Map (which never allocates or
// frees) makes our types safe to create, copy and destroy anywhere.
//
// The storage is 64-byte aligned (one cache line, one AVX-512 register) by our own
// allocator: Eigen peels unaligned leading elements off its vectorised reductions, so with
// malloc's varying alignment the summation order — and the last bits of a gradient norm —
// would change from run to run. Fixed alignment makes training bit-for-bit repeatable.
#pragma once

#include <cstddef>
#include <new>
#include <vector>

#include <Eigen/Core>

namespace ra::dqn {

inline constexpr std::size_t kFloatAlignment = 64;

template <class T>
struct AlignedAllocator {
  using value_type = T;
  AlignedAllocator() = default;
  template <class U>
  AlignedAllocator(const AlignedAllocator<U>&) {}  // NOLINT: allocator rebinding
  T* allocate(std::size_t n) {
    return static_cast<T*>(::operator new(n * sizeof(T), std::align_val_t{kFloatAlignment}));
  }
  void deallocate(T* p, std::size_t) { ::operator delete(p, std::align_val_t{kFloatAlignment}); }
  template <class U>
  bool operator==(const AlignedAllocator<U>&) const { return true; }
};

// A float array at a 64-byte boundary.
using FloatVec = std::vector<float, AlignedAllocator<float>>;

using MatrixF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;  // column-major
using VectorF = Eigen::Matrix<float, Eigen::Dynamic, 1>;
using MapMatrix = Eigen::Map<MatrixF>;
using MapConstMatrix = Eigen::Map<const MatrixF>;
using MapVector = Eigen::Map<VectorF>;
using MapConstVector = Eigen::Map<const VectorF>;

// A column-major rows × cols float matrix (a column is one sample).
class FloatMatrix {
 public:
  FloatMatrix() = default;
  FloatMatrix(int rows, int cols) { Resize(rows, cols); }

  void Resize(int rows, int cols) {
    rows_ = rows;
    cols_ = cols;
    data_.assign(static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols), 0.0f);
  }

  MapMatrix map() { return {data_.data(), rows_, cols_}; }
  MapConstMatrix map() const { return {data_.data(), rows_, cols_}; }
  float& operator()(int r, int c) { return data_[Index(r, c)]; }
  float operator()(int r, int c) const { return data_[Index(r, c)]; }
  float* col(int c) { return data_.data() + Index(0, c); }
  const float* col(int c) const { return data_.data() + Index(0, c); }
  float* data() { return data_.data(); }
  const float* data() const { return data_.data(); }
  int rows() const { return rows_; }
  int cols() const { return cols_; }

 private:
  std::size_t Index(int r, int c) const {
    return static_cast<std::size_t>(c) * static_cast<std::size_t>(rows_) + static_cast<std::size_t>(r);
  }
  int rows_ = 0;
  int cols_ = 0;
  FloatVec data_;
};

inline MapVector Map(FloatVec& v) { return {v.data(), static_cast<Eigen::Index>(v.size())}; }
inline MapConstVector Map(const FloatVec& v) {
  return {v.data(), static_cast<Eigen::Index>(v.size())};
}

}  // namespace ra::dqn
