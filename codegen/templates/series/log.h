//! Series rule log for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// log: a y' = a'.
template <std::size_t N>
inline void Log(const Scalar (&a)[N], Scalar (&y)[N]) noexcept {
  y[0] = std::log(a[0]);
  for (std::size_t m = 1; m < N; ++m) {
    Scalar sum = static_cast<Scalar>(m) * a[m];
    for (std::size_t j = 1; j < m; ++j) sum -= static_cast<Scalar>(j) * y[j] * a[m - j];
    y[m] = sum / (static_cast<Scalar>(m) * a[0]);
  }
}
