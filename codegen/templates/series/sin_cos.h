//! Series rule sin_cos for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// sin and cos together: s' = c a', c' = -s a'.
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
