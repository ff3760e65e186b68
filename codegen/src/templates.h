// The helper code hion-codegen copies into generated headers, as text: codegen/templates/*.h,
// embedded at build time (codegen/cmake/embed_templates.cmake writes their definitions into
// templates.cpp in the build folder). Each is C++ for the generated header's namespace detail,
// where Scalar is the header's scalar type.
#ifndef HION_CODEGEN_SRC_TEMPLATES_H_
#define HION_CODEGEN_SRC_TEMPLATES_H_

namespace hion::codegen::templates {

// exp(-a), a >= 0, for SigmoidPair(): std::exp in double headers; in float headers float
// arithmetic without libm, one version per form; then the version for any other Scalar.
extern const char* const exp_of_negative_double;
extern const char* const exp_of_negative_float_cortex_m;
extern const char* const exp_of_negative_float_host;
extern const char* const exp_of_negative_generic;

// The MLP's activation helpers, both forms: SigmoidPair(); SiluRows() and AddTo().
extern const char* const sigmoid_pair;
extern const char* const mlp_rows;

// Each form's layer helpers that do not depend on sizes (those that do are written out by
// network_emitter.cpp).
extern const char* const cortex_m_layers;
extern const char* const host_layers;

// Series rules of the control definition F_u (runtime/include/hion/taylor.h), one per
// operation; system_emitter.cpp emits those F_u uses.
extern const char* const series_neg;
extern const char* const series_add;
extern const char* const series_sub;
extern const char* const series_add_constant;
extern const char* const series_constant_minus;
extern const char* const series_scale;
extern const char* const series_divide_by_constant;
extern const char* const series_mul;
extern const char* const series_div;
extern const char* const series_constant_divide;
extern const char* const series_exp;
extern const char* const series_log;
extern const char* const series_sigmoid;
extern const char* const series_tanh;
extern const char* const series_sin_cos;
extern const char* const series_sin;
extern const char* const series_cos;
extern const char* const series_pow;

}  // namespace hion::codegen::templates

#endif  // HION_CODEGEN_SRC_TEMPLATES_H_
