// Hion codegen — a scalar type that records what a system's F_u computes.
//
// The generator emits each system's control definition u = F_u(t̂, x̄) by running the system's
// own templated `Control<T>()` once with T = Expr. Every arithmetic operation and elementary
// function on Expr appends a node to the active Tape instead of computing a number, so the
// tape ends up holding F_u as an expression graph; the generator then writes that graph out in
// Taylor-mode arithmetic at exactly the degree it needs. There is no second, hand-written F_u
// to keep in step with the runtime header: a system stays one header.
//
// Expr supports exactly what hion::Taylor supports (runtime/include/hion/taylor.h), because the
// runtime runs Control() on Taylor series: + - * / (and compound forms) between Exprs, unary
// minus, exp, log, sigmoid, silu (through scalar.h's generic silu), tanh, sin, cos and pow with
// an integer exponent. Constants come in through hion::Constant<Expr>(c), as the runtime's
// rules ask of every system. Comparisons and branches on values cannot be recorded and are
// deliberately absent: a system whose F_u branches does not compile against Expr (it would not
// compile against Taylor either).
//
// Operations whose operands are all constants are folded in double at recording time (the
// systems compute their constants in double before Constant<T>() anyway), identical
// subexpressions share one node, and exact identities (x*1, x+0, x-0, x/1) are removed.
//
// Host only (the generator). Not thread-safe across tapes on one thread: one Tape::Scope at a
// time per thread.
#ifndef HION_CODEGEN_EXPRESSION_H_
#define HION_CODEGEN_EXPRESSION_H_

#include <cstdint>
#include <map>
#include <tuple>
#include <vector>

namespace hion::codegen {

/// What a tape node computes.
enum class Op {
  kInput,     ///< input number `n` of the recording
  kConstant,  ///< the number `value`
  kNeg,       ///< -a
  kAdd,       ///< a + b
  kSub,       ///< a - b
  kMul,       ///< a * b
  kDiv,       ///< a / b
  kExp,
  kLog,
  kSigmoid,
  kTanh,
  kSin,
  kCos,
  kPow,       ///< a^n, integer n >= 0 (hion::pow(Taylor, int): repeated squaring)
};

/// One recorded operation. Operands are earlier node indices, so the tape is in
/// topological order.
struct Node {
  Op op = Op::kConstant;
  int a = -1;
  int b = -1;
  int n = 0;           ///< input index (kInput) or exponent (kPow)
  double value = 0.0;  ///< kConstant
};

/// The expression graph being recorded; see the file comment.
class Tape {
 public:
  /// Node of input `index` (created on first use).
  int Input(int index);
  /// Node of the constant `value` (bitwise identical constants share a node).
  int Constant(double value);
  /// Node of op(a, b) or op(a) (b = -1), or of a^n for kPow; folded when all operands are
  /// constants.
  int Apply(Op op, int a, int b = -1, int n = 0);

  const std::vector<Node>& nodes() const { return nodes_; }
  const Node& node(int i) const { return nodes_[static_cast<std::size_t>(i)]; }
  bool IsConstant(int i) const { return node(i).op == Op::kConstant; }

  /// The tape that Expr operations record on (the innermost Scope on this thread).
  static Tape& Active();

  /// Makes `tape` the active tape for the lifetime of the scope.
  class Scope {
   public:
    explicit Scope(Tape* tape);
    ~Scope();
    Scope(const Scope&) = delete;
    Scope& operator=(const Scope&) = delete;

   private:
    Tape* previous_;
  };

 private:
  int Add(const Node& node);
  using Key = std::tuple<int, int, int, int, std::uint64_t>;
  std::vector<Node> nodes_;
  std::map<Key, int> index_;
};

/// A recorded scalar: a node of the active tape.
class Expr {
 public:
  /// The underlying number type, for hion::Constant<Expr>(x).
  using Scalar = double;

  /// The constant 0 (std::array<Expr, N> default-constructs its elements).
  Expr();
  /// A constant.
  explicit Expr(double value);

  /// The Expr of an existing node of the active tape.
  static Expr FromNode(int node) {
    Expr e(Tag{});
    e.node_ = node;
    return e;
  }
  /// Input `index` of the recording.
  static Expr Input(int index) { return FromNode(Tape::Active().Input(index)); }

  int node() const { return node_; }

  Expr& operator+=(const Expr& b);
  Expr& operator-=(const Expr& b);
  Expr& operator*=(const Expr& b);
  Expr& operator/=(const Expr& b);

 private:
  struct Tag {};
  explicit Expr(Tag) {}
  int node_ = -1;
};

Expr operator-(const Expr& a);
Expr operator+(const Expr& a);
Expr operator+(const Expr& a, const Expr& b);
Expr operator-(const Expr& a, const Expr& b);
Expr operator*(const Expr& a, const Expr& b);
Expr operator/(const Expr& a, const Expr& b);
Expr exp(const Expr& a);
Expr log(const Expr& a);
Expr sigmoid(const Expr& a);
Expr tanh(const Expr& a);
Expr sin(const Expr& a);
Expr cos(const Expr& a);
/// a^n for n >= 0; n < 0 gives the constant 1, as hion::pow(Taylor, int) does.
Expr pow(const Expr& a, int n);

}  // namespace hion::codegen

#endif  // HION_CODEGEN_EXPRESSION_H_
