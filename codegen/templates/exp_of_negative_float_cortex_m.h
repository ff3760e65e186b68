//! exp(-a) for SigmoidPair() in float headers of the cortex-m form: float arithmetic without
//! libm, 2^-k from a table (branches are cheap on an in-order core).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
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
