// Hion codegen — the recording scalar (see expression.h).
#include "hion/codegen/expression.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

#include "hion/scalar.h"

namespace hion::codegen {
namespace {

thread_local Tape* active_tape = nullptr;

std::uint64_t Bits(double v) {
  std::uint64_t bits = 0;
  std::memcpy(&bits, &v, sizeof bits);
  return bits;
}

// The value of an operation on constants, computed in double the way hion::Taylor<double, 0>
// computes it (so folding changes nothing in the double model).
double Fold(Op op, double a, double b, int n) {
  switch (op) {
    case Op::kNeg: return -a;
    case Op::kAdd: return a + b;
    case Op::kSub: return a - b;
    case Op::kMul: return a * b;
    case Op::kDiv: return a / b;
    case Op::kExp: return std::exp(a);
    case Op::kLog: return std::log(a);
    case Op::kSigmoid: return hion::sigmoid(a);
    case Op::kTanh: return std::tanh(a);
    case Op::kSin: return std::sin(a);
    case Op::kCos: return std::cos(a);
    case Op::kPow: {
      double r = 1.0;
      while (n > 0) {
        if (n & 1) r *= a;
        n >>= 1;
        if (n > 0) a *= a;
      }
      return r;
    }
    case Op::kInput:
    case Op::kConstant: break;
  }
  return 0.0;
}

bool IsBinary(Op op) {
  return op == Op::kAdd || op == Op::kSub || op == Op::kMul || op == Op::kDiv;
}

}  // namespace

int Tape::Add(const Node& node) {
  const Key key{static_cast<int>(node.op), node.a, node.b, node.n, Bits(node.value)};
  const auto it = index_.find(key);
  if (it != index_.end()) return it->second;
  nodes_.push_back(node);
  const int index = static_cast<int>(nodes_.size()) - 1;
  index_.emplace(key, index);
  return index;
}

int Tape::Input(int index) {
  Node node;
  node.op = Op::kInput;
  node.n = index;
  return Add(node);
}

int Tape::Constant(double value) {
  Node node;
  node.op = Op::kConstant;
  node.value = value;
  return Add(node);
}

int Tape::Apply(Op op, int a, int b, int n) {
  const bool binary = IsBinary(op);
  const bool a_constant = IsConstant(a);
  const bool b_constant = binary && IsConstant(b);
  if (a_constant && (!binary || b_constant))
    return Constant(Fold(op, node(a).value, binary ? node(b).value : 0.0, n));
  // Exact identities: the runtime's Taylor arithmetic gives bit-identical results for them.
  const auto is = [&](int i, double v) { return IsConstant(i) && node(i).value == v; };
  if (op == Op::kMul && is(b, 1.0)) return a;
  if (op == Op::kMul && is(a, 1.0)) return b;
  if ((op == Op::kAdd || op == Op::kSub) && is(b, 0.0)) return a;
  if (op == Op::kAdd && is(a, 0.0)) return b;
  if (op == Op::kDiv && is(b, 1.0)) return a;
  if (op == Op::kPow && n == 1) return a;
  if (op == Op::kPow && n <= 0) return Constant(1.0);
  Node node;
  node.op = op;
  node.a = a;
  node.b = binary ? b : -1;
  node.n = op == Op::kPow ? n : 0;
  return Add(node);
}

Tape& Tape::Active() {
  if (active_tape == nullptr) {
    std::fputs("hion::codegen::Expr used outside a Tape::Scope\n", stderr);
    std::abort();
  }
  return *active_tape;
}

Tape::Scope::Scope(Tape* tape) : previous_(active_tape) { active_tape = tape; }
Tape::Scope::~Scope() { active_tape = previous_; }

Expr::Expr() : Expr(0.0) {}
Expr::Expr(double value) : node_(Tape::Active().Constant(value)) {}

namespace {
Expr Unary(Op op, const Expr& a, int n = 0) {
  return Expr::FromNode(Tape::Active().Apply(op, a.node(), -1, n));
}
Expr Binary(Op op, const Expr& a, const Expr& b) {
  return Expr::FromNode(Tape::Active().Apply(op, a.node(), b.node()));
}
}  // namespace

Expr& Expr::operator+=(const Expr& b) { return *this = *this + b; }
Expr& Expr::operator-=(const Expr& b) { return *this = *this - b; }
Expr& Expr::operator*=(const Expr& b) { return *this = *this * b; }
Expr& Expr::operator/=(const Expr& b) { return *this = *this / b; }

Expr operator-(const Expr& a) { return Unary(Op::kNeg, a); }
Expr operator+(const Expr& a) { return a; }
Expr operator+(const Expr& a, const Expr& b) { return Binary(Op::kAdd, a, b); }
Expr operator-(const Expr& a, const Expr& b) { return Binary(Op::kSub, a, b); }
Expr operator*(const Expr& a, const Expr& b) { return Binary(Op::kMul, a, b); }
Expr operator/(const Expr& a, const Expr& b) { return Binary(Op::kDiv, a, b); }
Expr exp(const Expr& a) { return Unary(Op::kExp, a); }
Expr log(const Expr& a) { return Unary(Op::kLog, a); }
Expr sigmoid(const Expr& a) { return Unary(Op::kSigmoid, a); }
Expr tanh(const Expr& a) { return Unary(Op::kTanh, a); }
Expr sin(const Expr& a) { return Unary(Op::kSin, a); }
Expr cos(const Expr& a) { return Unary(Op::kCos, a); }
Expr pow(const Expr& a, int n) { return Unary(Op::kPow, a, n); }

}  // namespace hion::codegen
