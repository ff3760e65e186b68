//! exp(-a) for SigmoidPair() in float headers of the host form: the cortex-m form's operations
//! without branches or a table, so that loops over rows vectorise.
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// Bit casts between float and its IEEE-754 binary32 bits (what C++20's std::bit_cast does; a
// fixed-size memcpy compiles to a register move). Binary32 is float, named by its literal so
// that it stays float where a copy of this header replaces the word float by another scalar
// type (an instrumented one, say), and memcpy is called after a using-declaration so that such
// a copy needs no qualified std:: call besides the maths functions.
using Binary32 = decltype(0.0f);
static_assert(sizeof(Binary32) == sizeof(std::uint32_t), "float is not 32 bits");
inline std::uint32_t BitsOf(Binary32 x) noexcept {
  using std::memcpy;
  std::uint32_t bits;
  memcpy(&bits, &x, sizeof bits);
  return bits;
}
inline Binary32 FromBits(std::uint32_t bits) noexcept {
  using std::memcpy;
  Binary32 x;
  memcpy(&x, &bits, sizeof x);
  return x;
}

// exp(-a) for a >= 0 in float arithmetic, without libm: the blocked form's function with the
// same operations, written without branches or a table so that a loop over rows vectorises
// (SSE2: 4 rows per instruction). a is clamped, as bits (a >= 0, so its bits order as its
// values), to the float after -ln(2^-126), where exp(-a) < 2^-126 gives 0 (std::exp: a
// subnormal); for a up to there the operations and the result are those of the table form
// (2^-k is the float with exponent field 127 - k, the table's value exactly); beyond it the
// result is masked to 0, and NaN gives NaN.
inline float ExpOfNegative(float a) noexcept {
  constexpr std::int32_t kLimit = 0x42aeac50;  // the float after 0x1.5d589ep+6f
  const std::int32_t bits = static_cast<std::int32_t>(BitsOf(static_cast<Binary32>(a)));
  const std::int32_t clamped = bits < kLimit ? bits : kLimit;  // NaN too
  const float b = FromBits(static_cast<std::uint32_t>(clamped));
  const int k = static_cast<int>(b * 0x1.715476p+0f + 0.5f);  // round(b / ln2), in [0, 126]
  const float kf = static_cast<float>(k);
  const float r = (kf * 0x1.62e4p-1f - b) + kf * 0x1.7f7d1cp-20f;  // k ln2 - b
  const float r2 = r * r;
  const float q = (0x1.5554dep-3f * r + 0.5f) +
                  r2 * ((0x1.120b62p-7f * r + 0x1.55551ap-5f) + 0x1.6d10fcp-10f * r2);
  const float e = (1.0f + (r + r2 * q)) * FromBits(static_cast<std::uint32_t>(127 - k) << 23);
  const std::uint32_t keep = 0u - static_cast<std::uint32_t>(clamped < kLimit);
  const std::uint32_t nan = 0u - static_cast<std::uint32_t>(bits > 0x7f800000);
  return FromBits((BitsOf(static_cast<Binary32>(e)) & keep) | (nan & 0x7fc00000u));
}
