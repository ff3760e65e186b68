// Hion codegen — a weights file to one self-contained C++17 header (docs/codegen.md).
//
// The generated header holds the weights as `inline constexpr` arrays (read-only data: flash on
// a microcontroller, no static constructors) and the T-mano forward pass written out in
// Taylor-mode arithmetic for exactly the requested degrees: the invariant mask, the state
// generator, the Taylor operator (dividing by n!), the control definition F_u of the system and,
// optionally, the co-state generator. It depends on <array>, <cmath>, <cstddef>, <cstdint> and
// <cstring> (std::memcpy for bit casts in float headers): no
// heap, no exceptions, no RTTI, no iostream, no Eigen and no Hion runtime header, so firmware
// users drop one file into their project.
//
// F_u comes from the system header itself: DescribeSystem<System>() runs System::Control<Expr>()
// on a recording scalar (expression.h) and the generator writes the recorded graph out. Adding a
// system to the runtime and to model/include/hion/model/systems.h is all the generator needs.
//
// Host only. Nothing here throws but std::bad_alloc; failures are messages in `error`.
#ifndef HION_CODEGEN_GENERATOR_H_
#define HION_CODEGEN_GENERATOR_H_

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "hion/codegen/expression.h"
#include "hion/scalar.h"
#include "hion/system.h"
#include "hion/model/spec.h"

namespace hion::codegen {

/// Version of the generator, written into every header it makes.
inline constexpr const char* kGeneratorVersion = "1";

/// Largest state series degree K (`--derivatives`) the generator accepts.
inline constexpr int kMaxDegree = 8;

/// Scalar type of the generated code.
enum class ScalarType { kFloat, kDouble };

/// The form of the generated networks, chosen for the core that compiles the header. Both
/// compute the same operations in the same order, so the same results; only the layout and the
/// loops differ, and a header holds one form (and its weights once).
enum class TargetForm {
  /// Activations coefficient-major and weights transposed, every step a loop over a layer's
  /// rows that compilers vectorise: for cores with SIMD (x86-64, AArch64).
  kHost,
  /// Rows computed in blocks and activated as each is finished, weights row-major: the fewest
  /// instructions without SIMD, for in-order cores (ARM's M profile, Cortex-M).
  kCortexM,
};

/// "host" or "cortex-m": the form's name for `--target` and hion_add_controller(TARGET_FORM).
const char* TargetFormName(TargetForm form);

/// The form named `name` ("host" or "cortex-m"); false if `name` is neither.
bool ParseTargetForm(const std::string& name, TargetForm* form);

/// What to generate.
struct Options {
  ScalarType scalar = ScalarType::kDouble;
  /// C++ namespace of the generated code; `a::b` nests (ValidateNamespace()).
  std::string name_space = "hion_controller";
  /// Degree K of the state series, in [k, kMaxDegree]; -1: the system's order k (what u needs).
  int degree = -1;
  /// Also generate the co-state generator (lambda_h).
  bool costate = false;
  /// The form of the networks (the core the header is for).
  TargetForm target = TargetForm::kHost;
  /// Shown in the header: the weights file's name (no directory, so the bytes do not depend on
  /// where the build runs) and the SHA-256 of its bytes (lower-case hex, or empty).
  std::string source_name;
  std::string source_sha256;
};

/// What the generator needs to know about a system: sizes, mask, constants, and F_u recorded
/// as an expression graph (inputs: 0 = t̂, 1 + j = x̄[j] with x̄ = [q, q', ..., q^(k)]).
struct SystemModel {
  std::string name;
  int primitives = 0, order = 0, states = 0, controls = 0;
  std::vector<bool> invariant;                            ///< System::kInvariant
  std::vector<std::pair<std::string, double>> constants;  ///< in VisitConstants order
  Tape tape;
  std::vector<int> control;  ///< the node of each u_c
};

/// Records `system`'s sizes, constants and F_u (System::Control<Expr>).
template <class System>
SystemModel DescribeSystem(System system) {
  constexpr int P = System::kPrimitives, K = System::kOrder;
  SystemModel model;
  model.name = System::kName;
  model.primitives = P;
  model.order = K;
  model.states = System::kStates;
  model.controls = System::kControls;
  for (int i = 0; i < P; ++i) model.invariant.push_back(System::kInvariant[i]);
  system.VisitConstants(
      [&](const char* name, double& value) { model.constants.emplace_back(name, value); });
  const Tape::Scope scope(&model.tape);
  const Expr t = Expr::Input(0);
  DerivativeVector<Expr, P, K> xbar;
  for (int j = 0; j < P * (K + 1); ++j) xbar[j] = Expr::Input(1 + j);
  const ControlVector<Expr, System::kControls> u = system.Control(t, xbar);
  for (const Expr& e : u) model.control.push_back(e.node());
  return model;
}

/// Writes the header for `weights` (a validated weights file) and `system` (described with the
/// file's constants). False with a message naming the problem if the options do not fit.
bool GenerateHeader(const model::WeightsFile& weights, const SystemModel& system,
                    const Options& options, std::string* header, std::string* error);

/// GenerateHeader() for the system the file names (model/include/hion/model/systems.h), with
/// the file's constants applied; an unknown system is an error.
bool GenerateHeader(const model::WeightsFile& weights, const Options& options,
                    std::string* header, std::string* error);

/// Checks that `name` can name the generated namespace: one identifier or several joined by
/// `::` (at most 16, of at most 63 characters each, 255 in all), none of them a C++ keyword (or
/// alternative token), `std`, reserved for the implementation (`__x`, `_X`), a macro of the
/// standard library, POSIX <math.h> or the compiler (`NULL`, `NAN`, `M_PI`, `EOF`, `assert`,
/// `linux`) or of a family the C standard reserves for macros (`E[0-9A-Z]...`, `SIG...`, ...),
/// or a name the generated header declares (`Scalar`, `Output`, `kStates`, ...); the first not a
/// function or type of the C library (`exp`, `size_t`, `memcpy`), nor `hion` itself, and
/// `hion::X` only with a lower-case X that is none of Hion's own namespaces.
bool ValidateNamespace(const std::string& name, std::string* error);

/// `value` as a C++ hexadecimal floating literal that reads back exactly (`0x1.8p+1`, `-0x0p+0`,
/// subnormals as `0x0.0000000000001p-1022`). No suffix; `value` must be finite.
std::string HexFloat(double value);

/// SHA-256 of `bytes`, lower-case hex.
std::string Sha256Hex(const std::string& bytes);

}  // namespace hion::codegen

#endif  // HION_CODEGEN_GENERATOR_H_
