//! exp(-a) for any other Scalar (after the float or double version), both forms.
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// The same for any other scalar type (std::exp), should Scalar be replaced by one.
template <class T>
inline T ExpOfNegative(const T& a) noexcept {
  return std::exp(-a);
}

