#!/usr/bin/env python3
"""Fails when one expression draws random numbers twice in an order C++ leaves unspecified.

Usage: check_draw_order.py [ROOT]      scan ROOT/src, ROOT/tests and ROOT/bench (ROOT defaults to
                                        the repository)
       check_draw_order.py --self-test  run the check on snippets it must reject and on snippets
                                        it must accept

The arguments of one call are evaluated in no fixed order, and so are the operands of most binary
operators: `f(rng.next_float(), rng.next_float())` or `rng.next_float() - rng.next_float()` gives
GCC and clang different values, hence different images or different test draws. Sequenced, and so
accepted: the elements of a braced list, separate statements and declarators, `&&`, `||`, `?:`,
the comma operator, assignments and (since C++17) `<<` and `>>`.

A draw is a call of one of DRAW_CALLS, a call `rng()` that is not a member access (`st.rng()`
returns the generator), or a call that is handed a generator (an argument named as in
GENERATORS). The scan is lexical: comments and string literals are blanked, brackets are matched,
and a parenthesis is a call when a name, `>`, `)` or `]` precedes it.
"""
import os
import re
import sys

DRAW_CALLS = {"next_float", "next_double", "next_u32", "next_bounded", "get_1d", "get_2d", "get_pixel_2d"}
GENERATORS = {"rng", "sampler", "gen", "engine"}
GROUPING_KEYWORDS = {"if", "while", "for", "switch", "return", "sizeof", "decltype", "alignof", "catch",
                     "static_assert", "noexcept", "co_return", "throw"}
# Tokens after which the next operand is sequenced (or evaluated conditionally).
SEQUENCING = {"&&", "||", "?", ":", ",", ";", "=", "+=", "-=", "*=", "/=", "%=", "&=", "|=", "^=", "<<=",
              ">>=", "<<", ">>"}
# Binary operators whose two operands are unsequenced.
UNSEQUENCED = {"+", "-", "*", "/", "%", "<", ">", "<=", ">=", "==", "!=", "&", "|", "^", "<=>"}
TOKEN = re.compile(r"[A-Za-z_][A-Za-z_0-9]*|\d[\w.']*|::|->|<<=|>>=|<=>|&&|\|\||<<|>>|[-+*/%&|^=!<>]=|\S")
SOURCE_EXTENSIONS = (".h", ".hpp", ".cpp", ".cc", ".inl")


def blank(src):
    """Comments, string and character literals replaced by spaces; newlines kept for line numbers."""
    pattern = re.compile(r'//[^\n]*|/\*.*?\*/|"(?:\\.|[^"\\\n])*"|\'(?:\\.|[^\'\\\n])*\'', re.S)
    return pattern.sub(lambda m: re.sub(r"[^\n]", " ", m.group()), src)


class Group:
    """A bracketed token range: kind is 'call', 'paren', 'brace', 'index' or 'file'."""

    def __init__(self, kind, line):
        self.kind, self.line, self.items = kind, line, []  # items: token strings and nested Groups


def parse(src):
    root, stack = Group("file", 1), []
    cur, line, pos = root, 1, 0
    for m in TOKEN.finditer(src):
        line += src.count("\n", pos, m.start())
        pos = m.start()
        t = m.group()
        if t in "([{":
            prev = cur.items[-1] if cur.items else None
            if t == "(":
                is_call = isinstance(prev, Group) and prev.kind in ("call", "paren", "index") or (
                    isinstance(prev, str) and (re.match(r"[A-Za-z_]", prev) and prev not in GROUPING_KEYWORDS
                                               or prev in (">",)))
                kind = "call" if is_call else "paren"
            else:
                kind = "brace" if t == "{" else "index"
            g = Group(kind, line)
            cur.items.append(g)
            stack.append(cur)
            cur = g
        elif t in ")]}":
            if stack:
                cur = stack.pop()
        else:
            cur.items.append(t)
    return root


def is_block(it, prev):
    """A brace group that holds statements (a body) rather than a braced list's elements."""
    return isinstance(it, Group) and it.kind == "brace" and (
        prev in (")", "else", "do", "try") or any(x == ";" for x in it.items))


def split(items, separators, blocks=False):
    """items cut at the separator tokens (and, with blocks, around statement bodies)."""
    parts, part = [], []
    for i, it in enumerate(items):
        prev = items[i - 1] if i > 0 else None
        if isinstance(it, str) and it in separators or blocks and is_block(it, prev):
            parts.append(part)
            part = []
        else:
            part.append(it)
    parts.append(part)
    return parts


def draws_in(items):
    """Whether a token range draws: a draw call, a bare rng(), or a call handed a generator."""
    for i, it in enumerate(items):
        if isinstance(it, Group):
            if draws_in(it.items):
                return True
            if it.kind == "call" and i > 0 and isinstance(items[i - 1], str):
                name = items[i - 1]
                member = i > 1 and items[i - 2] in (".", "->")
                if name in DRAW_CALLS or (name in GENERATORS and not member):
                    return True
                args = split(it.items, {","})
                if any(len(a) == 1 and a[0] in GENERATORS for a in args):
                    return True
    return False


def operands(segment):
    """A segment's operands: split at the unsequenced binary operators of its top level."""
    return split(segment, UNSEQUENCED)


def check(group, path, out):
    if group.kind == "call":
        args = split(group.items, {","})
        drawing = [a for a in args if draws_in(a)]
        if len(drawing) >= 2:
            out.append(f"{path}:{group.line}: {len(drawing)} arguments of one call draw random numbers "
                       "(their order is unspecified): draw them in statements of their own")
        pieces = args
    elif group.kind == "brace":
        pieces = split(group.items, {",", ";"})
    else:
        pieces = [group.items]
    for piece in pieces:
        for segment in split(piece, SEQUENCING, blocks=True):
            if sum(1 for o in operands(segment) if draws_in(o)) >= 2:
                line = next((it.line for it in segment if isinstance(it, Group)), group.line)
                out.append(f"{path}:{line}: both operands of an operator draw random numbers (their order "
                           "is unspecified): draw them in statements of their own")
    for it in group.items:
        if isinstance(it, Group):
            check(it, path, out)


def scan_text(text, path):
    out = []
    check(parse(blank(text)), path, out)
    return out


def scan_tree(root):
    out = []
    for top in ("src", "tests", "bench"):
        for dirpath, _, files in os.walk(os.path.join(root, top)):
            for f in sorted(files):
                if f.endswith(SOURCE_EXTENSIONS):
                    p = os.path.join(dirpath, f)
                    with open(p, encoding="utf-8", errors="replace") as fh:
                        out += scan_text(fh.read(), os.path.relpath(p, root))
    return out


REJECT = [
    "void f() { g(rng.next_float(), rng.next_float()); }",
    "auto e = sample_Le(light, {rng.next_float(), rng.next_float()},\n    {rng.next_float(), rng.next_float()});",
    "Vec3f v(rng(), rng(), rng());",
    "float d = rng.next_float() - rng.next_float();",
    "float d = 2 * sampler.get_1d() + sampler.get_2d().x;",
    "x = std::min<float>(u(rng), u(rng));",
    "if (st.rng().next_float() < st.rng().next_float()) {}",
    "h = hash(random_in(rng, b), random_direction(rng));",
    "void f() { for (int i = 0; i < n; ++i) { x += u(rng) * u(rng); } }",
]
ACCEPT = [
    "Vec3f v{rng.next_float(), rng.next_float(), rng.next_float()};",
    "const float u = rng.next_float(), v = rng.next_float();",
    "x = rng.next_float() < 0.5f ? rng.next_float() : 1 - rng.next_float();",
    "bool b = rng.next_float() < a && rng.next_float() < c;",
    "p[int(rng.next_bounded(3))] = rng.next_float();",
    "const bool large = st.rng().next_float() < p_large;",
    "Ray r{random_in(rng, b), random_direction(rng)};",
    "g(rng.next_float()); g(rng.next_float());",
    "// g(rng.next_float(), rng.next_float());\nconst char* s = \"f(rng(), rng())\";",
    "Vec2f u = use_pixel ? s.get_pixel_2d() : (s.get_2d(), s.get_2d());",
    "float y = 2 * rng.next_float() - 1;",
    "Li(scene, ray, sampler, options);",
    "inline Vec3f a(Pcg32& rng) { return {rng.next_float()}; }\ninline Vec3f b(Pcg32& rng) { return {rng.next_float()}; }",
    "namespace { float f() { return rng.next_float(); } } float g() { return rng.next_float(); }",
]


def self_test():
    failures = []
    for snippet in REJECT:
        if not scan_text(snippet, "reject.cpp"):
            failures.append(f"not rejected: {snippet!r}")
    for snippet in ACCEPT:
        found = scan_text(snippet, "accept.cpp")
        if found:
            failures.append(f"rejected: {snippet!r}: {found}")
    for f in failures:
        print("check_draw_order self-test:", f)
    if not failures:
        print(f"check_draw_order self-test: {len(REJECT)} snippets rejected, {len(ACCEPT)} accepted")
    return 1 if failures else 0


def main(argv):
    if argv[1:] == ["--self-test"]:
        return self_test()
    root = argv[1] if len(argv) > 1 else os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")
    found = scan_tree(root)
    for f in found:
        print(f)
    if not found:
        print("check_draw_order: no expression draws random numbers in an unspecified order")
    return 1 if found else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
