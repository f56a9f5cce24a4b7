// The linear combination of SUNDIALS' serial vector shared out over threads
// (src/solvers/parallel_vector.hpp) must give the bits of N_VLinearCombination_Serial, for each
// of its cases of three or more vectors, on 1, 2 and 3 threads, and leave to the serial
// operation the cases it does not take (two vectors, z among the later terms, small vectors).
// The shared element-wise operations must give the serial ones' bits in each of their aliasing
// and coefficient cases, and the shared weighted RMS norm the same bits on any thread count,
// within round-off of the serial norm.

#include "../../src/solvers/parallel_vector.hpp"

#include <gtest/gtest.h>
#include <sundials/sundials_context.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "flexdyn/system/threads.hpp"

namespace flexdyn::solvers::detail {
namespace {

constexpr sunindextype kLarge = 100003;  // above the shared operation's 40 000 entries, odd

class SharedCombination : public ::testing::Test {
 protected:
  void SetUp() override { SUNContext_Create(nullptr, &ctx_); }
  void TearDown() override {
    for (N_Vector v : vectors_) N_VDestroy(v);
    SUNContext_Free(&ctx_);
    system::set_thread_count(system::available_cores());
  }
  /// A serial vector of n entries spread over many binades (signs mixed), the shared operation
  /// installed when `shared`.
  N_Vector random_vector(sunindextype n, bool shared, unsigned seed) {
    N_Vector v = N_VNew_Serial(n, ctx_);
    N_VEnableFusedOps_Serial(v, SUNTRUE);
    if (shared) share_vector_operations(v);
    std::mt19937_64 gen(seed);
    std::uniform_real_distribution<double> mantissa(-1.0, 1.0);
    std::uniform_int_distribution<int> exponent(-30, 30);
    double* d = N_VGetArrayPointer(v);
    for (sunindextype i = 0; i < n; ++i) d[i] = std::ldexp(mantissa(gen), exponent(gen));
    vectors_.push_back(v);
    return v;
  }
  static bool same_bits(N_Vector a, N_Vector b) {
    return N_VGetLength(a) == N_VGetLength(b) &&
           std::memcmp(N_VGetArrayPointer(a), N_VGetArrayPointer(b),
                       sizeof(double) * static_cast<std::size_t>(N_VGetLength(a))) == 0;
  }
  /// The combination of `count` vectors by the shared operation on `threads` threads and by
  /// the serial one, z = X[0] when in_place; true when the results are the same bits.
  bool combination_matches(sunindextype n, int count, bool in_place, double c0, int threads,
                           bool z_later = false) {
    std::vector<double> c(static_cast<std::size_t>(count));
    for (int i = 0; i < count; ++i) c[static_cast<std::size_t>(i)] = 0.1 * (i + 1) - 0.35;
    c[0] = c0;
    std::vector<N_Vector> xs, xp;  // serial and shared copies of the same values
    for (int i = 0; i < count; ++i) {
      xs.push_back(random_vector(n, false, 11u + static_cast<unsigned>(i)));
      xp.push_back(random_vector(n, true, 11u + static_cast<unsigned>(i)));
    }
    N_Vector zs = in_place ? xs[0] : random_vector(n, false, 99u);
    N_Vector zp = in_place ? xp[0] : random_vector(n, true, 99u);
    if (z_later) {
      zs = xs[1];
      zp = xp[1];
    }
    system::set_thread_count(threads);
    EXPECT_EQ(N_VLinearCombination_Serial(count, c.data(), xs.data(), zs), 0);
    EXPECT_EQ(N_VLinearCombination(count, c.data(), xp.data(), zp), 0);
    return same_bits(zs, zp);
  }

  SUNContext ctx_ = nullptr;
  std::vector<N_Vector> vectors_;
};

TEST_F(SharedCombination, InstalledOnTheVectorAndItsClones) {
  N_Vector v = random_vector(10, true, 1u);
  N_Vector w = N_VClone(v);
  vectors_.push_back(w);
  EXPECT_NE(v->ops->nvlinearcombination, N_VLinearCombination_Serial);
  EXPECT_EQ(w->ops->nvlinearcombination, v->ops->nvlinearcombination);
}

TEST_F(SharedCombination, NewVectorIsTheSerialBitsOnAnyThreadCount) {
  for (const int threads : {1, 2, 3})
    for (const int count : {3, 6, 10})
      EXPECT_TRUE(combination_matches(kLarge, count, false, 0.7, threads))
          << count << " vectors, " << threads << " threads";
}

TEST_F(SharedCombination, InPlaceSumsAreTheSerialBits) {
  for (const int threads : {1, 2, 3}) {
    EXPECT_TRUE(combination_matches(kLarge, 9, true, 1.0, threads)) << threads;   // z += ...
    EXPECT_TRUE(combination_matches(kLarge, 9, true, -0.3, threads)) << threads;  // z = c z + ...
  }
}

TEST_F(SharedCombination, CasesLeftToTheSerialOperationAreItsBits) {
  EXPECT_TRUE(combination_matches(kLarge, 2, false, 0.7, 2));                    // a linear sum
  EXPECT_TRUE(combination_matches(kLarge, 5, false, 0.7, 2, /*z_later=*/true));  // z = X[1]
  EXPECT_TRUE(combination_matches(1000, 6, false, 0.7, 2));                      // small
  EXPECT_TRUE(combination_matches(kLarge, 20, false, 0.7, 2));                   // many vectors
}

/// A serial and a shared vector of the same values.
struct Pair {
  N_Vector serial, shared;
};

class SharedOperations : public SharedCombination {
 protected:
  Pair pair(unsigned seed) {
    return {random_vector(kLarge, false, seed), random_vector(kLarge, true, seed)};
  }
  /// The vectors x, y, z (serial and shared) once, their values refilled for every operation.
  void SetUp() override {
    SharedCombination::SetUp();
    for (int k = 0; k < 3; ++k) {
      const Pair p = pair(21u + static_cast<unsigned>(k));
      operands_[k] = p;
      values_[k].assign(N_VGetArrayPointer(p.serial), N_VGetArrayPointer(p.serial) + kLarge);
    }
  }
  void refill() {
    for (int k = 0; k < 3; ++k)
      for (N_Vector v : {operands_[k].serial, operands_[k].shared})
        std::copy(values_[k].begin(), values_[k].end(), N_VGetArrayPointer(v));
  }
  /// op(serial vectors...) and op(shared vectors...) on each thread count: the same bits of
  /// x, y and z.
  template <class Op>
  void expect_serial_bits(const Op& op, const char* what) {
    const auto& [x, y, z] = operands_;
    for (const int threads : {1, 2, 3}) {
      refill();
      system::set_thread_count(threads);
      op(x.serial, y.serial, z.serial);
      op(x.shared, y.shared, z.shared);
      EXPECT_TRUE(same_bits(z.serial, z.shared)) << what << ", " << threads << " threads";
      EXPECT_TRUE(same_bits(x.serial, x.shared)) << what << " (x), " << threads << " threads";
      EXPECT_TRUE(same_bits(y.serial, y.shared)) << what << " (y), " << threads << " threads";
    }
  }
  std::array<Pair, 3> operands_{};
  std::array<std::vector<double>, 3> values_;
};

TEST_F(SharedOperations, InstalledOnTheVectorAndItsClones) {
  N_Vector v = random_vector(10, true, 1u);
  N_Vector w = N_VClone(v);
  vectors_.push_back(w);
  EXPECT_NE(v->ops->nvlinearsum, N_VLinearSum_Serial);
  EXPECT_NE(v->ops->nvwrmsnorm, N_VWrmsNorm_Serial);
  EXPECT_EQ(w->ops->nvlinearsum, v->ops->nvlinearsum);
  EXPECT_EQ(w->ops->nvwrmsnorm, v->ops->nvwrmsnorm);
}

TEST_F(SharedOperations, LinearSumsAreTheSerialBitsInEachOfItsCases) {
  // N_VLinearSum_Serial's branches: z = y with b = 1 (axpy on y), z = x with a = 1, a = b = 1,
  // differences, one coefficient 1 or -1, a = b, a = -b, and the general case; out of place
  // and in place
  const double cases[][2] = {{0.3, 1.0},  {1.0, -0.7}, {1.0, 1.0},  {1.0, -1.0}, {-1.0, 1.0},
                             {0.4, -1.0}, {0.6, 0.6},  {0.6, -0.6}, {0.3, 0.7},  {-1.0, -0.2}};
  for (const auto& [a, b] : cases) {
    expect_serial_bits([a, b](N_Vector x, N_Vector y, N_Vector z) { N_VLinearSum(a, x, b, y, z); },
                       "z = a x + b y");
    expect_serial_bits([a, b](N_Vector x, N_Vector y, N_Vector) { N_VLinearSum(a, x, b, y, y); },
                       "y = a x + b y");
    expect_serial_bits([a, b](N_Vector x, N_Vector y, N_Vector) { N_VLinearSum(a, x, b, y, x); },
                       "x = a x + b y");
    expect_serial_bits([a, b](N_Vector x, N_Vector, N_Vector z) { N_VLinearSum(a, x, b, x, z); },
                       "z = a x + b x");
  }
}

TEST_F(SharedOperations, ElementWiseOperationsAreTheSerialBits) {
  expect_serial_bits([](N_Vector x, N_Vector, N_Vector z) { N_VScale(0.37, x, z); }, "scale");
  expect_serial_bits([](N_Vector x, N_Vector, N_Vector) { N_VScale(-2.5, x, x); }, "scale x");
  expect_serial_bits([](N_Vector x, N_Vector, N_Vector z) { N_VScale(1.0, x, z); }, "copy");
  expect_serial_bits([](N_Vector x, N_Vector, N_Vector z) { N_VAbs(x, z); }, "abs");
  expect_serial_bits([](N_Vector x, N_Vector, N_Vector z) { N_VInv(x, z); }, "inverse");
  expect_serial_bits([](N_Vector x, N_Vector, N_Vector z) { N_VAddConst(x, 1e-9, z); }, "add");
  expect_serial_bits([](N_Vector x, N_Vector y, N_Vector z) { N_VProd(x, y, z); }, "product");
  expect_serial_bits([](N_Vector, N_Vector, N_Vector z) { N_VConst(0.125, z); }, "constant");
}

TEST_F(SharedOperations, WeightedNormIsTheSameOnAnyThreadCountAndTheSerialOneToRoundOff) {
  const Pair& x = operands_[0];
  const Pair& w = operands_[1];
  const double serial = N_VWrmsNorm_Serial(x.serial, w.serial);
  system::set_thread_count(1);
  const double one = N_VWrmsNorm(x.shared, w.shared);
  for (const int threads : {2, 3}) {
    system::set_thread_count(threads);
    const double many = N_VWrmsNorm(x.shared, w.shared);
    EXPECT_EQ(std::memcmp(&one, &many, sizeof one), 0) << threads << " threads";
  }
  // 13 chunk sums added in order against one running sum of 1e5 positive terms: they differ by
  // the running sum's round-off, n eps at worst
  EXPECT_NEAR(one, serial, 1e5 * 2.3e-16 * serial);
  EXPECT_GT(one, 0.0);
  // small vectors: the serial norm itself
  N_Vector a = random_vector(1000, true, 41u), b = random_vector(1000, true, 42u);
  N_Vector as = random_vector(1000, false, 41u), bs = random_vector(1000, false, 42u);
  const double small = N_VWrmsNorm(a, b), small_serial = N_VWrmsNorm_Serial(as, bs);
  EXPECT_EQ(std::memcmp(&small, &small_serial, sizeof small), 0);
}

}  // namespace
}  // namespace flexdyn::solvers::detail
