"""Read the `// sympy: begin NAME` ... `// sympy: end VAR` blocks of the analytics crate's
Rust source and translate them to SymPy expressions.

The blocks are written in a small Rust subset, so this is a plain tokenizer and
recursive-descent parser, not a Rust front end:

    statement := 'let' IDENT '=' expr ';'
    expr      := term (('+' | '-') term)*
    term      := unary (('*' | '/') unary)*
    unary     := '-' unary | postfix
    postfix   := primary ('.' IDENT [ '(' args ')' ] | '?')*
    primary   := NUMBER | STRING | IDENT | IDENT '(' args ')' | '(' expr ')'

Meaning: `p.FIELD` is the parameter symbol of that field and `p.m_a()` is m + m_f;
`.powi(n)`, `.sqrt()` and `.abs()` are what they say; `?` is the identity (the error path
is not part of the value); the guards `positive(x, "..")` and `nonzero(x, "..")` are `x`,
`sqrt_of(x, "..")` is `sqrt(x)`; a call of another marked function is replaced by that
function's block with its arguments substituted. Anything else is an error, so a block
written outside the subset fails loudly instead of being misread.
"""

import re
from pathlib import Path

import sympy as sp

TOKEN = re.compile(
    r"\s*(?:(?P<num>\d+(?:\.\d*)?(?:[eE][+-]?\d+)?)|(?P<str>\"[^\"]*\")"
    r"|(?P<id>[A-Za-z_][A-Za-z0-9_]*)|(?P<op>[-+*/(),.?=;]))"
)
BEGIN = re.compile(r"^\s*//\s*sympy:\s*begin\s+(\w+)\s*$")
END = re.compile(r"^\s*//\s*sympy:\s*end\s+(\w+)\s*$")
FN = re.compile(r"^\s*(?:pub(?:\(crate\))?\s+)?fn\s+(\w+)\s*\(([^)]*)\)")


def tokenize(text):
    pos, out = 0, []
    text = text.rstrip()
    while pos < len(text):
        mt = TOKEN.match(text, pos)
        if not mt or mt.end() == pos:
            raise SyntaxError(f"cannot tokenize at: {text[pos:pos + 30]!r}")
        pos = mt.end()
        kind = mt.lastgroup
        out.append((kind, mt.group(kind)))
    return out


class Block:
    """One marked block: the function it sits in, its parameters, statements, result."""

    def __init__(self, name, params, body, result, path):
        self.name, self.params, self.body, self.result, self.path = (
            name,
            params,
            body,
            result,
            path,
        )


def read_blocks(src_dir):
    """All marked blocks under `src_dir`, by name. Each block must sit in `fn NAME`."""
    blocks = {}
    for path in sorted(Path(src_dir).glob("*.rs")):
        lines = path.read_text().splitlines()
        current_fn = None
        i = 0
        while i < len(lines):
            fm = FN.search(lines[i])
            if fm:
                current_fn = (fm.group(1), fm.group(2))
            bm = BEGIN.search(lines[i])
            if bm:
                name = bm.group(1)
                if current_fn is None or current_fn[0] != name:
                    raise SyntaxError(f"{path}: block {name} is not inside fn {name}")
                params = [a.split(":")[0].strip() for a in current_fn[1].split(",") if a.strip()]
                body = []
                i += 1
                while not END.search(lines[i]):
                    body.append(lines[i].split("//")[0])
                    i += 1
                result = END.search(lines[i]).group(1)
                if name in blocks:
                    raise SyntaxError(f"block {name} defined twice")
                blocks[name] = Block(name, params, "\n".join(body), result, path)
            i += 1
    return blocks


class Translator:
    """Translate blocks to SymPy, given the symbols for `p`'s fields."""

    GUARDS = {"positive", "nonzero"}

    def __init__(self, blocks, fields):
        self.blocks, self.fields = blocks, fields

    def expr_of(self, name, args):
        """SymPy value of block `name` with its non-`p` parameters bound to `args`."""
        block = self.blocks[name]
        params = [q for q in block.params if q != "p"]
        if len(params) != len(args):
            raise TypeError(f"{name} takes {params}, got {len(args)} arguments")
        env = dict(zip(params, args))
        statements = [s for s in _split_statements(tokenize(block.body)) if s]
        for st in statements:
            if len(st) < 4 or st[0] != ("id", "let") or st[2] != ("op", "="):
                raise SyntaxError(f"{name}: only `let NAME = expr;` is allowed, got {st[:3]}")
            parser = _Parser(st[3:], env, self)
            env[st[1][1]] = parser.parse_all()
        if block.result not in env:
            raise SyntaxError(f"{name}: end marker names unknown {block.result}")
        return env[block.result]


def _split_statements(tokens):
    out, cur, depth = [], [], 0
    for t in tokens:
        if t == ("op", "("):
            depth += 1
        elif t == ("op", ")"):
            depth -= 1
        if t == ("op", ";") and depth == 0:
            out.append(cur)
            cur = []
        else:
            cur.append(t)
    if cur:
        raise SyntaxError(f"statement without `;`: {cur}")
    return out


class _Parser:
    def __init__(self, tokens, env, tr):
        self.t, self.i, self.env, self.tr = tokens, 0, env, tr

    def peek(self):
        return self.t[self.i] if self.i < len(self.t) else (None, None)

    def take(self, want=None):
        tok = self.peek()
        if want is not None and tok[1] != want:
            raise SyntaxError(f"expected {want!r}, got {tok[1]!r}")
        self.i += 1
        return tok

    def parse_all(self):
        e = self.expr()
        if self.i != len(self.t):
            raise SyntaxError(f"trailing tokens: {self.t[self.i:]}")
        return e

    def expr(self):
        e = self.term()
        while self.peek()[1] in ("+", "-"):
            op = self.take()[1]
            rhs = self.term()
            e = e + rhs if op == "+" else e - rhs
        return e

    def term(self):
        e = self.unary()
        while self.peek()[1] in ("*", "/"):
            op = self.take()[1]
            rhs = self.unary()
            e = e * rhs if op == "*" else e / rhs
        return e

    def unary(self):
        if self.peek()[1] == "-":
            self.take()
            return -self.unary()
        return self.postfix()

    def args(self):
        self.take("(")
        out = []
        while self.peek()[1] != ")":
            out.append(self.arg())
            if self.peek()[1] == ",":
                self.take()
        self.take(")")
        return out

    def arg(self):
        kind, val = self.peek()
        if kind == "str":
            self.take()
            return val
        if kind == "id" and val == "p" and self.t[self.i + 1][1] in (",", ")"):
            self.take()
            return "p"
        return self.expr()

    def postfix(self):
        e = self.primary()
        while self.peek()[1] in (".", "?"):
            if self.take()[1] == "?":
                continue
            _, name = self.take()
            if self.peek()[1] == "(":
                args = self.args()
                e = self.method(e, name, args)
            elif e == "p":
                if name not in self.tr.fields:
                    raise SyntaxError(f"unknown field p.{name}")
                e = self.tr.fields[name]
            else:
                raise SyntaxError(f"field access .{name} on a value")
        if isinstance(e, str):
            raise SyntaxError(f"bare {e!r} used as a value")
        return e

    def method(self, e, name, args):
        f = self.tr.fields
        if e == "p" and name == "m_a" and not args:
            return f["m"] + f["m_f"]
        if name == "powi" and len(args) == 1 and args[0].is_Integer:
            return e ** int(args[0])
        if name == "sqrt" and not args:
            return sp.sqrt(e)
        if name == "abs" and not args:
            return sp.Abs(e)
        raise SyntaxError(f"method .{name}({args}) is outside the subset")

    def primary(self):
        kind, val = self.take()
        if kind == "num":
            return sp.Rational(val)
        if val == "(":
            e = self.expr()
            self.take(")")
            return e
        if kind == "id":
            if self.peek()[1] == "(":
                args = self.args()
                return self.call(val, args)
            if val == "p":
                return "p"
            if val in self.env:
                return self.env[val]
            raise SyntaxError(f"unbound name {val}")
        raise SyntaxError(f"unexpected token {val!r}")

    def call(self, name, args):
        if name in Translator.GUARDS:
            return args[0]
        if name == "sqrt_of":
            return sp.sqrt(args[0])
        if name in self.tr.blocks:
            if not args or args[0] != "p":
                raise SyntaxError(f"call of {name} must pass p first")
            return self.tr.expr_of(name, args[1:])
        raise SyntaxError(f"call of {name} is outside the subset")
