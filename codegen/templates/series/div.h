//! Series rule div for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// Quotient: y_m = (a_m - sum_{j=0..m-1} y_j b_{m-j}) / b_0.
template <std::size_t N>
inline void Div(const Scalar (&a)[N], const Scalar (&b)[N], Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) {
    Scalar sum = a[m];
    for (std::size_t j = 0; j < m; ++j) sum -= y[j] * b[m - j];
    y[m] = sum / b[0];
  }
}
