//! Series rule sigmoid for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// sigmoid: s' = s (1 - s) a' (see Silu()).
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
