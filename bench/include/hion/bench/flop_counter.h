// Hion bench — counting floating-point operations by running the code on a counting scalar.
//
// CountingScalar wraps a double and increments a per-thread counter on every arithmetic
// operation it takes part in, so the FLOP count of an evaluation is *counted* by executing it,
// not estimated from a formula. It instantiates the runtime templates (hion::Taylor, hion::Mlp,
// hion::TMano, the systems) like float, double or ceres::Jet do, and — after a textual
// `using Scalar = float;` -> CountingScalar substitution and unqualified math calls — the
// generated controller headers (bench/CMakeLists.txt, bench/README.md).
//
//   hion::bench::FlopCounts c = hion::bench::CountFlops([&] { model.Evaluate<2>(...); });
//   c.flops();                       // add + sub + mul + div
//   c.Print(std::cout, "prefix.");   // "prefix.add 1234" lines, every field
//
// Convention (bench/README.md):
//   - flops() = add + sub + mul + div, each 1. A fused multiply-add would be 2 (mul + add).
//   - fma_able: adds/subs with an operand that is the direct result of a multiplication (an
//     upper bound on what FMA contraction can fuse); already inside add/sub and mul, not extra.
//   - cmp: comparisons (<, <=, >, >=, ==, !=), reported separately, not FLOPs.
//   - neg (unary minus) and fabs/abs: sign-bit operations, reported separately, not FLOPs.
//   - exp, log, tanh, sqrt, sin, cos, pow, ... : one count per call, reported per function and
//     as special(), not in flops(). (A libm exp is ~10-20 FLOPs of polynomial work plus integer
//     operations; we do not fold a guess into the count.) An exp written out in the counted code
//     itself (a polynomial on CountingScalar) is counted as the FLOPs it executes instead.
//   - conversions (to and from integers, float, double) are not counted.
//
// Counts are thread-local: counting does not interfere across threads, and CountFlops() only
// sees the operations of the calling thread. Header-only; needs Eigen only for the NumTraits
// specialisation at the bottom (the runtime's Mlp runs on Eigen matrices).
#ifndef HION_BENCH_FLOP_COUNTER_H_
#define HION_BENCH_FLOP_COUNTER_H_

#include <cmath>
#include <cstdint>
#include <limits>
#include <ostream>
#include <string>
#include <type_traits>

#include <Eigen/Core>

namespace hion::bench {

/// Operation counts; see the file comment for what each field counts.
struct FlopCounts {
  std::uint64_t add = 0, sub = 0, mul = 0, div = 0;
  std::uint64_t fma_able = 0;
  std::uint64_t cmp = 0, neg = 0, abs = 0;
  std::uint64_t exp = 0, log = 0, tanh = 0, sqrt = 0, sin = 0, cos = 0, pow = 0, other = 0;

  /// add + sub + mul + div: the FLOP count used for FLOP/s.
  std::uint64_t flops() const { return add + sub + mul + div; }
  /// Calls of special functions (exp, log, tanh, sqrt, sin, cos, pow, other).
  std::uint64_t special() const { return exp + log + tanh + sqrt + sin + cos + pow + other; }

  /// Calls visit(name, value) for every field, then "flops" and "special".
  template <class Visitor>
  void ForEach(Visitor&& visit) const {
    visit("flops", flops());
    visit("add", add);
    visit("sub", sub);
    visit("mul", mul);
    visit("div", div);
    visit("fma_able", fma_able);
    visit("cmp", cmp);
    visit("neg", neg);
    visit("abs", abs);
    visit("special", special());
    visit("exp", exp);
    visit("log", log);
    visit("tanh", tanh);
    visit("sqrt", sqrt);
    visit("sin", sin);
    visit("cos", cos);
    visit("pow", pow);
    visit("other", other);
  }

  /// One `<prefix><name> <value>` line per field.
  void Print(std::ostream& os, const std::string& prefix = "") const {
    ForEach([&](const char* name, std::uint64_t v) { os << prefix << name << ' ' << v << '\n'; });
  }

  FlopCounts& operator-=(const FlopCounts& b) {
    add -= b.add, sub -= b.sub, mul -= b.mul, div -= b.div, fma_able -= b.fma_able;
    cmp -= b.cmp, neg -= b.neg, abs -= b.abs;
    exp -= b.exp, log -= b.log, tanh -= b.tanh, sqrt -= b.sqrt, sin -= b.sin, cos -= b.cos;
    pow -= b.pow, other -= b.other;
    return *this;
  }
  friend FlopCounts operator-(FlopCounts a, const FlopCounts& b) { return a -= b; }
  friend bool operator==(const FlopCounts& a, const FlopCounts& b) {
    FlopCounts d = a - b;
    bool zero = true;
    d.ForEach([&](const char*, std::uint64_t v) { zero = zero && v == 0; });
    return zero && b.flops() == a.flops();
  }
  friend bool operator!=(const FlopCounts& a, const FlopCounts& b) { return !(a == b); }
};

/// The calling thread's running totals.
inline FlopCounts& ThreadFlopCounts() {
  static thread_local FlopCounts counts;
  return counts;
}

/// Runs f() and returns the operations it performed on CountingScalar values (this thread).
template <class F>
FlopCounts CountFlops(F&& f) {
  const FlopCounts before = ThreadFlopCounts();
  f();
  return ThreadFlopCounts() - before;
}

/// A double that counts the operations done on it (see the file comment).
class CountingScalar {
 public:
  /// The underlying scalar (hion::Constant<CountingScalar> builds constants through it).
  using Scalar = double;

  constexpr CountingScalar() = default;
  /// From any arithmetic value, implicitly, as constants mix freely with float and double.
  template <class A, std::enable_if_t<std::is_arithmetic_v<A>, int> = 0>
  constexpr CountingScalar(A v) : v_(static_cast<double>(v)) {}  // NOLINT(google-explicit-constructor)

  constexpr double value() const { return v_; }
  explicit constexpr operator double() const { return v_; }
  explicit constexpr operator float() const { return static_cast<float>(v_); }
  /// Truncation to an integer (static_cast<int>(x)), as range reductions do; not counted.
  template <class I, std::enable_if_t<std::is_integral_v<I>, int> = 0>
  explicit constexpr operator I() const { return static_cast<I>(v_); }
  /// True when this value is the unconsumed result of a multiplication (for fma_able).
  constexpr bool is_product() const { return product_; }

  // ---- arithmetic -------------------------------------------------------------------------
  friend CountingScalar operator+(const CountingScalar& a, const CountingScalar& b) {
    ++ThreadFlopCounts().add;
    if (a.product_ || b.product_) ++ThreadFlopCounts().fma_able;
    return CountingScalar(a.v_ + b.v_);
  }
  friend CountingScalar operator-(const CountingScalar& a, const CountingScalar& b) {
    ++ThreadFlopCounts().sub;
    if (a.product_ || b.product_) ++ThreadFlopCounts().fma_able;
    return CountingScalar(a.v_ - b.v_);
  }
  friend CountingScalar operator*(const CountingScalar& a, const CountingScalar& b) {
    ++ThreadFlopCounts().mul;
    CountingScalar r(a.v_ * b.v_);
    r.product_ = true;
    return r;
  }
  friend CountingScalar operator/(const CountingScalar& a, const CountingScalar& b) {
    ++ThreadFlopCounts().div;
    return CountingScalar(a.v_ / b.v_);
  }
  friend CountingScalar operator-(const CountingScalar& a) {
    ++ThreadFlopCounts().neg;
    CountingScalar r(-a.v_);
    r.product_ = a.product_;  // -(a b) + c is a fused negative multiply-add
    return r;
  }
  friend CountingScalar operator+(const CountingScalar& a) { return a; }

  CountingScalar& operator+=(const CountingScalar& b) { return *this = *this + b; }
  CountingScalar& operator-=(const CountingScalar& b) { return *this = *this - b; }
  CountingScalar& operator*=(const CountingScalar& b) { return *this = *this * b; }
  CountingScalar& operator/=(const CountingScalar& b) { return *this = *this / b; }

  // ---- comparisons ------------------------------------------------------------------------
  friend bool operator<(const CountingScalar& a, const CountingScalar& b) { return Cmp(a.v_ < b.v_); }
  friend bool operator<=(const CountingScalar& a, const CountingScalar& b) { return Cmp(a.v_ <= b.v_); }
  friend bool operator>(const CountingScalar& a, const CountingScalar& b) { return Cmp(a.v_ > b.v_); }
  friend bool operator>=(const CountingScalar& a, const CountingScalar& b) { return Cmp(a.v_ >= b.v_); }
  friend bool operator==(const CountingScalar& a, const CountingScalar& b) { return Cmp(a.v_ == b.v_); }
  friend bool operator!=(const CountingScalar& a, const CountingScalar& b) { return Cmp(a.v_ != b.v_); }

  // ---- math functions, found by argument-dependent lookup (`using std::exp; exp(x)`) -------
  friend CountingScalar exp(const CountingScalar& a) { return Special(&FlopCounts::exp, std::exp(a.v_)); }
  friend CountingScalar log(const CountingScalar& a) { return Special(&FlopCounts::log, std::log(a.v_)); }
  friend CountingScalar tanh(const CountingScalar& a) { return Special(&FlopCounts::tanh, std::tanh(a.v_)); }
  friend CountingScalar sqrt(const CountingScalar& a) { return Special(&FlopCounts::sqrt, std::sqrt(a.v_)); }
  friend CountingScalar sin(const CountingScalar& a) { return Special(&FlopCounts::sin, std::sin(a.v_)); }
  friend CountingScalar cos(const CountingScalar& a) { return Special(&FlopCounts::cos, std::cos(a.v_)); }
  friend CountingScalar pow(const CountingScalar& a, const CountingScalar& b) {
    return Special(&FlopCounts::pow, std::pow(a.v_, b.v_));
  }
  friend CountingScalar expm1(const CountingScalar& a) { return Special(&FlopCounts::other, std::expm1(a.v_)); }
  friend CountingScalar log1p(const CountingScalar& a) { return Special(&FlopCounts::other, std::log1p(a.v_)); }
  friend CountingScalar atan2(const CountingScalar& a, const CountingScalar& b) {
    return Special(&FlopCounts::other, std::atan2(a.v_, b.v_));
  }
  friend CountingScalar fabs(const CountingScalar& a) {
    ++ThreadFlopCounts().abs;
    return CountingScalar(std::fabs(a.v_));
  }
  friend CountingScalar abs(const CountingScalar& a) { return fabs(a); }
  friend bool isfinite(const CountingScalar& a) { return std::isfinite(a.v_); }
  friend bool isnan(const CountingScalar& a) { return std::isnan(a.v_); }
  friend bool isinf(const CountingScalar& a) { return std::isinf(a.v_); }

  friend std::ostream& operator<<(std::ostream& os, const CountingScalar& a) { return os << a.v_; }

 private:
  static bool Cmp(bool result) {
    ++ThreadFlopCounts().cmp;
    return result;
  }
  static CountingScalar Special(std::uint64_t FlopCounts::*field, double v) {
    ++(ThreadFlopCounts().*field);
    return CountingScalar(v);
  }

  double v_ = 0.0;
  bool product_ = false;
};

}  // namespace hion::bench

namespace Eigen {
/// Eigen sees CountingScalar as a real, non-vectorisable scalar (as it sees ceres::Jet), so its
/// products run the generic scalar kernels and every multiply and add is counted.
template <>
struct NumTraits<hion::bench::CountingScalar> : GenericNumTraits<double> {
  using Real = hion::bench::CountingScalar;
  using NonInteger = hion::bench::CountingScalar;
  using Literal = hion::bench::CountingScalar;
  using Nested = hion::bench::CountingScalar;
  enum {
    IsComplex = 0,
    IsInteger = 0,
    IsSigned = 1,
    RequireInitialization = 1,
    ReadCost = 1,
    AddCost = 1,
    MulCost = 1
  };
  static Real epsilon() { return Real(std::numeric_limits<double>::epsilon()); }
  static Real dummy_precision() { return Real(1e-12); }
  static Real highest() { return Real(std::numeric_limits<double>::max()); }
  static Real lowest() { return Real(std::numeric_limits<double>::lowest()); }
  static Real infinity() { return Real(std::numeric_limits<double>::infinity()); }
  static Real quiet_NaN() { return Real(std::numeric_limits<double>::quiet_NaN()); }
  static int digits10() { return std::numeric_limits<double>::digits10; }
};
}  // namespace Eigen

#endif  // HION_BENCH_FLOP_COUNTER_H_
