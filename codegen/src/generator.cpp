// Hion codegen — writes the self-contained controller header (see generator.h, docs/codegen.md).
//
// The emitted forward pass mirrors runtime/include/hion/tmano.h and mlp.h stage by stage, in the
// same order of operations where that is free, so the generated double model agrees with the
// template model to rounding. Deliberate differences, all within an ulp per operation:
//   - the sigmoid pair s(a), s(-a) comes from one exp(-|a|) and one division, s(-|a|) being
//     e s(|a|) (the runtime's SigmoidPair divides twice, s(-|a|) = e/(1+e), to keep the
//     trainer's bits); in float headers that exp is ExpOfNegative(), in float
//     arithmetic without libm, within 1.1 ulp (std::exp: 0.5 ulp);
//   - the Taylor recurrences multiply by 1/m instead of dividing by m (a division costs ~14
//     cycles on a Cortex-M4F, a multiplication 1);
//   - coefficients known to be zero are not computed: the state generator's entry layer sees
//     the time series (t̂, 1, 0, ...) and constant inputs, so its pre-activations are linear in
//     e, and the activation there uses the shorter recurrence.
#include "hion/codegen/generator.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <set>
#include <sstream>

#include "hion/model/systems.h"

namespace hion::codegen {
namespace {

// ---------------------------------------------------------------------------------------------
// Numbers

std::uint64_t DoubleBits(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

// Shortest decimal that reads back to `v` (for comments).
std::string ShortestDecimal(double v) {
  char buffer[64];
  const auto result = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, result.ptr);
}

const char* Suffix(ScalarType scalar) { return scalar == ScalarType::kFloat ? "f" : ""; }

// Whether `v` is finite in the generated scalar type (float: |v| <= FLT_MAX, so that the rounding
// below never overflows).
bool FitsScalar(double v, ScalarType scalar) {
  return scalar == ScalarType::kFloat ? std::fabs(v) <= FLT_MAX : std::isfinite(v);
}

// `v` rounded once to the generated scalar type.
double ToScalar(double v, ScalarType scalar) {
  return scalar == ScalarType::kFloat ? static_cast<double>(static_cast<float>(v)) : v;
}

// A literal of the generated scalar type with the value of `v` rounded once to that type:
// small integers in decimal ("2.0f"), everything else as an exact hexadecimal literal.
std::string Literal(double v, ScalarType scalar) {
  const double s = ToScalar(v, scalar);
  if (s == std::floor(s) && std::fabs(s) < 16777216.0) {
    std::string digits = std::to_string(static_cast<long long>(std::fabs(s)));
    return (std::signbit(s) ? "-" : "") + digits + ".0" + Suffix(scalar);
  }
  return HexFloat(s) + Suffix(scalar);
}

// ---------------------------------------------------------------------------------------------
// Text

// `s` as the body of a C++ string literal: printable ASCII kept, `"` and `\` escaped, every
// other byte as a three-digit octal escape (which, unlike \x, cannot swallow a following digit).
std::string EscapeString(const std::string& s) {
  std::string out;
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    if (c == '"' || c == '\\') {
      out += '\\';
      out += ch;
    } else if (c >= 0x20 && c < 0x7f) {
      out += ch;
    } else {
      const char octal[] = {'\\', static_cast<char>('0' + (c >> 6)),
                            static_cast<char>('0' + ((c >> 3) & 7)),
                            static_cast<char>('0' + (c & 7)), '\0'};
      out += octal;
    }
  }
  return out;
}

// `s` safe inside a // comment: non-printable bytes become '?'.
std::string CommentSafe(const std::string& s) {
  std::string out = s;
  for (char& ch : out) {
    const auto c = static_cast<unsigned char>(ch);
    if (c < 0x20 || c >= 0x7f) ch = '?';
  }
  return out;
}

std::string Str(long long v) { return std::to_string(v); }

// Items joined by ", " and wrapped into lines of at most 100 columns with `indent`.
std::string Wrap(const std::vector<std::string>& items, const std::string& indent) {
  std::string out, line = indent;
  for (std::size_t i = 0; i < items.size(); ++i) {
    const std::string item = items[i] + (i + 1 < items.size() ? "," : "");
    if (line.size() > indent.size() && line.size() + 1 + item.size() > 100) {
      out += line + "\n";
      line = indent;
    }
    if (line.size() > indent.size()) line += " ";
    line += item;
  }
  if (line.size() > indent.size()) out += line + "\n";
  return out;
}

// ---------------------------------------------------------------------------------------------
// Identifiers

const std::set<std::string>& Keywords() {
  // C++20 keywords (a C++17 header must not use those either: users compile it as C++20 too),
  // alternative tokens, and identifiers with a special meaning that are poor namespace names.
  static const std::set<std::string> keywords = {
      "alignas", "alignof", "and", "and_eq", "asm", "atomic_cancel", "atomic_commit",
      "atomic_noexcept", "auto", "bitand", "bitor", "bool", "break", "case", "catch", "char",
      "char8_t", "char16_t", "char32_t", "class", "compl", "concept", "const", "consteval",
      "constexpr", "constinit", "const_cast", "continue", "co_await", "co_return", "co_yield",
      "decltype", "default", "delete", "do", "double", "dynamic_cast", "else", "enum",
      "explicit", "export", "extern", "false", "float", "for", "friend", "goto", "if", "inline",
      "int", "long", "mutable", "namespace", "new", "noexcept", "not", "not_eq", "nullptr",
      "operator", "or", "or_eq", "private", "protected", "public", "reflexpr", "register",
      "reinterpret_cast", "requires", "return", "short", "signed", "sizeof", "static",
      "static_assert", "static_cast", "struct", "switch", "synchronized", "template", "this",
      "thread_local", "throw", "true", "try", "typedef", "typeid", "typename", "union",
      "unsigned", "using", "virtual", "void", "volatile", "wchar_t", "while", "xor", "xor_eq",
      "final", "override", "import", "module"};
  return keywords;
}

bool ValidIdentifier(const std::string& id, const std::string& whole, std::string* error) {
  const auto fail = [&](const std::string& why) {
    *error = "--namespace: '" + CommentSafe(whole) + "' is not a valid namespace name: " + why;
    return false;
  };
  if (id.empty()) return fail("empty identifier");
  for (std::size_t i = 0; i < id.size(); ++i) {
    const char c = id[i];
    const bool letter = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_';
    const bool digit = c >= '0' && c <= '9';
    if (i == 0 && digit) return fail("'" + id + "' starts with a digit");
    if (!letter && !digit) {
      const auto u = static_cast<unsigned char>(c);
      std::string shown = (u >= 0x20 && u < 0x7f) ? std::string(1, c) : "byte " + Str(u);
      return fail("character '" + shown + "' is not allowed in a C++ identifier (letters, digits, _)");
    }
  }
  if (Keywords().count(id) != 0) return fail("'" + id + "' is a C++ keyword");
  if (id.find("__") != std::string::npos || (id.size() >= 2 && id[0] == '_' && id[1] >= 'A' &&
                                             id[1] <= 'Z'))
    return fail("'" + id + "' is reserved for the implementation (contains __ or starts with _ "
                "and a capital letter)");
  if (id[0] == '_') return fail("'" + id + "' starts with _ (reserved in the global namespace)");
  return true;
}

// ---------------------------------------------------------------------------------------------
// SHA-256 (FIPS 180-4)

class Sha256 {
 public:
  void Update(const unsigned char* data, std::size_t size) {
    for (std::size_t i = 0; i < size; ++i) {
      block_[used_++] = data[i];
      if (used_ == 64) {
        Compress();
        used_ = 0;
      }
    }
    length_ += static_cast<std::uint64_t>(size) * 8;
  }
  std::string HexDigest() {
    const std::uint64_t length = length_;
    const unsigned char pad = 0x80;
    Update(&pad, 1);
    const unsigned char zero = 0;
    while (used_ != 56) Update(&zero, 1);
    unsigned char bits[8];
    for (int i = 0; i < 8; ++i) bits[i] = static_cast<unsigned char>(length >> (56 - 8 * i));
    Update(bits, 8);
    static const char* const kHex = "0123456789abcdef";
    std::string out;
    for (const std::uint32_t h : h_)
      for (int shift = 28; shift >= 0; shift -= 4) out += kHex[(h >> shift) & 0xf];
    return out;
  }

 private:
  static std::uint32_t Rotr(std::uint32_t x, int n) { return (x >> n) | (x << (32 - n)); }
  void Compress() {
    static const std::uint32_t k[64] = {
        0x428a2f98, 0x71374491, 0xb5c0fbcf, 0xe9b5dba5, 0x3956c25b, 0x59f111f1, 0x923f82a4,
        0xab1c5ed5, 0xd807aa98, 0x12835b01, 0x243185be, 0x550c7dc3, 0x72be5d74, 0x80deb1fe,
        0x9bdc06a7, 0xc19bf174, 0xe49b69c1, 0xefbe4786, 0x0fc19dc6, 0x240ca1cc, 0x2de92c6f,
        0x4a7484aa, 0x5cb0a9dc, 0x76f988da, 0x983e5152, 0xa831c66d, 0xb00327c8, 0xbf597fc7,
        0xc6e00bf3, 0xd5a79147, 0x06ca6351, 0x14292967, 0x27b70a85, 0x2e1b2138, 0x4d2c6dfc,
        0x53380d13, 0x650a7354, 0x766a0abb, 0x81c2c92e, 0x92722c85, 0xa2bfe8a1, 0xa81a664b,
        0xc24b8b70, 0xc76c51a3, 0xd192e819, 0xd6990624, 0xf40e3585, 0x106aa070, 0x19a4c116,
        0x1e376c08, 0x2748774c, 0x34b0bcb5, 0x391c0cb3, 0x4ed8aa4a, 0x5b9cca4f, 0x682e6ff3,
        0x748f82ee, 0x78a5636f, 0x84c87814, 0x8cc70208, 0x90befffa, 0xa4506ceb, 0xbef9a3f7,
        0xc67178f2};
    std::uint32_t w[64];
    for (int i = 0; i < 16; ++i)
      w[i] = static_cast<std::uint32_t>(block_[4 * i]) << 24 |
             static_cast<std::uint32_t>(block_[4 * i + 1]) << 16 |
             static_cast<std::uint32_t>(block_[4 * i + 2]) << 8 |
             static_cast<std::uint32_t>(block_[4 * i + 3]);
    for (int i = 16; i < 64; ++i) {
      const std::uint32_t s0 = Rotr(w[i - 15], 7) ^ Rotr(w[i - 15], 18) ^ (w[i - 15] >> 3);
      const std::uint32_t s1 = Rotr(w[i - 2], 17) ^ Rotr(w[i - 2], 19) ^ (w[i - 2] >> 10);
      w[i] = w[i - 16] + s0 + w[i - 7] + s1;
    }
    std::uint32_t a = h_[0], b = h_[1], c = h_[2], d = h_[3], e = h_[4], f = h_[5], g = h_[6],
                  h = h_[7];
    for (int i = 0; i < 64; ++i) {
      const std::uint32_t s1 = Rotr(e, 6) ^ Rotr(e, 11) ^ Rotr(e, 25);
      const std::uint32_t ch = (e & f) ^ (~e & g);
      const std::uint32_t t1 = h + s1 + ch + k[i] + w[i];
      const std::uint32_t s0 = Rotr(a, 2) ^ Rotr(a, 13) ^ Rotr(a, 22);
      const std::uint32_t maj = (a & b) ^ (a & c) ^ (b & c);
      const std::uint32_t t2 = s0 + maj;
      h = g;
      g = f;
      f = e;
      e = d + t1;
      d = c;
      c = b;
      b = a;
      a = t1 + t2;
    }
    h_[0] += a;
    h_[1] += b;
    h_[2] += c;
    h_[3] += d;
    h_[4] += e;
    h_[5] += f;
    h_[6] += g;
    h_[7] += h;
  }

  std::uint32_t h_[8] = {0x6a09e667, 0xbb67ae85, 0x3c6ef372, 0xa54ff53a,
                         0x510e527f, 0x9b05688c, 0x1f83d9ab, 0x5be0cd19};
  unsigned char block_[64] = {};
  std::size_t used_ = 0;
  std::uint64_t length_ = 0;
};

// ---------------------------------------------------------------------------------------------
// The Taylor helpers of the generated header, emitted only when used (F_u) or always (MLP).

// exp(-a), a >= 0, for SigmoidPair(): std::exp in double headers.
const char* const kExpOfNegativeDouble = R"(// exp(-a) for a >= 0 (NaN gives NaN).
inline Scalar ExpOfNegative(Scalar a) noexcept { return std::exp(-a); }

)";

// In float headers, exp(-a) in float arithmetic without libm: newlib's expf (fdlibm) costs ~64
// instructions a call on a Cortex-M4F, ~30 % of an evaluation (bench/README.md). The
// polynomial: near-minimax (Chebyshev) fit of (exp(r) - 1 - r) / r^2 on [-ln2/2, ln2/2] with
// float coefficients, relative error 1e-8 before rounding, evaluated in Estrin's form (with
// VFMA's accumulating form, a Horner step costs a register copy too); exhaustively over every
// float a in [0, 87.3] the result is within 1.08 ulp of exp(-a) without FMA contraction and
// 1.05 ulp with it (std::exp: 0.5 ulp).
// The blocked form's (HION_CODEGEN_BLOCKED_LAYERS 1, Cortex-M): 2^-k from a table.
const char* const kExpOfNegativeFloat = R"(#if HION_CODEGEN_BLOCKED_LAYERS
// 2^-k, k = 0..126: the scale of ExpOfNegative().
inline constexpr float kExp2Negative[127] = {
    1.0f, 0x1p-1f, 0x1p-2f, 0x1p-3f, 0x1p-4f, 0x1p-5f, 0x1p-6f, 0x1p-7f, 0x1p-8f, 0x1p-9f,
    0x1p-10f, 0x1p-11f, 0x1p-12f, 0x1p-13f, 0x1p-14f, 0x1p-15f, 0x1p-16f, 0x1p-17f, 0x1p-18f,
    0x1p-19f, 0x1p-20f, 0x1p-21f, 0x1p-22f, 0x1p-23f, 0x1p-24f, 0x1p-25f, 0x1p-26f, 0x1p-27f,
    0x1p-28f, 0x1p-29f, 0x1p-30f, 0x1p-31f, 0x1p-32f, 0x1p-33f, 0x1p-34f, 0x1p-35f, 0x1p-36f,
    0x1p-37f, 0x1p-38f, 0x1p-39f, 0x1p-40f, 0x1p-41f, 0x1p-42f, 0x1p-43f, 0x1p-44f, 0x1p-45f,
    0x1p-46f, 0x1p-47f, 0x1p-48f, 0x1p-49f, 0x1p-50f, 0x1p-51f, 0x1p-52f, 0x1p-53f, 0x1p-54f,
    0x1p-55f, 0x1p-56f, 0x1p-57f, 0x1p-58f, 0x1p-59f, 0x1p-60f, 0x1p-61f, 0x1p-62f, 0x1p-63f,
    0x1p-64f, 0x1p-65f, 0x1p-66f, 0x1p-67f, 0x1p-68f, 0x1p-69f, 0x1p-70f, 0x1p-71f, 0x1p-72f,
    0x1p-73f, 0x1p-74f, 0x1p-75f, 0x1p-76f, 0x1p-77f, 0x1p-78f, 0x1p-79f, 0x1p-80f, 0x1p-81f,
    0x1p-82f, 0x1p-83f, 0x1p-84f, 0x1p-85f, 0x1p-86f, 0x1p-87f, 0x1p-88f, 0x1p-89f, 0x1p-90f,
    0x1p-91f, 0x1p-92f, 0x1p-93f, 0x1p-94f, 0x1p-95f, 0x1p-96f, 0x1p-97f, 0x1p-98f, 0x1p-99f,
    0x1p-100f, 0x1p-101f, 0x1p-102f, 0x1p-103f, 0x1p-104f, 0x1p-105f, 0x1p-106f, 0x1p-107f,
    0x1p-108f, 0x1p-109f, 0x1p-110f, 0x1p-111f, 0x1p-112f, 0x1p-113f, 0x1p-114f, 0x1p-115f,
    0x1p-116f, 0x1p-117f, 0x1p-118f, 0x1p-119f, 0x1p-120f, 0x1p-121f, 0x1p-122f, 0x1p-123f,
    0x1p-124f, 0x1p-125f, 0x1p-126f};

// exp(-a) for a >= 0 in float arithmetic, without libm (a libm expf may work in double, or
// cost several times this): a = k ln2 - r with |r| <= ln2/2 (ln2 in two parts, so k ln2 is
// exact), exp(r) = 1 + r + r^2 q(r) with q of degree 4 (near-minimax, relative error 1e-8
// before rounding; the result is within 1.1 ulp of exp(-a)), times 2^-k from the table. Where
// exp(-a) < 2^-126 it returns 0 (std::exp: a subnormal); NaN gives NaN.
inline float ExpOfNegative(float a) noexcept {
  if (!(a <= 0x1.5d589ep+6f)) return a > 0.0f ? 0.0f : a;  // a > -ln(2^-126), or NaN
  const int k = static_cast<int>(a * 0x1.715476p+0f + 0.5f);  // round(a / ln2), in [0, 126]
  const float kf = static_cast<float>(k);
  const float r = (kf * 0x1.62e4p-1f - a) + kf * 0x1.7f7d1cp-20f;  // k ln2 - a
  const float r2 = r * r;
  const float q = (0x1.5554dep-3f * r + 0.5f) +
                  r2 * ((0x1.120b62p-7f * r + 0x1.55551ap-5f) + 0x1.6d10fcp-10f * r2);
  return (1.0f + (r + r2 * q)) * kExp2Negative[k];
}
#else
// Bit casts between float and its IEEE-754 binary32 bits (what C++20's std::bit_cast does; a
// fixed-size memcpy compiles to a register move). Binary32 is float, named by its literal so
// that it stays float where a copy of this header replaces the word float by another scalar
// type, and memcpy is called after a using-declaration because that copy refuses qualified
// std:: calls it does not know (bench/cmake/counting_header.cmake).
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
#endif
// The same for any other scalar type (std::exp), should Scalar be replaced by one.
template <class T>
inline T ExpOfNegative(const T& a) noexcept {
  return std::exp(-a);
}

)";

const char* const kMlpHelpers = R"(// s = sigmoid(x) and r = sigmoid(-x) = 1 - s without cancellation, from one exponential:
// exp(-|x|) lies in (0, 1], so it cannot overflow, and both tails keep full relative precision.
inline void SigmoidPair(Scalar x, Scalar* s, Scalar* r) noexcept {
  const Scalar e = ExpOfNegative(std::fabs(x));
  const Scalar high = Scalar(1) / (Scalar(1) + e);  // sigmoid(|x|)
  const Scalar low = e * high;                      // sigmoid(-|x|)
  const bool positive = x >= Scalar(0);
  *s = positive ? high : low;
  *r = positive ? low : high;
}

)";

// After the Silu() overloads (SiluHelper()), which SiluRows() must see. Both forms.
const char* const kMlpRowHelpers = R"(template <std::size_t Rows, std::size_t N>
inline void SiluRows(Scalar (&x)[Rows][N]) noexcept {
  for (std::size_t r = 0; r < Rows; ++r) Silu(x[r]);
}

// h += f (the skip connection around a residual block), element by element: for either layout.
template <std::size_t Rows, std::size_t N>
inline void AddTo(Scalar (&h)[Rows][N], const Scalar (&f)[Rows][N]) noexcept {
  for (std::size_t r = 0; r < Rows; ++r)
    for (std::size_t m = 0; m < N; ++m) h[r][m] += f[r][m];
}

)";

// The blocked form's entry layer (HION_CODEGEN_BLOCKED_LAYERS 1; Linear() follows it).
const char* const kBlockedHelpers = R"(// The state generator's entry layer, W (t_hat, x_o, x_r) + b: as series, t_hat + e has the
// coefficients (t_hat, 1, 0, ...) and the other inputs are constants, so row r's series is
// (W[r] x + b[r], W[r][0], 0, ...), N coefficients. Each finished row goes to store(r, series)
// (see Linear()).
template <std::size_t N, std::size_t Out, std::size_t In, class Store>
inline void LinearTimeInput(const Scalar (&w)[Out * In], const Scalar (&b)[Out],
                            const Scalar (&x)[In], Store&& store) noexcept {
  for (std::size_t r = 0; r < Out; ++r) {
    const Scalar* row = w + r * In;
    Scalar acc = row[0] * x[0];
    for (std::size_t c = 1; c < In; ++c) acc += row[c] * x[c];
    Scalar y[N] = {};
    y[0] = acc + b[r];
    if constexpr (N > 1) y[1] = row[0];
    store(r, y);
  }
}

)";

// The host form (HION_CODEGEN_BLOCKED_LAYERS 0): activations coefficient-major (x[m][r]: the
// m-th coefficient of row r) and weights transposed (k...T arrays, In x Out), so that every loop
// runs over the rows of a layer with the same operation for each and vectorises across them;
// each row's sums and recurrences are the blocked form's, operation for operation. Rows are
// padded with zeros to a multiple of a 16-byte vector (Padded()), so that no row is left
// over for scalar code; padding rows are computed but never read as inputs.
const char* const kHostHelpers = R"(// The state generator's entry layer (see LinearTimeInput()), coefficient-major: y[0] = W x + b,
// y[1] = W's first column (the weights of t_hat), y[m] = 0 for m >= 2. wt is W transposed and
// b the bias, both padded with zeros to Out rows (see LinearColumns()).
template <std::size_t N, std::size_t Out, std::size_t In>
inline void LinearTimeInputColumns(const Scalar (&wt)[In * Out], const Scalar (&b)[Out],
                                   const Scalar (&x)[In], Scalar (&y)[N][Out]) noexcept {
  Scalar acc[Out];
  for (std::size_t r = 0; r < Out; ++r) acc[r] = wt[r] * x[0];
  for (std::size_t c = 1; c < In; ++c)
    for (std::size_t r = 0; r < Out; ++r) acc[r] += wt[c * Out + r] * x[c];
  for (std::size_t r = 0; r < Out; ++r) y[0][r] = acc[r] + b[r];
  if constexpr (N > 1)
    for (std::size_t r = 0; r < Out; ++r) y[1][r] = wt[r];
  for (std::size_t m = 2; m < N; ++m)
    for (std::size_t r = 0; r < Out; ++r) y[m][r] = Scalar(0);
}

// In place: Silu() (or SiluLinearArgument()) of every row of a coefficient-major layer, the
// rows side by side.
template <std::size_t N, std::size_t Rows>
inline void SiluColumns(Scalar (&x)[N][Rows]) noexcept {
  for (std::size_t r = 0; r < Rows; ++r) {
    Scalar a[N];
    for (std::size_t m = 0; m < N; ++m) a[m] = x[m][r];
    Silu(a);
    for (std::size_t m = 0; m < N; ++m) x[m][r] = a[m];
  }
}
template <std::size_t N, std::size_t Rows>
inline void SiluLinearArgumentColumns(Scalar (&x)[N][Rows]) noexcept {
  for (std::size_t r = 0; r < Rows; ++r) {
    Scalar a[N];
    for (std::size_t m = 0; m < N; ++m) a[m] = x[m][r];
    SiluLinearArgument(a);
    for (std::size_t m = 0; m < N; ++m) x[m][r] = a[m];
  }
}

// y[j][i] = x[i][j] for j < C: between the networks' row-major series and the host form's
// coefficient-major (and padded) layout.
template <std::size_t A, std::size_t B, std::size_t C>
inline void Transpose(const Scalar (&x)[A][B], Scalar (&y)[C][A]) noexcept {
  static_assert(C <= B, "y has more rows than x has columns");
  for (std::size_t i = 0; i < A; ++i)
    for (std::size_t j = 0; j < C; ++j) y[j][i] = x[i][j];
}

)";

struct Helper {
  const char* name;
  std::vector<const char*> needs;
  const char* text;
};

// Series rules for F_u (runtime/include/hion/taylor.h, DESIGN.md §4), keyed by name.
const std::vector<Helper>& SeriesHelpers() {
  static const std::vector<Helper> helpers = {
      {"Neg", {}, R"(template <std::size_t N>
inline void Neg(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) y[m] = -a[m];
}
)"},
      {"Add", {}, R"(template <std::size_t N>
inline void Add(const Scalar (&a)[N], const Scalar (&b)[N], Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) y[m] = a[m] + b[m];
}
)"},
      {"Sub", {}, R"(template <std::size_t N>
inline void Sub(const Scalar (&a)[N], const Scalar (&b)[N], Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) y[m] = a[m] - b[m];
}
)"},
      {"AddConstant", {}, R"(template <std::size_t N>
inline void AddConstant(const Scalar (&a)[N], Scalar c, Scalar (&y)[N]) noexcept {
  y[0] = a[0] + c;
  for (std::size_t m = 1; m < N; ++m) y[m] = a[m];
}
)"},
      {"ConstantMinus", {}, R"(template <std::size_t N>
inline void ConstantMinus(Scalar c, const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  y[0] = c - a[0];
  for (std::size_t m = 1; m < N; ++m) y[m] = -a[m];
}
)"},
      {"Scale", {}, R"(template <std::size_t N>
inline void Scale(const Scalar (&a)[N], Scalar c, Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) y[m] = c * a[m];
}
)"},
      {"DivideByConstant", {}, R"(template <std::size_t N>
inline void DivideByConstant(const Scalar (&a)[N], Scalar c, Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) y[m] = a[m] / c;
}
)"},
      {"Mul", {}, R"(// Cauchy product: y_m = sum_{j=0..m} a_j b_{m-j}.
template <std::size_t N>
inline void Mul(const Scalar (&a)[N], const Scalar (&b)[N], Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) {
    Scalar sum = a[0] * b[m];
    for (std::size_t j = 1; j <= m; ++j) sum += a[j] * b[m - j];
    y[m] = sum;
  }
}
)"},
      {"Div", {}, R"(// Quotient: y_m = (a_m - sum_{j=0..m-1} y_j b_{m-j}) / b_0.
template <std::size_t N>
inline void Div(const Scalar (&a)[N], const Scalar (&b)[N], Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) {
    Scalar sum = a[m];
    for (std::size_t j = 0; j < m; ++j) sum -= y[j] * b[m - j];
    y[m] = sum / b[0];
  }
}
)"},
      {"ConstantDivide", {}, R"(// c / b as a series: Div() with a = (c, 0, 0, ...).
template <std::size_t N>
inline void ConstantDivide(Scalar c, const Scalar (&b)[N], Scalar (&y)[N]) noexcept {
  y[0] = c / b[0];
  for (std::size_t m = 1; m < N; ++m) {
    Scalar sum = -(y[0] * b[m]);
    for (std::size_t j = 1; j < m; ++j) sum -= y[j] * b[m - j];
    y[m] = sum / b[0];
  }
}
)"},
      {"Exp", {}, R"(// exp: y' = y a'.
template <std::size_t N>
inline void Exp(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  y[0] = std::exp(a[0]);
  if constexpr (N > 1) {
    for (std::size_t m = 1; m < N; ++m) {
      Scalar sum = a[1] * y[m - 1];
      for (std::size_t j = 2; j <= m; ++j) sum += static_cast<Scalar>(j) * a[j] * y[m - j];
      y[m] = sum * kInverse[m];
    }
  }
}
)"},
      {"Log", {}, R"(// log: a y' = a'.
template <std::size_t N>
inline void Log(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  y[0] = std::log(a[0]);
  for (std::size_t m = 1; m < N; ++m) {
    Scalar sum = static_cast<Scalar>(m) * a[m];
    for (std::size_t j = 1; j < m; ++j) sum -= static_cast<Scalar>(j) * y[j] * a[m - j];
    y[m] = sum / (static_cast<Scalar>(m) * a[0]);
  }
}
)"},
      {"Sigmoid", {}, R"(// sigmoid: s' = s (1 - s) a' (see Silu()).
template <std::size_t N>
inline void Sigmoid(const Scalar (&a)[N], Scalar (&s)[N]) noexcept {
  Scalar r0;
  SigmoidPair(a[0], &s[0], &r0);
  if constexpr (N > 1) {
    Scalar w[N - 1];
    w[0] = s[0] * r0;
    const Scalar d0 = r0 - s[0];
    for (std::size_t m = 1; m < N; ++m) {
      Scalar sum = a[1] * w[m - 1];
      for (std::size_t j = 2; j <= m; ++j) sum += static_cast<Scalar>(j) * a[j] * w[m - j];
      s[m] = sum * kInverse[m];
      if (m + 1 < N) {
        Scalar ws = d0 * s[m];
        for (std::size_t j = 1; j < m; ++j) ws -= s[j] * s[m - j];
        w[m] = ws;
      }
    }
  }
}
)"},
      {"Tanh", {}, R"(// tanh: y' = (1 - y^2) a', with 1 - y_0^2 = 4 s(2 a_0) s(-2 a_0) (no cancellation).
template <std::size_t N>
inline void Tanh(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  y[0] = std::tanh(a[0]);
  if constexpr (N > 1) {
    Scalar w[N - 1];
    Scalar sp, sn;
    SigmoidPair(Scalar(2) * a[0], &sp, &sn);
    w[0] = Scalar(4) * sp * sn;
    for (std::size_t m = 1; m < N; ++m) {
      Scalar sum = a[1] * w[m - 1];
      for (std::size_t j = 2; j <= m; ++j) sum += static_cast<Scalar>(j) * a[j] * w[m - j];
      y[m] = sum * kInverse[m];
      if (m + 1 < N) {
        Scalar ws = Scalar(-2) * y[0] * y[m];
        for (std::size_t j = 1; j < m; ++j) ws -= y[j] * y[m - j];
        w[m] = ws;
      }
    }
  }
}
)"},
      {"SinCos", {}, R"(// sin and cos together: s' = c a', c' = -s a'.
template <std::size_t N>
inline void SinCos(const Scalar (&a)[N], Scalar (&s)[N], Scalar (&c)[N]) noexcept {
  s[0] = std::sin(a[0]);
  c[0] = std::cos(a[0]);
  if constexpr (N > 1) {
    for (std::size_t m = 1; m < N; ++m) {
      Scalar ss = a[1] * c[m - 1];
      Scalar cc = a[1] * s[m - 1];
      for (std::size_t j = 2; j <= m; ++j) {
        ss += static_cast<Scalar>(j) * a[j] * c[m - j];
        cc += static_cast<Scalar>(j) * a[j] * s[m - j];
      }
      s[m] = ss * kInverse[m];
      c[m] = -cc * kInverse[m];
    }
  }
}
)"},
      {"Sin", {"SinCos"}, R"(template <std::size_t N>
inline void Sin(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  if constexpr (N == 1) {
    y[0] = std::sin(a[0]);
  } else {
    Scalar c[N];
    SinCos(a, y, c);
  }
}
)"},
      {"Cos", {"SinCos"}, R"(template <std::size_t N>
inline void Cos(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  if constexpr (N == 1) {
    y[0] = std::cos(a[0]);
  } else {
    Scalar s[N];
    SinCos(a, s, y);
  }
}
)"},
      {"Pow", {"Mul"}, R"(// a^n, n >= 0, by repeated squaring (as hion::pow(Taylor, int)).
template <std::size_t N>
inline void Pow(const Scalar (&a)[N], int n, Scalar (&y)[N]) noexcept {
  Scalar base[N], t[N];
  for (std::size_t m = 0; m < N; ++m) {
    base[m] = a[m];
    y[m] = Scalar(0);
  }
  y[0] = Scalar(1);
  while (n > 0) {
    if (n & 1) {
      Mul(y, base, t);
      for (std::size_t m = 0; m < N; ++m) y[m] = t[m];
    }
    n >>= 1;
    if (n > 0) {
      Mul(base, base, t);
      for (std::size_t m = 0; m < N; ++m) base[m] = t[m];
    }
  }
}
)"},
  };
  return helpers;
}

// ---------------------------------------------------------------------------------------------
// Networks

// One generator network's layers, sliced from its flat parameter array (mlp.h layout).
struct Layer {
  int out = 0, in = 0;
  std::vector<double> weight;  // out x in, row-major
  std::vector<double> bias;
};

std::vector<Layer> SliceLayers(const model::NetworkSpec& net, int in, int out,
                               const std::vector<double>& params) {
  std::vector<std::pair<int, int>> shapes;
  const int w = net.width, e = net.width / 2;
  shapes.emplace_back(w, in);
  for (int i = 0; i < net.blocks * net.depth; ++i) shapes.emplace_back(w, w);
  shapes.emplace_back(e, w);
  shapes.emplace_back(out, e);
  std::vector<Layer> layers;
  std::size_t p = 0;
  for (const auto& [rows, cols] : shapes) {
    Layer layer;
    layer.out = rows;
    layer.in = cols;
    const auto n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
    layer.weight.assign(params.begin() + static_cast<std::ptrdiff_t>(p),
                        params.begin() + static_cast<std::ptrdiff_t>(p + n));
    p += n;
    layer.bias.assign(params.begin() + static_cast<std::ptrdiff_t>(p),
                      params.begin() + static_cast<std::ptrdiff_t>(p + static_cast<std::size_t>(rows)));
    p += static_cast<std::size_t>(rows);
    layers.push_back(std::move(layer));
  }
  return layers;
}

long long ParamCount(const model::NetworkSpec& net, int in, int out) {
  const long long w = net.width, e = net.width / 2;
  return (in * w + w) + static_cast<long long>(net.blocks) * net.depth * (w * w + w) +
         (w * e + e) + (e * out + out);
}

// ---------------------------------------------------------------------------------------------
// The header

class HeaderWriter {
 public:
  HeaderWriter(const model::WeightsFile& weights, const SystemModel& system,
               const Options& options)
      : w_(weights), sys_(system), opt_(options) {
    p_ = system.primitives;
    k_ = system.order;
    n_ = system.states;
    m_ = system.controls;
    r_ = static_cast<int>(weights.problem.cost.referenced.size());
    degree_ = options.degree;
    control_degree_ = degree_ - k_;
    nc_ = degree_ + 1;
    nu_ = control_degree_ + 1;
    state_in_ = 1 + n_ + r_;
    costate_in_ = 1 + n_ + r_ + (n_ + p_) + m_;
    for (int i = 0; i < p_; ++i)
      invariant_.push_back(weights.problem.invariant[static_cast<std::size_t>(i)] &&
                           system.invariant[static_cast<std::size_t>(i)]);
    qualified_ = "::" + options.name_space;
  }

  bool Write(std::string* header, std::string* error) {
    if (!CheckControlGraph(error)) return false;
    Preamble();
    Sizes();
    Metadata();
    OutputStruct();
    out_ += "namespace detail {\n\n";
    Tables();
    out_ += opt_.scalar == ScalarType::kFloat ? kExpOfNegativeFloat : kExpOfNegativeDouble;
    out_ += kMlpHelpers;
    SiluHelper(nc_, /*linear_argument=*/false);
    if (opt_.costate && nu_ != nc_) SiluHelper(nu_, /*linear_argument=*/false);
    SiluHelper(nc_, /*linear_argument=*/true);
    out_ += kMlpRowHelpers;
    out_ += "#if HION_CODEGEN_BLOCKED_LAYERS\n";
    out_ += kBlockedHelpers;
    LinearHelper(nc_);
    if (opt_.costate && nu_ != nc_) LinearHelper(nu_);
    out_ += "#else\n";
    out_ += kHostHelpers;
    std::set<int> rows;  // the host form's layer sizes, padded
    for (const int r : {w_.state_network.width, w_.state_network.width / 2, p_})
      rows.insert(Padded(r));
    if (opt_.costate)
      for (const int r : {w_.costate_network.width, w_.costate_network.width / 2, n_})
        rows.insert(Padded(r));
    for (const int r : rows) HostLinearHelper(r);
    out_ += "#endif\n\n";
    FuHelpers();
    Network("State", "state generator", w_.state_network, state_in_, p_, w_.state_params, nc_,
            /*time_input=*/true);
    if (opt_.costate)
      Network("Costate", "co-state generator", w_.costate_network, costate_in_, n_,
              w_.costate_params, nu_, /*time_input=*/false);
    out_ += "}  // namespace detail\n\n";
    EvaluateFunction();
    ModelStruct();
    out_ += "}  // namespace " + opt_.name_space + "\n\n#endif  // " + Guard() + "\n";
    *header = std::move(out_);
    return true;
  }

 private:
  std::string Lit(double v) const { return Literal(v, opt_.scalar); }
  std::string ScalarName() const { return opt_.scalar == ScalarType::kFloat ? "float" : "double"; }

  std::string Guard() const {
    std::string g = "HION_GENERATED_";
    for (std::size_t i = 0; i < opt_.name_space.size(); ++i) {
      const char c = opt_.name_space[i];
      if (c == ':') {
        g += '_';  // "::" -> "_": no "__", which is reserved
        ++i;
      } else {
        g += static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
      }
    }
    return g + "_HPP_";
  }

  // F_u nodes the outputs need, and a non-finite folded constant is an error.
  bool CheckControlGraph(std::string* error) {
    const auto& nodes = sys_.tape.nodes();
    needed_.assign(nodes.size(), false);
    for (const int c : sys_.control) needed_[static_cast<std::size_t>(c)] = true;
    for (std::size_t i = nodes.size(); i-- > 0;) {
      if (!needed_[i]) continue;
      const Node& node = nodes[i];
      if (node.a >= 0) needed_[static_cast<std::size_t>(node.a)] = true;
      if (node.b >= 0) needed_[static_cast<std::size_t>(node.b)] = true;
      if (node.op == Op::kConstant && !FitsScalar(node.value, opt_.scalar)) {
        *error = "the control definition F_u of " + sys_.name + " with this file's constants "
                 "contains a constant that is not finite in " + ScalarName() + " (" +
                 ShortestDecimal(node.value) + ")";
        return false;
      }
      if (node.op == Op::kInput && (node.n < 0 || node.n > p_ * (k_ + 1))) {
        *error = "internal: F_u of " + sys_.name + " reads an unknown input";
        return false;
      }
    }
    return true;
  }

  // ---- header comment and includes ----------------------------------------------------------

  std::string NetworkSummary(const model::NetworkSpec& net, int in, int out) const {
    const std::string w = Str(net.width);
    std::string s = Str(in) + " -> " + w;
    if (net.blocks > 0)
      s += " -> " + Str(net.blocks) + " x [h + " + Str(net.depth) + " x (" + w + " -> " + w + ")]";
    return s + " -> " + Str(net.width / 2) + " -> " + Str(out) + ", SiLU, " +
           Str(ParamCount(net, in, out)) + " parameters";
  }

  void Preamble() {
    const std::string source = opt_.source_name.empty() ? "(in-memory weights)" : opt_.source_name;
    std::string flags = "--scalar " + ScalarName() + " --namespace " + opt_.name_space +
                        " --derivatives " + Str(degree_) + (opt_.costate ? " --costate" : "");
    out_ += "// Generated by hion-codegen " + std::string(kGeneratorVersion) + " from " +
            CommentSafe(source) + ". Do not edit: regenerate.\n";
    if (!opt_.source_sha256.empty())
      out_ += "// SHA-256 of the weights file: " + opt_.source_sha256 + "\n";
    out_ += "// Options: " + CommentSafe(flags) + "\n";
    out_ += "//\n// A T-mano controller (Rivera & Sun; runtime/include/hion/tmano.h) for the system\n// \"" +
            sys_.name + "\", t_f = " + ShortestDecimal(w_.problem.horizon) + " s, in " + ScalarName() +
            R"(. One call
//
//   )" + opt_.name_space + R"(::Output out;
//   )" + opt_.name_space + R"(::Evaluate(t_hat, x_o, x_r, &out);   // t_hat in [0, kHorizon]
//
// gives the plan from the observed state x_o towards the reference x_r at the elapsed time
// t_hat since the observation: the predicted state out.state (x_h), its primitives' time
// derivatives up to order kDegree (out.state_derivative[d][i]), the control out.control[0]
// (u_h) with its derivatives up to order kControlDegree)" +
            std::string(opt_.costate ? ",\n// and the co-state out.costate (lambda_h)" : "") + R"(.
// Model is the same as a type, with Plan() for hion::RecedingController.
//
// Stages, written out in Taylor-mode arithmetic in t_hat (normalised coefficients c_m =
// f^(m)/m!) for exactly the degrees needed: invariant mask, state generator, Taylor operator
// q = sum_{n<k} x_o^(n) t^n / n! + N(t) t^k (so x_h(0) = x_o for any weights), control
// definition u = F_u(q, q', ..., q^(k)) recorded from the system header)" +
            std::string(opt_.costate ? ", co-state\n// generator" : "") + R"(.
//   state generator:    )" + NetworkSummary(w_.state_network, state_in_, p_) + "\n";
    if (opt_.costate)
      out_ += "//   co-state generator: " + NetworkSummary(w_.costate_network, costate_in_, n_) +
              "\n";
    out_ += R"(//
// Self-contained by choice: one file to drop into a firmware project. It depends on <array>,
// <cmath>, <cstddef>, <cstdint> and <cstring> only; no heap, no exceptions, no RTTI, no
// iostream, no Eigen, no Hion runtime header. Weights are `inline constexpr` arrays (read-only
// data, in flash on a microcontroller; no static constructors), written as hexadecimal
// literals that are the file's doubles exactly)" +
            std::string(opt_.scalar == ScalarType::kFloat ? ", rounded once to float" : "") +
            R"(.
// Evaluate() is reentrant and keeps its work on the stack.
#ifndef )" + Guard() + "\n#define " +
            Guard() + R"(

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>

// 1: the layers compute their rows in blocks and activate each row as it is finished (fewest
// instructions without SIMD: for in-order cores, the default on ARM's M profile, Cortex-M); 0:
// activations coefficient-major and weights transposed, every step a loop over the rows of a
// layer that compilers vectorise (SSE2: 4 float rows per instruction; the default elsewhere).
// The same operations in the same order, so the same results. Define it before the first
// generated header to choose.
#ifndef HION_CODEGEN_BLOCKED_LAYERS
#if defined(__ARM_ARCH_PROFILE) && __ARM_ARCH_PROFILE == 'M'
#define HION_CODEGEN_BLOCKED_LAYERS 1
#else
#define HION_CODEGEN_BLOCKED_LAYERS 0
#endif
#endif

namespace )" + opt_.name_space + " {\n\n";
  }

  // ---- sizes and metadata --------------------------------------------------------------------

  void Sizes() {
    out_ += "// ---- sizes ---------------------------------------------------------------------\n\n";
    out_ += "using Scalar = " + ScalarName() + ";\n";
    out_ += "inline constexpr int kPrimitives = " + Str(p_) + ";  ///< p: primitive states q_i\n";
    out_ += "inline constexpr int kOrder = " + Str(k_) + ";  ///< k: ODE order in each primitive\n";
    out_ += "inline constexpr int kStates = " + Str(n_) +
            ";  ///< n = p k: x = (q, q', ..., q^(k-1)), derivative-major\n";
    out_ += "inline constexpr int kControls = " + Str(m_) + ";  ///< m\n";
    out_ += "inline constexpr int kReferenced = " + Str(r_) +
            ";  ///< R: references x_r[j] target x[kReferencedStates[j]]\n";
    out_ += "inline constexpr int kDegree = " + Str(degree_) +
            ";  ///< K: derivatives of q up to this order\n";
    out_ += "inline constexpr int kControlDegree = " + Str(control_degree_) +
            ";  ///< K - k: derivatives of u (and lambda)\n";
    out_ += std::string("inline constexpr bool kWithCostate = ") +
            (opt_.costate ? "true" : "false") + ";\n\n";
  }

  std::string DoubleLiteral(double v) const {
    return Literal(v, ScalarType::kDouble);
  }

  std::string DoubleArray(const std::vector<double>& v) const {
    std::vector<std::string> items;
    for (const double x : v) items.push_back(DoubleLiteral(x));
    std::string s;
    for (std::size_t i = 0; i < items.size(); ++i) s += (i ? ", " : "") + items[i];
    return s;
  }

  void Metadata() {
    const model::ProblemSpec& problem = w_.problem;
    out_ += "// ---- what the model is ---------------------------------------------------------\n\n";
    out_ += "inline constexpr char kSystemName[] = \"" + EscapeString(sys_.name) + "\";\n";
    out_ += "inline constexpr Scalar kHorizon = " + Lit(problem.horizon) + ";  ///< t_f, s (" +
            ShortestDecimal(problem.horizon) + ")\n";
    std::string mask;
    for (int i = 0; i < p_; ++i) mask += std::string(i ? ", " : "") + (invariant_[static_cast<std::size_t>(i)] ? "true" : "false");
    out_ += "/// Invariant mask (paper Theorem 2): primitives shifted to 0 before the networks.\n";
    out_ += "inline constexpr std::array<bool, kPrimitives> kInvariant{{" + mask + "}};\n";
    std::string referenced;
    for (int j = 0; j < r_; ++j)
      referenced += (j ? ", " : "") + Str(problem.cost.referenced[static_cast<std::size_t>(j)]);
    out_ += "inline constexpr std::array<int, kReferenced> kReferencedStates{{" + referenced +
            "}};\n\n";

    out_ += "/// A constant of the system's dynamics, as the weights file gives it.\n";
    out_ += "struct NamedConstant {\n  const char* name;\n  double value;\n};\n";
    std::vector<std::string> constants;
    for (const auto& [name, value] : sys_.constants)
      constants.push_back("{\"" + EscapeString(name) + "\", " + DoubleLiteral(value) + "}");
    out_ += "inline constexpr int kNumConstants = " + Str(static_cast<long long>(constants.size())) +
            ";\n";
    out_ += "inline constexpr std::array<NamedConstant, kNumConstants> kConstants{";
    if (!constants.empty()) {
      out_ += "{\n";
      for (std::size_t i = 0; i < constants.size(); ++i)
        out_ += "    " + constants[i] + (i + 1 < constants.size() ? "," : "") + "  // " +
                CommentSafe(sys_.constants[i].first) + " = " +
                ShortestDecimal(sys_.constants[i].second) + "\n";
      out_ += "}";
    }
    out_ += "};\n\n";

    out_ += "/// The Lagrangian the model was trained for: L = sum_i kStateWeight[i] x_i^2\n"
            "/// + sum_j kErrorWeight[j] (x[kReferencedStates[j]] - x_r[j])^2 + sum_c kControlWeight[c] u_c^2.\n";
    out_ += "inline constexpr std::array<double, kStates> kStateWeight{{" +
            DoubleArray(problem.cost.state_weight) + "}};\n";
    out_ += "inline constexpr std::array<double, kReferenced> kErrorWeight{{" +
            DoubleArray(problem.cost.error_weight) + "}};\n";
    out_ += "inline constexpr std::array<double, kControls> kControlWeight{{" +
            DoubleArray(problem.cost.control_weight) + "}};\n\n";

    out_ += "/// Where training drew inputs from: x_o[i] ~ kObserved[i], x_r[j] = x_o[kReferencedStates[j]]\n"
            "/// + kReferenceNoise[j]; uniform on [a, b) or normal with mean a and deviation b.\n";
    out_ += "struct Distribution {\n  bool uniform;\n  double a;\n  double b;\n};\n";
    const auto distributions = [&](const std::vector<model::Distribution>& ds) {
      std::string s;
      for (std::size_t i = 0; i < ds.size(); ++i)
        s += std::string(i ? ", " : "") + "{" +
             (ds[i].kind == model::Distribution::Kind::kUniform ? "true" : "false") + ", " +
             DoubleLiteral(ds[i].a) + ", " + DoubleLiteral(ds[i].b) + "}";
      return s;
    };
    out_ += "inline constexpr std::array<Distribution, kStates> kObserved{{" +
            distributions(problem.sampling.observed) + "}};\n";
    out_ += "inline constexpr std::array<Distribution, kReferenced> kReferenceNoise{{" +
            distributions(problem.sampling.reference_noise) + "}};\n\n";

    out_ += "inline constexpr char kSourceName[] = \"" + EscapeString(opt_.source_name) + "\";\n";
    out_ += "inline constexpr char kSourceSha256[] = \"" + EscapeString(opt_.source_sha256) +
            "\";\n";
    out_ += "inline constexpr char kGeneratorVersion[] = \"" + std::string(kGeneratorVersion) +
            "\";\n";
    out_ += "inline constexpr int kTrainingIterations = " + Str(w_.provenance.iterations) + ";\n";
    const auto arch = [&](const char* name, const model::NetworkSpec& net, int in, int out) {
      out_ += std::string("/// ") + name + ": width, depth, blocks, parameters.\n";
      out_ += std::string("inline constexpr std::array<int, 4> k") + name + "Network{{" +
              Str(net.width) + ", " + Str(net.depth) + ", " + Str(net.blocks) + ", " +
              Str(ParamCount(net, in, out)) + "}};\n";
    };
    arch("StateGenerator", w_.state_network, state_in_, p_);
    arch("CostateGenerator", w_.costate_network, costate_in_, n_);
    out_ += "\n";
  }

  void OutputStruct() {
    out_ += R"(// ---- evaluation ----------------------------------------------------------------

/// What Evaluate() predicts at one elapsed time t_hat (time derivatives are in t_hat).
struct Output {
  /// x_h(t_hat): the predicted first-order state, derivative-major (q_0..q_{p-1}, q_0', ...).
  Scalar state[kStates];
  /// d-th time derivative of primitive i, d = 0..kDegree: [0] positions, [1] rates, ...
  Scalar state_derivative[kDegree + 1][kPrimitives];
  /// d-th time derivative of control c, d = 0..kControlDegree: control[0] is u_h(t_hat).
  Scalar control[kControlDegree + 1][kControls];
)";
    if (opt_.costate)
      out_ += R"(  /// d-th time derivative of the co-state, d = 0..kControlDegree: costate[0] is lambda_h.
  Scalar costate[kControlDegree + 1][kStates];
)";
    out_ += "};\n\n";
  }

  // ---- detail: tables, helpers, networks ---------------------------------------------------

  void Tables() {
    std::vector<std::string> inverse;
    for (int m = 0; m <= degree_; ++m) inverse.push_back(m == 0 ? Lit(0.0) : Lit(1.0 / m));
    out_ += "// 1/m for the Taylor recurrences (m y_m = ...), so that they multiply.\n";
    out_ += "inline constexpr Scalar kInverse[" + Str(degree_ + 1) + "] = {";
    for (std::size_t i = 0; i < inverse.size(); ++i) out_ += (i ? ", " : "") + inverse[i];
    out_ += "};\n\n";
  }

  // Silu() (linear_argument: SiluLinearArgument()) for series of n coefficients, written out:
  // the operations of the recurrence's loops in their order, with the indices fixed, so that
  // no optimisation level keeps a loop (at -O2 and -Os GCC keeps the loops of a template).
  void SiluHelper(int n, bool linear_argument) {
    const std::string nn = Str(n);
    const auto at = [](const char* array, int i) { return std::string(array) + "[" + Str(i) + "]"; };
    std::string& o = out_;
    if (linear_argument) {
      o += "// Silu() for an argument that is linear in the time offset (a_m = 0 for m >= 2), as in the\n"
           "// state generator's entry layer: the recurrences lose their inner sums.\n";
    } else {
      o += "// In place: a <- SiLU(a) = a sigmoid(a) for a series of " + nn + " normalised Taylor coefficient(s).\n"
           "// s' = w a' with w = s (1 - s) gives m s_m = sum_{j=1..m} j a_j w_{m-j}; w_0 = s(a_0) s(-a_0)\n"
           "// (not s_0 - s_0^2, which cancels to 0 for |a_0| >> 1), w_m = (1 - 2 s_0) s_m - sum s_j s_{m-j}.\n";
    }
    o += std::string("inline void ") + (linear_argument ? "SiluLinearArgument" : "Silu") +
         "(Scalar (&a)[" + nn + "]) noexcept {\n";
    o += "  Scalar s[" + nn + "];\n  Scalar r0;\n  SigmoidPair(a[0], &s[0], &r0);\n";
    if (n > 1) {
      o += "  Scalar w[" + Str(n - 1) + "];\n";
      o += "  w[0] = s[0] * r0;\n";
      if (n > 2) o += "  const Scalar d0 = r0 - s[0];  // 1 - 2 s_0, as accurate as s_0\n";
      for (int m = 1; m < n; ++m) {
        if (linear_argument) {
          o += "  " + at("s", m) + " = a[1] * " + at("w", m - 1) + " * " + at("kInverse", m) + ";\n";
        } else {
          std::vector<std::string> sum{"a[1] * " + at("w", m - 1)};
          for (int j = 2; j <= m; ++j)
            sum.push_back("+ " + Lit(j) + " * " + at("a", j) + " * " + at("w", m - j));
          sum.back() += ") * " + at("kInverse", m) + ";";
          o += SumLine("  " + at("s", m) + " = (", sum, " ", "");
        }
        if (m + 1 < n) {
          std::vector<std::string> ws{"d0 * " + at("s", m)};
          for (int j = 1; j < m; ++j) ws.push_back("- " + at("s", j) + " * " + at("s", m - j));
          ws.back() += ";";
          o += SumLine("  " + at("w", m) + " = ", ws, " ", "");
        }
      }
    }
    if (linear_argument) {
      for (int m = n - 1; m >= 1; --m)
        o += "  " + at("a", m) + " = a[0] * " + at("s", m) + " + a[1] * " + at("s", m - 1) + ";\n";
      o += "  a[0] = a[0] * s[0];\n";
    } else {
      o += "  // a <- a * s (Cauchy product), top coefficient first\n";
      for (int m = n - 1; m >= 0; --m) {
        std::vector<std::string> terms{"a[0] * " + at("s", m)};
        for (int j = 1; j <= m; ++j) terms.push_back(at("a", j) + " * " + at("s", m - j));
        o += SumStatement("  " + at("a", m) + " = ", terms);
      }
    }
    o += "}\n\n";
  }

  // Output rows computed together by Linear() on series of `coefficients` coefficients: one
  // accumulator per row and coefficient, so that each weight and each input is loaded once per
  // block and the sums run side by side; at most 16 accumulators, which leaves a Cortex-M4F's
  // 32 single-precision registers room for the operands.
  static int LinearBlock(int coefficients) { return std::max(1, std::min(5, 16 / coefficients)); }

  // y = W x + b on series of `coefficients` coefficients, rows handed to a store callback.
  void LinearHelper(int coefficients) {
    const std::string nn = Str(coefficients);
    const int block = LinearBlock(coefficients);
    const std::string bs = Str(block);
    const auto acc = [](int row, int m) { return "a" + Str(row) + Str(m); };
    out_ += "// y = W x + b on series of " + nn + " coefficient(s), one row per quantity; W is Out x In,\n"
            "// row-major (PyTorch's nn.Linear.weight); the bias acts on the value (coefficient 0).\n"
            "// Each finished row goes to store(r, y_r) (Scalar (&)[" + nn + "]), so that the caller applies\n"
            "// the activation and the skip connection while the row is in registers. Rows are\n"
            "// computed " + bs + " at a time with one accumulator per row and coefficient (each weight and\n"
            "// input loaded once per block, the sums side by side), inputs two at a time; every sum\n"
            "// runs over the inputs in order, as in the template model, and the bias comes last.\n";
    out_ += "template <std::size_t Out, std::size_t In, class Store>\n";
    out_ += "inline void Linear(const Scalar (&w)[Out * In], const Scalar (&b)[Out],\n"
            "                   const Scalar (&x)[In][" + nn + "], Store&& store) noexcept {\n";
    if (block > 1) {
      out_ += "  constexpr std::size_t kBlocked = Out / " + bs + " * " + bs + ";\n";
      out_ += "  if constexpr (kBlocked > 0) {\n";
      out_ += "    for (std::size_t r = 0; r < kBlocked; r += " + bs + ") {\n";
      out_ += "      const Scalar* w0 = w + r * In;\n";
      for (int i = 1; i < block; ++i)
        out_ += "      const Scalar* w" + Str(i) + " = w" + Str(i - 1) + " + In;\n";
      for (int i = 0; i < block; ++i) {
        std::vector<std::string> inits;
        for (int m = 0; m < coefficients; ++m)
          inits.push_back(acc(i, m) + " = w" + Str(i) + "[0] * x[0][" + Str(m) + "]");
        out_ += SumLine("      Scalar ", inits, ", ", ";");
      }
      const auto body = [&](const std::string& c, const std::string& indent) {
        std::vector<std::string> loads;
        for (int m = 0; m < coefficients; ++m)
          loads.push_back("x" + Str(m) + " = x[" + c + "][" + Str(m) + "]");
        out_ += SumLine(indent + "const Scalar ", loads, ", ", ";");
        for (int i = 0; i < block; ++i) {
          std::vector<std::string> terms;
          for (int m = 0; m < coefficients; ++m)
            terms.push_back(acc(i, m) + " += w" + Str(i) + "[" + c + "] * x" + Str(m) + ";");
          out_ += SumLine(indent, terms, " ", "");
        }
      };
      out_ += "      std::size_t c = 1;\n";
      out_ += "      for (; c + 1 < In; c += 2) {\n";
      out_ += "        {\n";
      body("c", "          ");
      out_ += "        }\n        {\n";
      body("c + 1", "          ");
      out_ += "        }\n      }\n";
      out_ += "      if constexpr (In % 2 == 0) {  // the last input, when In - 1 is odd\n";
      body("In - 1", "        ");
      out_ += "      }\n";
      for (int i = 0; i < block; ++i) {
        std::vector<std::string> values{acc(i, 0) + " + b[r" + (i ? " + " + Str(i) : "") + "]"};
        for (int m = 1; m < coefficients; ++m) values.push_back(acc(i, m));
        out_ += "      {\n";
        out_ += SumLine("        Scalar y[" + nn + "] = {", values, ", ", "};");
        out_ += "        store(r" + (i ? " + " + Str(i) : "") + ", y);\n";
        out_ += "      }\n";
      }
      out_ += "    }\n  }\n";
    }
    out_ += block > 1 ? "  for (std::size_t r = kBlocked; r < Out; ++r) {  // the rows left over, one at a time\n"
                      : "  for (std::size_t r = 0; r < Out; ++r) {\n";
    out_ += "    const Scalar* row = w + r * In;\n";
    for (int m = 0; m < coefficients; ++m)
      out_ += "    Scalar a" + Str(m) + " = row[0] * x[0][" + Str(m) + "];\n";
    out_ += "    for (std::size_t c = 1; c < In; ++c) {\n";
    out_ += "      const Scalar wc = row[c];\n";
    for (int m = 0; m < coefficients; ++m)
      out_ += "      a" + Str(m) + " += wc * x[c][" + Str(m) + "];\n";
    out_ += "    }\n";
    std::vector<std::string> values{"a0 + b[r]"};
    for (int m = 1; m < coefficients; ++m) values.push_back("a" + Str(m));
    out_ += SumLine("    Scalar y[" + nn + "] = {", values, ", ", "};");
    out_ += "    store(r, y);\n";
    out_ += "  }\n}\n\n";
  }

  // The host form's y = W x + b for layers of `rows` (padded) rows, coefficient-major: one
  // overload per size, with one accumulator per row written out, so that the compiler keeps
  // them in vector registers (a loop over an accumulator array goes through memory); rows in
  // groups of at most 5 vectors.
  void HostLinearHelper(int rows) {
    const int lanes = opt_.scalar == ScalarType::kFloat ? 4 : 2;
    const int group = 5 * lanes;
    const std::string rs = Str(rows);
    out_ += "// y = W x + b on series of N coefficients, coefficient-major (x[m][c], y[m][r]), for layers\n"
            "// of " + rs + " rows (padding included): wt is W transposed, wt[c * " + rs + " + r] = W[r][c], and\n"
            "// b the bias, both with zeros in padding rows; x holds In inputs (and maybe padding).\n"
            "// Every sum runs over the inputs in order, as in the template model, and the bias comes\n"
            "// last (on the value, m = 0). One accumulator per row (in registers: a loop over an\n"
            "// array of them goes through memory), rows in groups of up to 5 SIMD vectors.\n";
    out_ += "template <std::size_t In, std::size_t N, std::size_t InPadded>\n";
    out_ += "inline void LinearColumns(const Scalar (&wt)[In * " + rs + "], const Scalar (&b)[" + rs +
            "],\n                          const Scalar (&x)[N][InPadded], Scalar (&y)[N][" + rs +
            "]) noexcept {\n";
    out_ += "  static_assert(In >= 1 && In <= InPadded, \"x holds fewer inputs than W has columns\");\n";
    out_ += "  for (std::size_t m = 0; m < N; ++m) {\n";
    out_ += "    const Scalar (&xm)[InPadded] = x[m];\n";
    out_ += "    Scalar (&ym)[" + rs + "] = y[m];\n";
    for (int r0 = 0; r0 < rows; r0 += group) {
      const int r1 = std::min(rows, r0 + group);
      const auto acc = [&](int r) { return "a" + Str(r - r0); };
      out_ += "    {  // rows " + Str(r0) + " to " + Str(r1 - 1) + "\n";
      std::vector<std::string> inits;
      for (int r = r0; r < r1; ++r) inits.push_back(acc(r) + " = wt[" + Str(r) + "] * xm[0]");
      out_ += SumLine("      Scalar ", inits, ", ", ";");
      out_ += "      for (std::size_t c = 1; c < In; ++c) {\n";
      out_ += "        const Scalar* w = wt + c * " + rs + ";\n";
      out_ += "        const Scalar xc = xm[c];\n";
      std::vector<std::string> steps;
      for (int r = r0; r < r1; ++r) steps.push_back(acc(r) + " += w[" + Str(r) + "] * xc;");
      out_ += Statements("        ", steps);
      out_ += "      }\n";
      std::vector<std::string> stores;
      for (int r = r0; r < r1; ++r) stores.push_back("ym[" + Str(r) + "] = " + acc(r) + ";");
      out_ += Statements("      ", stores);
      out_ += "    }\n";
    }
    out_ += "  }\n";
    out_ += "  for (std::size_t r = 0; r < " + rs + "; ++r) y[0][r] += b[r];\n";
    out_ += "}\n\n";
  }

  // Statements on lines of at most 100 columns, each line starting with `indent`.
  static std::string Statements(const std::string& indent, const std::vector<std::string>& items) {
    std::string out, line = indent;
    for (const std::string& item : items) {
      if (line.size() > indent.size() && line.size() + 1 + item.size() > 100) {
        out += line + "\n";
        line = indent;
      }
      line += (line.size() > indent.size() ? " " : "") + item;
    }
    return line.size() > indent.size() ? out + line + "\n" : out;
  }

  // `head` items joined by `sep` and `tail`, wrapped before an item where a line would pass
  // 100 columns (continuation lines indented two more than `head`'s leading blanks).
  static std::string SumLine(const std::string& head, const std::vector<std::string>& items,
                             const std::string& sep, const std::string& tail) {
    const std::string indent(head.find_first_not_of(' ') + 4, ' ');
    std::string out, line = head;
    for (std::size_t i = 0; i < items.size(); ++i) {
      const std::string piece = items[i] + (i + 1 < items.size() ? (sep == " " ? "" : ",") : tail);
      const std::string gap = i == 0 ? "" : " ";
      if (i > 0 && line.size() + gap.size() + piece.size() > 100) {
        out += line + "\n";
        line = indent + piece;
      } else {
        line += gap + piece;
      }
    }
    return out + line + "\n";
  }

  void FuHelpers() {
    std::set<std::string> used;
    const auto& nodes = sys_.tape.nodes();
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!needed_[i]) continue;
      const Node& node = nodes[i];
      const bool ca = node.a >= 0 && sys_.tape.IsConstant(node.a);
      const bool cb = node.b >= 0 && sys_.tape.IsConstant(node.b);
      switch (node.op) {
        case Op::kNeg: used.insert("Neg"); break;
        case Op::kAdd: used.insert(ca || cb ? "AddConstant" : "Add"); break;
        case Op::kSub: used.insert(cb ? "AddConstant" : ca ? "ConstantMinus" : "Sub"); break;
        case Op::kMul: used.insert(ca || cb ? "Scale" : "Mul"); break;
        case Op::kDiv: used.insert(cb ? "DivideByConstant" : ca ? "ConstantDivide" : "Div"); break;
        case Op::kExp: used.insert("Exp"); break;
        case Op::kLog: used.insert("Log"); break;
        case Op::kSigmoid: used.insert("Sigmoid"); break;
        case Op::kTanh: used.insert("Tanh"); break;
        case Op::kSin: used.insert(HasPair(static_cast<int>(i)) ? "SinCos" : "Sin"); break;
        case Op::kCos: used.insert(HasPair(static_cast<int>(i)) ? "SinCos" : "Cos"); break;
        case Op::kPow: used.insert("Pow"); break;
        case Op::kInput:
        case Op::kConstant: break;
      }
    }
    // Dependencies, then emit in the table's order (deterministic).
    for (bool grew = true; grew;) {
      grew = false;
      for (const Helper& h : SeriesHelpers())
        if (used.count(h.name))
          for (const char* need : h.needs) grew |= used.insert(need).second;
    }
    bool any = false;
    for (const Helper& h : SeriesHelpers()) {
      if (!used.count(h.name)) continue;
      if (!any) out_ += "// Series rules used by the control definition F_u.\n";
      any = true;
      out_ += h.text;
      out_ += "\n";
    }
  }

  // Whether the sin/cos node i has its partner (cos/sin of the same argument) needed too.
  bool HasPair(int i) const {
    const auto& nodes = sys_.tape.nodes();
    const Node& node = nodes[static_cast<std::size_t>(i)];
    const Op partner = node.op == Op::kSin ? Op::kCos : Op::kSin;
    for (std::size_t j = 0; j < nodes.size(); ++j)
      if (needed_[j] && nodes[j].op == partner && nodes[j].a == node.a) return true;
    return false;
  }

  void WeightArray(const std::string& name, const std::string& shape,
                   const std::vector<double>& values) {
    std::vector<std::string> items;
    items.reserve(values.size());
    for (const double v : values) items.push_back(HexFloat(ToScalar(v, opt_.scalar)) + Suffix(opt_.scalar));
    out_ += "inline constexpr Scalar " + name + "[" + shape + "] = {\n" + Wrap(items, "    ") +
            "};\n";
  }

  // Rows of a host-form layer: `rows` rounded up to a multiple of a 16-byte SIMD vector (4
  // floats, 2 doubles), so that a loop over them leaves none for scalar code; fewer rows than
  // a vector holds (a network's output) stay scalar, unpadded.
  int Padded(int rows) const {
    const int lanes = opt_.scalar == ScalarType::kFloat ? 4 : 2;
    return rows < lanes ? rows : (rows + lanes - 1) / lanes * lanes;
  }

  // The weights of `layer` transposed (in x out: wt[c * out + r] = W[r][c]) and padded with zero
  // rows to Padded(out), for the host form; with padding, the bias padded too (name + "P").
  void HostLayerArrays(const std::string& weight_name, const std::string& bias_name,
                       const Layer& layer) {
    const int rows = Padded(layer.out);
    const auto literal = [&](double v) {
      return HexFloat(ToScalar(v, opt_.scalar)) + Suffix(opt_.scalar);
    };
    const auto weight = [&](int r, int c) {
      return layer.weight[static_cast<std::size_t>(r) * static_cast<std::size_t>(layer.in) +
                          static_cast<std::size_t>(c)];
    };
    std::vector<std::string> items;
    for (int c = 0; c < layer.in; ++c)
      for (int r = 0; r < rows; ++r) items.push_back(literal(r < layer.out ? weight(r, c) : 0.0));
    out_ += "alignas(16) inline constexpr Scalar " + weight_name + "[" + Str(layer.in) + " * " +
            Str(rows) + "] = {\n" + Wrap(items, "    ") + "};\n";
    if (rows == layer.out) return;
    items.clear();
    for (int r = 0; r < rows; ++r)
      items.push_back(literal(r < layer.out ? layer.bias[static_cast<std::size_t>(r)] : 0.0));
    out_ += "alignas(16) inline constexpr Scalar " + bias_name + "P[" + Str(rows) + "] = {\n" +
            Wrap(items, "    ") + "};\n";
  }

  void Network(const std::string& prefix, const std::string& title, const model::NetworkSpec& net,
               int in, int out, const std::vector<double>& params, int coefficients,
               bool time_input) {
    const std::vector<Layer> layers = SliceLayers(net, in, out, params);
    out_ += "// ---- " + title + ": " + NetworkSummary(net, in, out) + "\n";
    out_ += "// Layers in parameter order; weights out x in, row-major (the file's layout).\n\n";
    for (std::size_t l = 0; l < layers.size(); ++l) {
      const Layer& layer = layers[l];
      const std::string role = l == 0                   ? "entry"
                               : l + 2 < layers.size()  ? "residual block " + Str(static_cast<long long>((l - 1) / static_cast<std::size_t>(net.depth))) +
                                                             ", layer " + Str(static_cast<long long>((l - 1) % static_cast<std::size_t>(net.depth)))
                               : l + 2 == layers.size() ? "exit"
                                                        : "output";
      out_ += "// layer " + Str(static_cast<long long>(l)) + " (" + role + "): " + Str(layer.out) +
              " x " + Str(layer.in) + "\n";
      WeightArray("k" + prefix + "W" + Str(static_cast<long long>(l)),
                  Str(layer.out) + " * " + Str(layer.in), layer.weight);
      WeightArray("k" + prefix + "B" + Str(static_cast<long long>(l)), Str(layer.out), layer.bias);
    }
    out_ += "#if !HION_CODEGEN_BLOCKED_LAYERS\n";
    out_ += "// The same weights transposed, in x out (column c of W contiguous), rows padded with zeros to\n"
            "// a multiple of a 16-byte vector (and the bias with them, ...P), for the host form.\n";
    std::vector<std::string> host_bias;  // the bias each layer's host form reads
    for (std::size_t l = 0; l < layers.size(); ++l) {
      const std::string bias = "k" + prefix + "B" + Str(static_cast<long long>(l));
      HostLayerArrays("k" + prefix + "W" + Str(static_cast<long long>(l)) + "T", bias, layers[l]);
      host_bias.push_back(Padded(layers[l].out) == layers[l].out ? bias : bias + "P");
    }
    out_ += "#endif\n";
    const std::string nn = Str(coefficients);
    out_ += "\n// The " + title + " on series of " + nn + " coefficient(s) (degree " +
            Str(coefficients - 1) + ").\n";
    // Two forms of the same operations in the same order (HION_CODEGEN_BLOCKED_LAYERS, see
    // Preamble()): each layer hands its finished rows to a lambda that applies the
    // activation (and the skip connection) and stores them, so that on an in-order core no pass
    // over the whole layer follows (a step that would read what it writes, a residual block of
    // depth 1, stays a separate pass); or, for hosts with SIMD, the host form: activations
    // coefficient-major ([coefficient][row], rows padded, see Padded()), the transposed weights,
    // and every layer and activation a loop over rows that the compiler vectorises.
    const std::string lambda = "[&](std::size_t row, Scalar (&v)[" + nn + "]) noexcept {\n";
    const auto copy = [&](const std::string& indent, const std::string& to) {
      return indent + "for (std::size_t m = 0; m < " + nn + "; ++m) " + to + "[row][m] = v[m];\n";
    };
    const auto linear = [&](const std::string& indent, int l, const std::string& from,
                            const std::string& body) {
      out_ += indent + "Linear(k" + prefix + "W" + Str(l) + ", k" + prefix + "B" + Str(l) + ", " +
              from + ", " + lambda + body + indent + "});\n";
    };
    if (time_input) {
      out_ += "inline void " + prefix + "Generator(const Scalar (&x)[" + Str(in) +
              "], Scalar (&y)[" + Str(out) + "][" + nn + "]) noexcept {\n";
    } else {
      out_ += "inline void " + prefix + "Generator(const Scalar (&x)[" + Str(in) + "][" + nn +
              "], Scalar (&y)[" + Str(out) + "][" + nn + "]) noexcept {\n";
    }
    for (const bool fused : {true, false}) {
      out_ += fused ? "#if HION_CODEGEN_BLOCKED_LAYERS\n" : "#else\n";
      // The host form: coefficient-major arrays ([coefficient][row]) and transposed weights.
      const auto shape = [&](int rows) {
        return fused ? "[" + Str(rows) + "][" + nn + "]" : "[" + nn + "][" + Str(Padded(rows)) + "]";
      };
      const auto columns = [&](const std::string& indent, int l, const std::string& from,
                               const std::string& to) {
        out_ += indent + "LinearColumns<" + Str(layers[static_cast<std::size_t>(l)].in) + ">(k" +
                prefix + "W" + Str(l) + "T, " + host_bias[static_cast<std::size_t>(l)] + ", " +
                from + ", " + to + ");\n";
      };
      const std::string silu_all = fused ? "SiluRows" : "SiluColumns";
      out_ += "  Scalar h" + shape(net.width) + ";\n";
      if (time_input && fused) {
        out_ += "  LinearTimeInput<" + nn + ">(k" + prefix + "W0, k" + prefix + "B0, x, " + lambda +
                "    SiluLinearArgument(v);\n" + copy("    ", "h") + "  });\n";
      } else if (time_input) {
        out_ += "  LinearTimeInputColumns(k" + prefix + "W0T, " + host_bias[0] + ", x, h);\n";
        out_ += "  SiluLinearArgumentColumns(h);\n";
      } else if (fused) {
        linear("  ", 0, "x", "    Silu(v);\n" + copy("    ", "h"));
      } else {
        out_ += "  Scalar xc[" + nn + "][" + Str(in) + "];\n";
        out_ += "  Transpose(x, xc);\n";
        columns("  ", 0, "xc", "h");
        out_ += "  SiluColumns(h);\n";
      }
      if (net.blocks == 0) out_ += "  " + silu_all + "(h);\n";
      int layer = 1;
      for (int b = 0; b < net.blocks; ++b) {
        const bool last_block = b + 1 == net.blocks;
        out_ += "  {  // residual block " + Str(b) + ": h += F(h), F = " + Str(net.depth) +
                " x (Linear -> SiLU)" + (last_block ? ", then h = SiLU(h)" : "") + "\n";
        const bool into_h = fused && net.depth > 1;  // the last layer adds to h itself
        const int buffers = into_h ? std::min(2, net.depth - 1) : std::min(2, net.depth);
        for (int i = 0; i < buffers; ++i)
          out_ += "    Scalar f" + Str(i) + shape(net.width) + ";\n";
        std::string from = "h";
        for (int d = 0; d < net.depth; ++d, ++layer) {
          if (into_h && d + 1 == net.depth) {
            linear("    ", layer, from, "      Silu(v);\n      for (std::size_t m = 0; m < " + nn +
                                            "; ++m) h[row][m] += v[m];\n" +
                                            (last_block ? "      Silu(h[row]);\n" : ""));
          } else {
            const std::string to = "f" + Str(d % 2);
            if (fused) {
              linear("    ", layer, from, "      Silu(v);\n" + copy("      ", to));
            } else {
              columns("    ", layer, from, to);
              out_ += "    SiluColumns(" + to + ");\n";
            }
            from = to;
          }
        }
        if (!into_h) {
          out_ += "    AddTo(h, " + from + ");\n";
          if (last_block) out_ += "    " + silu_all + "(h);\n";
        }
        out_ += "  }\n";
      }
      out_ += "  Scalar e" + shape(net.width / 2) + ";\n";
      if (fused) {
        linear("  ", layer, "h", "    Silu(v);\n" + copy("    ", "e"));
        linear("  ", layer + 1, "e", copy("    ", "y"));
      } else {
        columns("  ", layer, "h", "e");
        out_ += "  SiluColumns(e);\n";
        out_ += "  Scalar z" + shape(out) + ";\n";
        columns("  ", layer + 1, "e", "z");
        out_ += "  Transpose(z, y);\n";
      }
    }
    out_ += "#endif\n";
    out_ += "}\n\n";
  }

  // ---- Evaluate ----------------------------------------------------------------------------

  // m! as a double (exact for the degrees allowed).
  static double Factorial(int m) {
    double f = 1.0;
    for (int j = 2; j <= m; ++j) f *= j;
    return f;
  }
  static double Binomial(int n, int m) {
    double b = 1.0;  // as hion::TimePower builds it: exact small integers
    for (int j = 0; j < m; ++j) b = b * (n - j) / (j + 1);
    return b;
  }
  // (m + 1)(m + 2)...(m + d): the factor of DerivativeSeries.
  static double Rising(int m, int d) {
    double f = 1.0;
    for (int j = 1; j <= d; ++j) f *= m + j;
    return f;
  }

  // "factor * expr", dropping an exact factor of 1.
  std::string Times(double factor, const std::string& expr) const {
    return factor == 1.0 ? expr : Lit(factor) + " * " + expr;
  }

  std::string ShiftName(int i) const { return "shift" + Str(i); }

  // "lhs t0 + t1 + ...;" wrapped before a " + " where a line would pass 100 columns.
  static std::string SumStatement(const std::string& lhs, const std::vector<std::string>& terms) {
    std::string out, line = lhs;
    for (std::size_t t = 0; t < terms.size(); ++t) {
      const std::string piece = (t ? " + " : "") + terms[t];
      if (t && line.size() + piece.size() + 1 > 100) {
        out += line + "\n";
        line = "      +" + piece.substr(2);
      } else {
        line += piece;
      }
    }
    return out + line + ";\n";
  }

  void EvaluateFunction() {
    const model::ProblemSpec& problem = w_.problem;
    std::string& o = out_;
    o += "/// Evaluates the model at elapsed time t_hat (s since the observation x_o) towards the\n"
         "/// reference x_r; see the file comment. No heap, no exceptions; NaN in, NaN out.\n";
    o += "inline void Evaluate(Scalar t_hat, const Scalar x_o[kStates], const Scalar x_r[kReferenced],\n"
         "                     Output* out) noexcept {\n";

    // Stage 0.
    bool any_invariant = false;
    for (int i = 0; i < p_; ++i) any_invariant |= invariant_[static_cast<std::size_t>(i)];
    o += "  // Stage 0: invariant mask. ";
    if (any_invariant) {
      o += "Invariant primitives are shifted to 0 (x - x is exactly 0, so\n"
           "  // shifting back is exact too).\n";
      for (int i = 0; i < p_; ++i)
        if (invariant_[static_cast<std::size_t>(i)])
          o += "  const Scalar " + ShiftName(i) + " = x_o[" + Str(i) + "];\n";
    } else {
      o += "(No primitive is invariant: the inputs pass unchanged.)\n";
    }
    const auto observed = [&](int s) {
      const std::string x = "x_o[" + Str(s) + "]";
      return s < p_ && invariant_[static_cast<std::size_t>(s)] ? x + " - " + ShiftName(s) : x;
    };
    const auto reference = [&](int j) {
      const int target = problem.cost.referenced[static_cast<std::size_t>(j)];
      const std::string x = "x_r[" + Str(j) + "]";
      return target < p_ && invariant_[static_cast<std::size_t>(target)] ? x + " - " + ShiftName(target)
                                                                          : x;
    };
    o += "  // Masked inputs (t_hat, x_o, x_r) of the state generator.\n";
    o += "  Scalar input[" + Str(state_in_) + "];\n";
    o += "  input[0] = t_hat;\n";
    for (int s = 0; s < n_; ++s) o += "  input[" + Str(1 + s) + "] = " + observed(s) + ";\n";
    for (int j = 0; j < r_; ++j) o += "  input[" + Str(1 + n_ + j) + "] = " + reference(j) + ";\n";

    // Stage 1.
    o += "\n  // Stage 1: state generator N(t_hat + e), " + Str(p_) + " series of degree " +
         Str(degree_) + ".\n";
    o += "  Scalar generated[" + Str(p_) + "][" + Str(nc_) + "];\n";
    o += "  detail::StateGenerator(input, generated);\n";

    // Stage 2.
    o += "\n  // Stage 2: Taylor operator, in the masked frame:\n"
         "  //   q_i = sum_{n<k} x_o[n p + i] (t_hat + e)^n / n! + N_i (t_hat + e)^k,\n"
         "  //   (t_hat + e)^n = sum_s C(n, s) t_hat^(n-s) e^s.\n";
    o += "  const Scalar t1 = t_hat;\n";
    for (int j = 2; j <= k_; ++j)
      o += "  const Scalar t" + Str(j) + " = t" + Str(j - 1) + " * t_hat;\n";
    const auto tpow = [&](int j) { return j == 0 ? Lit(1.0) : "t" + Str(j); };
    // Coefficients of (t_hat + e)^k, as TimePower builds them: C(k, s) * t_hat^(k - s).
    const int top = std::min(k_, degree_);
    o += "  const Scalar tk[" + Str(top + 1) + "] = {";
    for (int s = 0; s <= top; ++s)
      o += std::string(s ? ", " : "") + Times(Binomial(k_, s), tpow(k_ - s));
    o += "};  // (t_hat + e)^" + Str(k_) + "\n";
    o += "  Scalar q[" + Str(p_) + "][" + Str(nc_) + "];\n";
    for (int i = 0; i < p_; ++i) {
      for (int m = 0; m <= degree_; ++m) {
        std::vector<std::string> terms;
        for (int j = std::max(0, m - k_); j <= m; ++j)
          terms.push_back("generated[" + Str(i) + "][" + Str(j) + "] * tk[" + Str(m - j) + "]");
        for (int n = 0; n < k_; ++n) {
          if (m > n) continue;
          // (C(n, m) t_hat^(n - m)) * (x_o^(n) / n!)
          const double inv_fact = 1.0 / Factorial(n);
          const std::string obs = "input[" + Str(1 + n * p_ + i) + "]";
          const std::string power = Times(Binomial(n, m), tpow(n - m));
          const std::string scaled = Times(inv_fact, obs);
          if (power == Lit(1.0)) terms.push_back(scaled);
          else terms.push_back(power + " * " + (inv_fact == 1.0 ? obs : "(" + scaled + ")"));
        }
        o += SumStatement("  q[" + Str(i) + "][" + Str(m) + "] = ", terms);
      }
    }
    // The predicted primitives (shifted back) and their derivatives.
    if (any_invariant) {
      o += "  // Shifted back: the predicted primitives' series x_h.\n";
      o += "  Scalar qh[" + Str(p_) + "][" + Str(nc_) + "];\n";
      for (int i = 0; i < p_; ++i) {
        const bool inv = invariant_[static_cast<std::size_t>(i)];
        for (int m = 0; m <= degree_; ++m)
          o += "  qh[" + Str(i) + "][" + Str(m) + "] = q[" + Str(i) + "][" + Str(m) + "]" +
               (inv && m == 0 ? " + " + ShiftName(i) : "") + ";\n";
      }
    } else {
      o += "  const Scalar (&qh)[" + Str(p_) + "][" + Str(nc_) +
           "] = q;  // nothing was shifted: x_h's series are q's\n";
    }
    o += "  // d-th derivative = d! c_d.\n";
    for (int d = 0; d <= degree_; ++d)
      for (int i = 0; i < p_; ++i)
        o += "  out->state_derivative[" + Str(d) + "][" + Str(i) + "] = " +
             Times(Factorial(d), "qh[" + Str(i) + "][" + Str(d) + "]") + ";\n";
    for (int d = 0; d < k_; ++d)
      for (int i = 0; i < p_; ++i)
        o += "  out->state[" + Str(d * p_ + i) + "] = out->state_derivative[" + Str(d) + "][" +
             Str(i) + "];\n";

    // Stage 3.
    ControlDefinition();
    for (int d = 0; d <= control_degree_; ++d)
      for (int c = 0; c < m_; ++c)
        o += "  out->control[" + Str(d) + "][" + Str(c) + "] = " +
             Times(Factorial(d), "u[" + Str(c) + "][" + Str(d) + "]") + ";\n";

    // Stage 4.
    if (opt_.costate) {
      o += "\n  // Stage 4: co-state generator on (t_hat, x_o, x_r, q, q', ..., q^(k), u) in the\n"
           "  // masked frame, series of degree " + Str(control_degree_) + ".\n";
      o += "  Scalar costate_input[" + Str(costate_in_) + "][" + Str(nu_) + "] = {};\n";
      o += "  costate_input[0][0] = t_hat;\n";
      if (nu_ > 1) o += "  costate_input[0][1] = " + Lit(1.0) + ";\n";
      for (int s = 0; s < n_ + r_; ++s)
        o += "  costate_input[" + Str(1 + s) + "][0] = input[" + Str(1 + s) + "];\n";
      int row = 1 + n_ + r_;
      for (int d = 0; d <= k_; ++d)
        for (int i = 0; i < p_; ++i, ++row)
          for (int m = 0; m <= control_degree_; ++m)
            o += "  costate_input[" + Str(row) + "][" + Str(m) + "] = " +
                 Times(Rising(m, d), "q[" + Str(i) + "][" + Str(m + d) + "]") + ";\n";
      for (int c = 0; c < m_; ++c, ++row)
        for (int m = 0; m <= control_degree_; ++m)
          o += "  costate_input[" + Str(row) + "][" + Str(m) + "] = u[" + Str(c) + "][" + Str(m) +
               "];\n";
      o += "  Scalar lambda[" + Str(n_) + "][" + Str(nu_) + "];\n";
      o += "  detail::CostateGenerator(costate_input, lambda);\n";
      for (int d = 0; d <= control_degree_; ++d)
        for (int s = 0; s < n_; ++s)
          o += "  out->costate[" + Str(d) + "][" + Str(s) + "] = " +
               Times(Factorial(d), "lambda[" + Str(s) + "][" + Str(d) + "]") + ";\n";
    }
    o += "}\n\n";
  }

  // Stage 3: F_u from the recorded graph, on series of nu_ coefficients.
  void ControlDefinition() {
    std::string& o = out_;
    const auto& nodes = sys_.tape.nodes();
    const std::string nu = Str(nu_);
    o += "\n  // Stage 3: control definition u = F_u(t_hat, x_h, x_h', ..., x_h^(k)) of " +
         sys_.name + ",\n  // recorded from its Control<T>(), on series of degree " +
         Str(control_degree_) + ".\n";
    // Inputs.
    std::map<int, std::string> name;
    for (std::size_t i = 0; i < nodes.size(); ++i) {
      if (!needed_[i] || nodes[i].op != Op::kInput) continue;
      const int input = nodes[i].n;
      if (input == 0) {
        name[static_cast<int>(i)] = "tseries";
        o += "  const Scalar tseries[" + nu + "] = {t_hat";
        for (int m = 1; m <= control_degree_; ++m) o += ", " + Lit(m == 1 ? 1.0 : 0.0);
        o += "};  // t_hat + e\n";
      } else {
        const int j = input - 1, d = j / p_, prim = j % p_;
        const std::string var = "xbar" + Str(j);
        name[static_cast<int>(i)] = var;
        o += "  Scalar " + var + "[" + nu + "];  // d^" + Str(d) + " q_" + Str(prim) + " / dt^" +
             Str(d) + "\n";
        for (int m = 0; m <= control_degree_; ++m)
          o += "  " + var + "[" + Str(m) + "] = " +
               Times(Rising(m, d), "qh[" + Str(prim) + "][" + Str(m + d) + "]") + ";\n";
      }
    }
    const auto lit = [&](int node) { return Lit(nodes[static_cast<std::size_t>(node)].value); };
    std::map<int, std::string> sincos;  // argument node -> emitted pair prefix
    for (std::size_t idx = 0; idx < nodes.size(); ++idx) {
      if (!needed_[idx]) continue;
      const Node& node = nodes[idx];
      if (node.op == Op::kInput || node.op == Op::kConstant) continue;
      const int i = static_cast<int>(idx);
      const std::string var = "v" + Str(i);
      const bool ca = node.a >= 0 && sys_.tape.IsConstant(node.a);
      const bool cb = node.b >= 0 && sys_.tape.IsConstant(node.b);
      const std::string a = node.a >= 0 && !ca ? name[node.a] : "";
      const std::string b = node.b >= 0 && !cb ? name[node.b] : "";
      std::string call;
      switch (node.op) {
        case Op::kNeg: call = "Neg(" + a + ", " + var + ")"; break;
        case Op::kAdd:
          call = ca ? "AddConstant(" + b + ", " + lit(node.a) + ", " + var + ")"
               : cb ? "AddConstant(" + a + ", " + lit(node.b) + ", " + var + ")"
                    : "Add(" + a + ", " + b + ", " + var + ")";
          break;
        case Op::kSub:
          call = cb ? "AddConstant(" + a + ", " + Lit(-nodes[static_cast<std::size_t>(node.b)].value) + ", " + var + ")"
               : ca ? "ConstantMinus(" + lit(node.a) + ", " + b + ", " + var + ")"
                    : "Sub(" + a + ", " + b + ", " + var + ")";
          break;
        case Op::kMul:
          call = ca ? "Scale(" + b + ", " + lit(node.a) + ", " + var + ")"
               : cb ? "Scale(" + a + ", " + lit(node.b) + ", " + var + ")"
                    : "Mul(" + a + ", " + b + ", " + var + ")";
          break;
        case Op::kDiv:
          call = cb ? "DivideByConstant(" + a + ", " + lit(node.b) + ", " + var + ")"
               : ca ? "ConstantDivide(" + lit(node.a) + ", " + b + ", " + var + ")"
                    : "Div(" + a + ", " + b + ", " + var + ")";
          break;
        case Op::kExp: call = "Exp(" + a + ", " + var + ")"; break;
        case Op::kLog: call = "Log(" + a + ", " + var + ")"; break;
        case Op::kSigmoid: call = "Sigmoid(" + a + ", " + var + ")"; break;
        case Op::kTanh: call = "Tanh(" + a + ", " + var + ")"; break;
        case Op::kSin:
        case Op::kCos:
          if (HasPair(i)) {
            auto it = sincos.find(node.a);
            if (it == sincos.end()) {
              const std::string pair = "sc" + Str(node.a);
              o += "  Scalar " + pair + "_sin[" + nu + "], " + pair + "_cos[" + nu + "];\n";
              o += "  detail::SinCos(" + a + ", " + pair + "_sin, " + pair + "_cos);\n";
              it = sincos.emplace(node.a, pair).first;
            }
            name[i] = it->second + (node.op == Op::kSin ? "_sin" : "_cos");
            continue;
          }
          call = std::string(node.op == Op::kSin ? "Sin(" : "Cos(") + a + ", " + var + ")";
          break;
        case Op::kPow: call = "Pow(" + a + ", " + Str(node.n) + ", " + var + ")"; break;
        case Op::kInput:
        case Op::kConstant: break;
      }
      name[i] = var;
      o += "  Scalar " + var + "[" + nu + "];\n";
      o += "  detail::" + call + ";\n";
    }
    o += "  Scalar u[" + Str(m_) + "][" + nu + "];\n";
    for (int c = 0; c < m_; ++c) {
      const int node = sys_.control[static_cast<std::size_t>(c)];
      for (int m = 0; m <= control_degree_; ++m) {
        std::string value;
        if (sys_.tape.IsConstant(node)) value = m == 0 ? lit(node) : Lit(0.0);
        else value = name[node] + "[" + Str(m) + "]";
        o += "  u[" + Str(c) + "][" + Str(m) + "] = " + value + ";\n";
      }
    }
  }

  void ModelStruct() {
    const std::string q = qualified_;
    out_ += R"(/// The model as a type: sizes, Evaluate(), and the Planner interface of
/// hion/receding_controller.h (hion::RecedingController<)" +
            opt_.name_space + R"(::Model>).
struct Model {
  using Scalar = )" + q + R"(::Scalar;
  using Output = )" + q + R"(::Output;
  static constexpr int kPrimitives = )" + q + R"(::kPrimitives;
  static constexpr int kOrder = )" + q + R"(::kOrder;
  static constexpr int kStates = )" + q + R"(::kStates;
  static constexpr int kControls = )" + q + R"(::kControls;
  static constexpr int kReferenced = )" + q + R"(::kReferenced;
  static constexpr int kDegree = )" + q + R"(::kDegree;
  static constexpr int kControlDegree = )" + q + R"(::kControlDegree;
  static constexpr bool kWithCostate = )" + q + R"(::kWithCostate;

  static void Evaluate(Scalar t_hat, const Scalar x_o[kStates], const Scalar x_r[kReferenced],
                       Output* out) noexcept {
    )" + q + R"(::Evaluate(t_hat, x_o, x_r, out);
  }
  Scalar Horizon() const noexcept { return )" + q + R"(::kHorizon; }
  /// x_h(t_hat) and u_h(t_hat) only.
  void Plan(Scalar t_hat, const std::array<Scalar, kStates>& x_o,
            const std::array<Scalar, kReferenced>& x_r, std::array<Scalar, kStates>* x_h,
            std::array<Scalar, kControls>* u_h) const noexcept {
    Output o;
    )" + q + R"(::Evaluate(t_hat, x_o.data(), x_r.data(), &o);
    for (std::size_t i = 0; i < x_h->size(); ++i) (*x_h)[i] = o.state[i];
    for (std::size_t c = 0; c < u_h->size(); ++c) (*u_h)[c] = o.control[0][c];
  }
};

)";
  }

  const model::WeightsFile& w_;
  const SystemModel& sys_;
  const Options& opt_;
  int p_ = 0, k_ = 0, n_ = 0, m_ = 0, r_ = 0;
  int degree_ = 0, control_degree_ = 0, nc_ = 0, nu_ = 0;
  int state_in_ = 0, costate_in_ = 0;
  std::vector<bool> invariant_;
  std::vector<bool> needed_;
  std::string qualified_;
  std::string out_;
};

bool CheckFinite(const std::vector<double>& values, const std::string& what, std::string* error) {
  for (std::size_t i = 0; i < values.size(); ++i) {
    if (!std::isfinite(values[i])) {
      *error = what + "[" + std::to_string(i) + "]: expected a finite number; found " +
               ShortestDecimal(values[i]);
      return false;
    }
  }
  return true;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Public API

std::string HexFloat(double value) {
  const std::uint64_t bits = DoubleBits(value);
  const bool negative = (bits >> 63) != 0;
  const int biased = static_cast<int>((bits >> 52) & 0x7ff);
  std::uint64_t mantissa = bits & ((std::uint64_t{1} << 52) - 1);
  std::string out = negative ? "-0x" : "0x";
  if (biased == 0 && mantissa == 0) return out + "0p+0";
  out += biased == 0 ? "0" : "1";  // subnormal: 0x0.<m>p-1022
  static const char* const kHex = "0123456789abcdef";
  std::string digits;
  for (int shift = 48; shift >= 0; shift -= 4) digits += kHex[(mantissa >> shift) & 0xf];
  while (!digits.empty() && digits.back() == '0') digits.pop_back();
  if (!digits.empty()) out += "." + digits;
  const int exponent = biased == 0 ? -1022 : biased - 1023;
  out += "p";
  out += exponent < 0 ? "-" : "+";
  out += std::to_string(exponent < 0 ? -exponent : exponent);
  return out;
}

std::string Sha256Hex(const std::string& bytes) {
  Sha256 sha;
  sha.Update(reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size());
  return sha.HexDigest();
}

bool ValidateNamespace(const std::string& name, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  if (name.empty()) {
    *error = "--namespace: the name is empty";
    return false;
  }
  std::size_t start = 0;
  std::vector<std::string> parts;
  for (;;) {
    const std::size_t sep = name.find("::", start);
    parts.push_back(name.substr(start, sep == std::string::npos ? std::string::npos : sep - start));
    if (sep == std::string::npos) break;
    start = sep + 2;
  }
  for (const std::string& part : parts)
    if (!ValidIdentifier(part, name, error)) return false;
  if (parts.front() == "std" || parts.front() == "posix") {
    *error = "--namespace: '" + name + "' is reserved for the standard library";
    return false;
  }
  if (parts.size() == 1 && parts.front() == "hion") {
    *error = "--namespace: 'hion' is the runtime's namespace; the generated names (Scalar, "
             "Output, Evaluate, detail, ...) could clash with it (use e.g. hion_controller or "
             "hion::controllers)";
    return false;
  }
  return true;
}

bool GenerateHeader(const model::WeightsFile& weights, const SystemModel& system,
                    const Options& options, std::string* header, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  const model::ProblemSpec& problem = weights.problem;
  if (!ValidateNamespace(options.name_space, error)) return false;
  if (problem.system != system.name) {
    *error = "problem.system: the file names \"" + problem.system + "\" but the generator was given " +
             system.name;
    return false;
  }
  Options opt = options;
  if (opt.degree == -1) opt.degree = system.order;
  if (opt.degree < system.order || opt.degree > kMaxDegree) {
    *error = "--derivatives: expected an integer in [" + Str(system.order) + ", " +
             Str(kMaxDegree) + "] for " + system.name + " (the control needs x_h to order k = " +
             Str(system.order) + "); found " + Str(opt.degree);
    return false;
  }
  for (const char c : opt.source_sha256) {
    if (!((c >= '0' && c <= '9') || (c >= 'a' && c <= 'f'))) {
      *error = "internal: source_sha256 must be lower-case hex";
      return false;
    }
  }
  const int p = system.primitives, n = system.states, m = system.controls;
  if (p < 1 || system.order < 1 || n != p * system.order || m < 1 ||
      static_cast<int>(system.invariant.size()) != p ||
      static_cast<int>(system.control.size()) != m) {
    *error = "system " + system.name + ": inconsistent sizes";
    return false;
  }
  const std::size_t r = problem.cost.referenced.size();
  if (r < 1 || problem.invariant.size() != static_cast<std::size_t>(p) ||
      problem.cost.state_weight.size() != static_cast<std::size_t>(n) ||
      problem.cost.error_weight.size() != r ||
      problem.cost.control_weight.size() != static_cast<std::size_t>(m) ||
      problem.sampling.observed.size() != static_cast<std::size_t>(n) ||
      problem.sampling.reference_noise.size() != r) {
    *error = "problem: array sizes do not match system " + system.name;
    return false;
  }
  for (const int index : problem.cost.referenced) {
    if (index < 0 || index >= n) {
      *error = "problem.cost.referenced: state index " + Str(index) + " out of range";
      return false;
    }
  }
  if (!std::isfinite(problem.horizon) || problem.horizon <= 0) {
    *error = "problem.horizon: expected a finite number > 0";
    return false;
  }
  const auto check_net = [&](const model::NetworkSpec& net, int in, int out,
                             const std::vector<double>& params, const std::string& what) {
    if (net.width < 2 || net.depth < 1 || net.blocks < 0 || net.width > 4096 ||
        net.depth > 64 || net.blocks > 64) {
      *error = what + ": architecture out of bounds";
      return false;
    }
    const long long expected = ParamCount(net, in, out);
    if (static_cast<long long>(params.size()) != expected) {
      *error = what + ".params: expected " + Str(expected) + " numbers; found " +
               Str(static_cast<long long>(params.size()));
      return false;
    }
    return CheckFinite(params, what + ".params", error);
  };
  const int ri = static_cast<int>(r);
  if (!check_net(weights.state_network, 1 + n + ri, p, weights.state_params, "state_generator") ||
      !check_net(weights.costate_network, 1 + n + ri + n + p + m, n, weights.costate_params,
                 "costate_generator"))
    return false;
  for (const auto& [name, value] : system.constants) {
    if (!std::isfinite(value)) {
      *error = "problem.constants." + name + ": expected a finite number";
      return false;
    }
  }
  // What the header holds as Scalar must fit it: a double beyond float's range would be written
  // as an out-of-range literal (-0x1p+1024f: a warning, an error under -Werror, and inf).
  if (opt.scalar == ScalarType::kFloat) {
    const auto fits = [&](double value, const std::string& where) {
      if (FitsScalar(value, ScalarType::kFloat)) return true;
      *error = where + ": " + ShortestDecimal(value) +
               " is beyond float's range (|x| <= 3.4028235e38); generate a double header";
      return false;
    };
    const auto all_fit = [&](const std::vector<double>& values, const std::string& what) {
      for (std::size_t i = 0; i < values.size(); ++i)
        if (!fits(values[i], what + "[" + std::to_string(i) + "]")) return false;
      return true;
    };
    if (!fits(problem.horizon, "problem.horizon") ||
        !all_fit(weights.state_params, "state_generator.params") ||
        (opt.costate && !all_fit(weights.costate_params, "costate_generator.params")))
      return false;
  }
  HeaderWriter writer(weights, system, opt);
  return writer.Write(header, error);
}

bool GenerateHeader(const model::WeightsFile& weights, const Options& options,
                    std::string* header, std::string* error) {
  std::string scratch;
  if (error == nullptr) error = &scratch;
  bool ok = false;
  const bool known = model::DispatchSystem(weights.problem.system, [&](auto system) {
    model::ApplyConstants(weights.problem.constants, &system);
    const SystemModel model = DescribeSystem(system);
    ok = GenerateHeader(weights, model, options, header, error);
  });
  if (!known) {
    std::string names;
    for (const std::string& s : model::SystemNames()) names += (names.empty() ? "" : ", ") + s;
    *error = "problem.system: unknown system \"" + weights.problem.system +
             "\" (the generator knows: " + names + ")";
    return false;
  }
  return ok;
}

}  // namespace hion::codegen
