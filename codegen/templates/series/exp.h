//! Series rule exp for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// exp: y' = y a'.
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
