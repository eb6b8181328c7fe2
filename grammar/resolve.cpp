// Operator-precedence resolution: turns the flat sequence the X3 `term` rule
// collects (prefix* operand (infix prefix* operand)*) into a SynTerm tree with
// an explicit operator stack (shunting-yard with Prolog priorities), so long
// chains like `a & b & ... & z` need no recursion.
#include <algorithm>
#include <string>

#include "grammar/parser_rules.hpp"

namespace pg::syntax::detail {

namespace {

std::string too_deep() {
  return "term nested too deeply (more than " + std::to_string(kMaxDepth) + " levels)";
}

struct Operand {
  SynTerm term;
  int pri;  // 0 for a primary or parenthesised term
  int depth;
};

struct PendingOp {
  const OpInfo* op;
  support::Loc loc;
};

void reduce(std::vector<Operand>& operands, std::vector<PendingOp>& ops) {
  PendingOp o = ops.back();
  ops.pop_back();
  SynTerm t;
  t.kind = SynKind::Compound;
  t.name = o.op->text;
  t.loc = o.loc;
  int depth;
  if (o.op->prefix) {
    Operand x = std::move(operands.back());
    operands.pop_back();
    depth = x.depth + 1;
    t.args.push_back(std::move(x.term));
  } else {
    Operand r = std::move(operands.back());
    operands.pop_back();
    Operand l = std::move(operands.back());
    operands.pop_back();
    depth = std::max(l.depth, r.depth) + 1;
    t.args.reserve(2);
    t.args.push_back(std::move(l.term));
    t.args.push_back(std::move(r.term));
  }
  if (depth > kMaxDepth) throw ParseError{o.loc, too_deep()};
  operands.push_back(Operand{std::move(t), o.op->pri, depth});
}

}  // namespace

Resolved resolve(OpSeq&& seq) {
  auto& items = seq.items;
  if (items.size() == 1 && items[0].kind == Item::Kind::Operand)
    return Resolved{std::move(items[0].term), items[0].depth};

  std::vector<Operand> operands;
  std::vector<PendingOp> ops;
  for (Item& it : items) {
    switch (it.kind) {
      case Item::Kind::Operand:
        operands.push_back(Operand{std::move(it.term), 0, it.depth});
        break;
      case Item::Kind::Prefix:
        // A prefix operator opens the right argument of the operator before it
        // (its priority always fits: fy 200 is below every right limit).
        ops.push_back(PendingOp{it.op, it.loc});
        break;
      case Item::Kind::Infix: {
        const OpInfo* o = it.op;
        while (!ops.empty() && ops.back().op->pri <= o->left) reduce(operands, ops);
        if (!ops.empty() && o->pri > ops.back().op->right) {
          const PendingOp& top = ops.back();
          throw ParseError{it.loc, std::string("operator priority clash: '") + o->text +
                                       "' cannot follow '" + top.op->text +
                                       "' without parentheses"};
        }
        ops.push_back(PendingOp{o, it.loc});
        break;
      }
    }
  }
  while (!ops.empty()) reduce(operands, ops);
  // The grammar guarantees exactly one operand is left.
  return Resolved{std::move(operands.back().term), operands.back().depth};
}

void push_operand(OpSeq& seq, SynTerm&& t) {
  Item it;
  it.kind = Item::Kind::Operand;
  it.term = std::move(t);
  seq.items.push_back(std::move(it));
}

void push_op(OpSeq& seq, const OpTok& tok, bool prefix) {
  Item it;
  it.kind = prefix ? Item::Kind::Prefix : Item::Kind::Infix;
  it.op = tok.op;
  it.loc = tok.loc;
  seq.items.push_back(std::move(it));
}

void add_arg(OpSeq& parent, OpSeq&& arg) {
  Resolved r = resolve(std::move(arg));
  Item& host = parent.items.back();
  if (r.depth + 1 > host.depth) {
    host.depth = r.depth + 1;
    if (host.depth > kMaxDepth) throw ParseError{host.term.loc, too_deep()};
  }
  host.term.args.push_back(std::move(r.term));
}

void add_paren(OpSeq& parent, OpSeq&& inner) {
  Resolved r = resolve(std::move(inner));
  Item it;
  it.kind = Item::Kind::Operand;
  it.term = std::move(r.term);
  it.depth = r.depth;
  parent.items.push_back(std::move(it));
}

void make_empty_list(OpSeq& parent) {
  SynTerm& t = parent.items.back().term;
  t.kind = SynKind::Atom;
  t.name = "[]";
}

}  // namespace pg::syntax::detail
