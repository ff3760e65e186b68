//! Series rule add for the control definition F_u, emitted only when F_u uses it
//! (codegen/src/system_emitter.cpp).
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
template <std::size_t N>
inline void Add(const Scalar (&a)[N], const Scalar (&b)[N], Scalar (&y)[N]) noexcept {
  for (std::size_t m = 0; m < N; ++m) y[m] = a[m] + b[m];
}
