//! exp(-a) for SigmoidPair() in double headers (both forms): std::exp.
//! Emitted by hion-codegen into the generated header's namespace detail, where Scalar is the
//! header's scalar type. Lines starting with //! (this note) are not emitted; the rest is, byte
//! for byte (codegen/cmake/embed_templates.cmake).
// exp(-a) for a >= 0 (NaN gives NaN).
inline Scalar ExpOfNegative(Scalar a) noexcept { return std::exp(-a); }

