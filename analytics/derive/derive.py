#!/usr/bin/env python3
"""Derive the closed forms of the Whirl Model (Leine, van Campen & Keultjes 2002,
Sections 7.2-7.4) from its equilibrium equations, prove that the expressions in the Rust
source of the analytics crate equal them, compare them with the formulas as printed in
the paper, and write golden values.

    python3 analytics/derive/derive.py           # prove, then rewrite goldens.txt
    python3 analytics/derive/derive.py --check   # prove, and fail if goldens.txt is stale

Exit status 1 when a proof fails, when the set of printed formulas that disagree with
the derivation is not the documented one (ERRATA.md), or (with --check) when goldens.txt
differs from freshly computed values.

Every proof is two checks: `simplify(rust - derived) == 0` with all parameters positive
symbols, and exact (rational/algebraic) equality at random rational parameter points.
The Rust expression is read from between the `// sympy: begin NAME` and `// sympy: end VAR`
markers in analytics/src/*.rs (see rust_subset.py).
"""

import argparse
import os
import random
import sys
import time
from pathlib import Path

import mpmath
import sympy as sp

from rust_subset import Translator, read_blocks

HERE = Path(__file__).resolve().parent
SRC = HERE.parent / "src"
GOLDENS = HERE / "goldens.txt"
DIGITS = 34  # significant digits written; mpmath works with 50

# Printed formulas the derivation contradicts, as listed in ERRATA.md.
EXPECTED_ERRATA = {"7.25"}

# ---------------------------------------------------------------------------------------
# Symbols. Parameters are positive (the proofs use it, e.g. sqrt(c**2) = c); cases with a
# parameter at zero are obtained by substitution.
m, c, k, m_f, D, R, R_c, k_b, mu_b, B1, B2 = sp.symbols(
    "m c k m_f D R R_c k_b mu_b B1 B2", positive=True
)
w, r = sp.symbols("omega r", positive=True)  # rotor speed, radius
FIELDS = {
    "m": m, "c": c, "k": k, "m_f": m_f, "d": D, "r": R, "r_c": R_c,
    "k_b": k_b, "mu_b": mu_b, "b1": B1, "b2": B2,
}
PARAMS = list(FIELDS.values())
m_a = m + m_f

# The Whirl Model (7.4), written as "left side - right side = 0", with the state (r, rd, Om)
# and the contact forces F_N, F_T as free symbols.
rd, rdd, Om, Omd, F_N, F_T = sp.symbols("rd rdd Omega Omegad F_N F_T")
psi1, psi2 = B1 * r**2, B2 * r**2
RADIAL = (m_a * (rdd - Om**2 * r) + (c + D + psi2) * rd
          + (k - m_f * w**2 / 4 + m_f * w * Om + psi1) * r + F_N)
TANGENTIAL = (m_a * (Omd * r + 2 * rd * Om) + (c + D + psi2) * Om * r
              - m_f * w * rd - (D + psi2) * (w / 2) * r - F_T)
# Equilibrium: rd = rdd = Omd = 0.
EQ_RADIAL = RADIAL.subs({rd: 0, rdd: 0, Omd: 0})
EQ_TANGENTIAL = TANGENTIAL.subs({rd: 0, rdd: 0, Omd: 0})


def only_root(eq, x):
    sols = sp.solve(eq, x)
    if len(sols) != 1:
        raise AssertionError(f"expected one root in {x}, got {sols}")
    return sols[0]


def quadratic_roots(eq, x):
    """The two roots (-b +- sqrt(b^2 - 4 a c)) / (2 a) of the quadratic eq in x, with
    factored coefficients; checked by substitution."""
    a2, a1, a0 = (sp.factor(cf) for cf in sp.Poly(eq, x).all_coeffs())
    disc = sp.factor(a1**2 - 4 * a2 * a0)
    roots = [(-a1 + sign * sp.sqrt(disc)) / (2 * a2) for sign in (1, -1)]
    for root in roots:
        assert sp.expand(sp.numer(sp.together(eq.subs(x, root)))) == 0
    return roots


def positive_root_of_square(eq, x):
    """eq is a polynomial in x containing only even powers and linear in x**2: solve for
    x**2 and return the positive square root."""
    X2 = sp.Symbol("X2", positive=True)
    poly = sp.Poly(sp.expand(eq), x)
    if any(deg % 2 for (deg,) in poly.monoms()) or poly.degree() != 2:
        raise AssertionError(f"{eq} is not linear in {x}**2")
    return sp.sqrt(only_root(poly.as_expr().subs(x**2, X2), X2))


# ---------------------------------------------------------------------------------------
# Derivations. Each returns a SymPy expression in the parameter symbols (and w, r).

def derive():
    d = {}
    # 7.2: no contact, F_N = F_T = 0.
    d["omega_e"] = only_root(sp.cancel(EQ_TANGENTIAL.subs(F_T, 0) / r), Om)  # (7.5)
    radial_e = sp.cancel(EQ_RADIAL.subs(F_N, 0) / r)                          # (7.6)/r
    branch_e2 = sp.together(radial_e.subs(Om, d["omega_e"]))                  # (7.8)
    num_e2 = sp.numer(branch_e2)  # denominator (c + D + psi2)**2 > 0
    d["omega_e2"] = positive_root_of_square(num_e2, w)
    d["omega_c"] = d["omega_e2"].subs(r, 0)                                    # (7.9)
    d["omega_ca"] = sp.simplify(d["omega_c"].subs({D: 0, B2: 0}))            # (7.13)
    d["omega_cb"] = sp.simplify(d["omega_c"].subs(c, 0))                     # (7.17)
    d["omega_f"] = d["omega_e2"].subs(r, R_c)                                 # point f
    # Cases (a), (b) of the e2 radius, (7.12), (7.16): radius of e2 at speed w.
    R2 = sp.Symbol("R2", positive=True)
    for case, sub in (("a", {D: 0, B2: 0}), ("b", {c: 0, B2: 0})):
        num = sp.numer(sp.together(branch_e2.subs(sub)))
        d[f"r_e{case}"] = sp.sqrt(only_root(num.subs(r**2, R2), R2))

    # 7.3: pure rolling, v_rel = Om r + w R = 0.
    omega_p = only_root(Om * r + w * R, Om)                                   # (7.18)
    d["rolling_normal_force"] = only_root(EQ_RADIAL.subs(Om, omega_p), F_N)   # (7.19)
    d["rolling_tangential_force"] = sp.expand(
        only_root(EQ_TANGENTIAL.subs(Om, omega_p), F_T))                       # (7.20)
    fn_stiff = sp.expand(d["rolling_normal_force"].subs(r, R_c))             # (7.23)
    ft_stiff = sp.expand(d["rolling_tangential_force"].subs(r, R_c))         # (7.24)
    d["stiff_wall_normal_force"], d["stiff_wall_tangential_force"] = fn_stiff, ft_stiff
    poly_fn = sp.Poly(fn_stiff, w)
    assert poly_fn.degree() == 2 and poly_fn.coeff_monomial(w) == 0
    d["stiff_wall_inertia"] = sp.factor(poly_fn.coeff_monomial(w**2))        # A
    assert sp.simplify(poly_fn.coeff_monomial(1) + (k + B1 * R_c**2) * R_c) == 0
    d["stiff_wall_damping"] = sp.factor(sp.cancel(-ft_stiff / w))            # C
    assert not d["stiff_wall_damping"].has(w)
    d["omega_b"] = positive_root_of_square(fn_stiff, w)                      # (7.25)
    # omega_d: F_T = -mu_b F_N, i.e. P(w) = F_T + mu_b F_N = 0, quadratic in w.
    d["poly_d"] = sp.expand(ft_stiff + mu_b * fn_stiff)
    roots = quadratic_roots(d["poly_d"], w)
    # For k + B1 R_c^2 > 0 the product of the roots is -(k + B1 R_c^2) R_c / A < 0: one
    # root is positive, and it is the larger one.
    pd = sp.Poly(d["poly_d"], w)
    assert sp.simplify(pd.coeff_monomial(1) / pd.coeff_monomial(w**2)
                       + (k + B1 * R_c**2) * R_c / d["stiff_wall_inertia"]) == 0
    pt = random_point(random.Random(1))
    d["omega_d"] = max(roots, key=lambda e: sp.N(e.subs(pt)))
    # (7.27): P = 0 as w^2 = w_b^2 + C w / (mu_b A), with w -> w_b on the right.
    A, C = d["stiff_wall_inertia"], d["stiff_wall_damping"]
    assert sp.simplify(d["poly_d"] / (mu_b * A)
                       - (w**2 - d["omega_b"]**2 - C * w / (mu_b * A))) == 0
    d["omega_d_approx"] = sp.sqrt(d["omega_b"]**2 + C * d["omega_b"] / (mu_b * A))
    # r_p (7.21, 7.22): B1 = 0, F_N = k_b (r - R_c); times r it is a quadratic in r.
    d["poly_r_p"] = sp.expand(((d["rolling_normal_force"] - k_b * (r - R_c)) * r).subs(B1, 0))
    roots = quadratic_roots(d["poly_r_p"], r)
    pr = sp.Poly(d["poly_r_p"], r)
    a_r = -pr.coeff_monomial(r**2)  # k + k_b - m_f w^2 / 4
    # Product of the roots -m_a w^2 R^2 / a: for a > 0 one positive root, the larger one.
    assert sp.simplify(pr.coeff_monomial(1) / pr.coeff_monomial(r**2)
                       + m_a * w**2 * R**2 / a_r) == 0
    pt = random_point(random.Random(2))
    d["r_p"] = max(roots, key=lambda e: sp.N(e.subs(pt)))

    # 7.4: slope of the slipping branch at f. Slipping: F_N = k_b (r - R_c), F_T = -mu_b F_N.
    E1 = EQ_RADIAL.subs(F_N, k_b * (r - R_c))            # (7.28)
    E2 = EQ_TANGENTIAL.subs(F_T, -mu_b * k_b * (r - R_c))  # (7.29)
    # The point f: r = R_c, Om = Omega_e(R_c) (7.30), and (7.31) holds. (7.31) is linear in
    # k, so the point f is parametrised by its speed w: k = k_f(w). Every k > -B1 R_c^2
    # belongs to exactly one w = omega_f > 0, so results in w are results in k.
    d["k_f"] = only_root(num_e2.subs(r, R_c), k)
    at_f = {r: R_c, Om: d["omega_e"].subs(r, R_c)}
    # d/dw E(r(w), Om(w), w) = E_r dr + E_Om dOm + E_w = 0 for E1, E2: Cramer's rule.
    (a1, b1, c1), (a2, b2, c2) = (
        [sp.cancel(sp.diff(E, x).subs(at_f).subs(k, d["k_f"])) for x in (r, Om, w)]
        for E in (E1, E2))
    det = a1 * b2 - a2 * b1
    d["drs_domega_f_w"] = sp.cancel((b1 * c2 - b2 * c1) / det)  # at f, as a function of w
    d["domega_s_w"] = sp.cancel((a2 * c1 - a1 * c2) / det)
    d["drs_domega_f"] = d["drs_domega_f_w"].subs(w, d["omega_f"])
    # Cases (a), (b): leading term for k_b -> oo at D = 0 (resp. c = 0), B2 = 0.
    for case, sub in (("a", {D: 0, B2: 0}), ("b", {c: 0, B2: 0})):
        s = sp.cancel(d["drs_domega_f_w"].subs(sub) * k_b)
        lead = sp.limit(s, k_b, sp.oo) / k_b
        d[f"drs_domega_f_case_{case}_w"] = lead
        d[f"drs_domega_f_case_{case}"] = lead.subs(w, sp.simplify(d["omega_f"].subs(sub)))
    return d


# ---------------------------------------------------------------------------------------
# The formulas as printed in the extracted paper text, transcribed literally.

def printed(d):
    """(equation, printed expression, derived expression) triples: equal unless erratum."""
    K = k + B1 * R_c**2
    A_pr = m_a * R**2 / R_c + m_f * (R_c / 4 + R)
    C_pr = c * R + (D + B2 * R_c**2) * (R + R_c / 2)
    wb2_pr = K * R_c / (R**2 / m_a + m_f * R_c / 4 + m_f * R)           # (7.25) as printed
    a_r = k + k_b - w**2 / 4 * m_f
    b_r = k_b * R_c + m_f * w**2 * R
    q = D / (c + D)
    out = [
        ("7.5", (D + B2 * r**2) / (c + D + B2 * r**2) * w / 2, d["omega_e"]),
        ("7.9", 4 * k * (c + D)**2 / (c**2 * m_f + D**2 * m), d["omega_c"]**2),
        ("7.12", sp.sqrt((w**2 / 4 * m_f - k) / B1), d["r_ea"]),
        ("7.13", 2 * sp.sqrt(k / m_f), d["omega_ca"]),
        ("7.16", sp.sqrt((w**2 / 4 * m - k) / B1), d["r_eb"]),
        ("7.17", 2 * sp.sqrt(k / m), d["omega_cb"]),
        ("7.21", a_r * r**2 - b_r * r - m_a * w**2 * R**2, -d["poly_r_p"]),
        ("7.22", (b_r + sp.sqrt(b_r**2 + 4 * m_a * w**2 * R**2 * a_r)) / (2 * a_r), d["r_p"]),
        ("7.23", m_a * w**2 * R**2 / R_c - (k - w**2 / 4 * m_f + B1 * R_c**2) * R_c + w**2 * R * m_f,
         d["stiff_wall_normal_force"]),
        ("7.24", -(c + D + B2 * R_c**2) * w * R - (D + B2 * R_c**2) * w / 2 * R_c,
         d["stiff_wall_tangential_force"]),
        ("7.25", wb2_pr, d["omega_b"]**2),
        ("7.26", -mu_b * A_pr * w**2 + C_pr * w + mu_b * R_c * K, -d["poly_d"]),
        ("7.27", d["omega_b"]**2 + C_pr / (mu_b * A_pr) * d["omega_b"], d["omega_d_approx"]**2),
        # (7.34) at B2 = 0, as a function of w at f.
        ("7.34", (q / 2 - mu_b * k_b / (c + D) / R_c * d["drs_domega_f_w"]).subs(B2, 0),
         d["domega_s_w"].subs(B2, 0)),
        ("7.35", (sp.Rational(1, 2) * w * R_c / (c + D)**2 * (D**2 * m + c**2 * m_f)
                  / (k_b * (1 + 2 * B1 / k_b * R_c**2 - mu_b * w / (c + D)**2 * (m_f * c - m * D)))),
         d["drs_domega_f_w"].subs(B2, 0)),
        ("7.36", sp.Rational(1, 2) * w * R_c * m_f / (k_b * (1 - mu_b * w * m_f / c)),
         d["drs_domega_f_case_a_w"]),
        ("7.37", sp.Rational(1, 2) * w * R_c * m / (k_b * (1 + mu_b * w * m / D)),
         d["drs_domega_f_case_b_w"]),
    ]
    return out


# ---------------------------------------------------------------------------------------
# Proof machinery.

def random_point(rng):
    """Random positive rationals for every parameter and for w, r. They need not be a
    physical equilibrium: the identities proved are algebraic (a radicand that comes out
    negative is the same imaginary number on both sides)."""
    pt = {s: sp.Rational(rng.randint(1, 30), rng.randint(1, 10)) for s in PARAMS}
    pt[k_b] = sp.Rational(rng.randint(50, 500), rng.randint(1, 3))
    pt[w] = sp.Rational(rng.randint(1, 40), rng.randint(4, 10))
    pt[r] = sp.Rational(rng.randint(1, 20), rng.randint(1, 10))
    return pt


def canonical_radicals(e):
    """Rewrite every square root with its radicand factored into irreducible polynomials,
    so that equal radicals written differently look alike to simplify (with positive
    symbols, sqrt of a product splits into the product of square roots)."""
    return e.replace(lambda x: x.is_Pow and x.exp.is_Rational and x.exp.q == 2,
                     lambda x: sp.Pow(sp.factor(sp.cancel(x.base)), x.exp))


def equal(a, b, rng, points=3, reparam=None):
    """True if a == b symbolically and exactly at `points` random rational points.
    `reparam` (a substitution applied to both sides for the symbolic check) replaces a
    parameter by a bijective function of another, e.g. k by k_f(omega)."""
    sa, sb = (a, b) if reparam is None else (a.subs(reparam), b.subs(reparam))
    if sp.simplify(canonical_radicals(sa) - canonical_radicals(sb)) != 0:
        return False
    for _ in range(points):
        pt = random_point(rng)
        va, vb = a.subs(pt), b.subs(pt)
        if sp.simplify(sp.radsimp(va - vb)) != 0:
            return False
    return True


# Rust function -> name of the derived expression it must equal.
RUST_PROOFS = [
    "omega_e", "omega_e2", "omega_c", "omega_ca", "omega_cb", "omega_f",
    "rolling_normal_force", "rolling_tangential_force",
    "stiff_wall_normal_force", "stiff_wall_tangential_force",
    "stiff_wall_inertia", "stiff_wall_damping",
    "omega_b", "omega_d", "omega_d_approx", "r_p",
    "drs_domega_f", "drs_domega_f_case_a", "drs_domega_f_case_b",
]
ARG_SYMBOLS = {"omega": w, "r_e": r, "r": r}
# The slope at f is compared with the point f parametrised by its speed (k = k_f(omega)).
REPARAM = {"drs_domega_f": "k_f"}


def prove(d, failures):
    blocks = read_blocks(SRC)
    tr = Translator(blocks, FIELDS)
    rng = random.Random(20020209)
    missing = set(RUST_PROOFS) - set(blocks)
    unproved = set(blocks) - set(RUST_PROOFS)
    for name in sorted(missing):
        failures.append(f"no sympy block for {name} in the Rust source")
    for name in sorted(unproved):
        failures.append(f"sympy block {name} has no derivation here")
    for name in RUST_PROOFS:
        if name in missing:
            continue
        args = [ARG_SYMBOLS[a] for a in blocks[name].params if a != "p"]
        rust = tr.expr_of(name, args)
        ok = equal(rust, d[name], rng, reparam=REPARAM.get(name) and {k: d[REPARAM[name]]})
        print(f"  {'ok  ' if ok else 'FAIL'} {name:30} ({blocks[name].path.name})")
        if not ok:
            failures.append(f"Rust {name} differs from its derivation")


def extra_proofs(d, failures):
    """Statements of the paper about the results, proved or refuted."""
    checks = []
    # (7.27) agrees with the exact omega_d^2 to first order in the damping: scale c, D, B2
    # by t; omega_d^2 - approx^2 and its t-derivative vanish at t = 0.
    t = sp.Symbol("t", positive=True)
    scale = {c: t * c, D: t * D, B2: t * B2}
    diff = d["omega_d"].subs(scale)**2 - d["omega_d_approx"].subs(scale)**2
    first_order = (sp.simplify(canonical_radicals(diff.subs(t, 0))) == 0
                   and sp.simplify(canonical_radicals(sp.diff(diff, t).subs(t, 0))) == 0)
    checks.append(("7.27 is exact to first order in (c, D, B2)", first_order))
    # Evidence on (7.25): without damping the positive root of the paper's own (7.26) is
    # omega_b of the corrected (7.25); with the printed (7.25), Appendix C would give
    # omega_b > omega_d, against the paper's "damping causes omega_d > omega_b".
    undamped = {c: 0, D: 0, B2: 0}
    checks.append(("(7.26) without damping has the root omega_b of corrected (7.25)",
                   sp.simplify(canonical_radicals(d["omega_d"].subs(undamped) - d["omega_b"])) == 0))
    wb_printed = sp.sqrt(dict((e, p) for e, p, _ in printed(d))["7.25"])
    appc = {FIELDS[f]: sp.Rational(v) for f, v in SETS["leine2002"].items()}
    checks.append(("Appendix C: printed (7.25) gives omega_b > omega_d (contradiction)",
                   sp.N(wb_printed.subs(appc)) > sp.N(d["omega_d"].subs(appc))))
    # omega_d > omega_b: P(omega_b) = F_T(omega_b) < 0 and P is increasing past its larger root.
    P_at_b = d["poly_d"].subs(w, d["omega_b"])
    checks.append(("P(omega_b) = F_T(omega_b), so omega_d > omega_b",
                   sp.simplify(P_at_b - d["stiff_wall_tangential_force"].subs(w, d["omega_b"])) == 0))
    # On the slipping branch at f, dr/domega -> 0 as k_b -> oo.
    checks.append(("dr_s/domega -> 0 as k_b -> oo",
                   sp.limit(d["drs_domega_f_w"], k_b, sp.oo) == 0))
    # With B1, (7.19) times r_p is a quartic (not a cubic) in r_p, without a cubic term.
    quartic = sp.Poly(sp.expand((d["rolling_normal_force"] - k_b * (r - R_c)) * r), r)
    checks.append(("(7.19) times r_p is a quartic in r_p with no r_p^3 term",
                   quartic.degree() == 4 and quartic.coeff_monomial(r**3) == 0))
    # r_p -> R_c as k_b -> oo.
    checks.append(("r_p -> R_c as k_b -> oo", sp.limit(d["r_p"], k_b, sp.oo) == R_c))
    # The correct bounds on omega_c: with q = D/(c + D),
    # 4 k / omega_c^2 = m_f (1-q)^2 + m q^2 = m m_f/(m + m_f) + (m + m_f)(q - m_f/(m + m_f))^2,
    # so omega_c^2 <= omega_ca^2 + omega_cb^2; and <= max(m, m_f), so omega_c >= min(...).
    q = D / (c + D)
    ident = sp.simplify(4 * k / d["omega_c"]**2
                        - (m * m_f / (m + m_f) + (m + m_f) * (q - m_f / (m + m_f))**2))
    checks.append(("4k/omega_c^2 = m m_f/m_a + m_a (q - m_f/m_a)^2", ident == 0))
    # omega_c < omega_ca  <=>  4k/omega_c^2 > m_f  <=>  q (2 m_f - q m_a) < 0  <=>  q > 2 m_f/m_a;
    # omega_c > omega_cb  <=>  m - 4k/omega_c^2 = (1 - q)(m (1 + q) - m_f (1 - q)) > 0.
    checks.append(("m_f - 4k/omega_c^2 = q (2 m_f - q m_a)",
                   sp.simplify(m_f - 4 * k / d["omega_c"]**2 - q * (2 * m_f - q * m_a)) == 0))
    checks.append(("m - 4k/omega_c^2 = (1 - q)(m (1 + q) - m_f (1 - q))",
                   sp.simplify(m - 4 * k / d["omega_c"]**2
                               - (1 - q) * (m * (1 + q) - m_f * (1 - q))) == 0))
    # The paper's claim omega_cb < omega_c < omega_ca for m_f/m < 1 fails, e.g. here:
    pt = {m: 2, m_f: 1, c: sp.Rational(3, 10), D: sp.Rational(1, 10), k: 1}
    refuted = (sp.N(d["omega_c"].subs(pt)) > sp.N(d["omega_ca"].subs(pt)))
    checks.append(("counterexample to 'omega_c < omega_ca for m_f/m < 1' (m=2, m_f=1)", refuted))
    for text, ok in checks:
        print(f"  {'ok  ' if ok else 'FAIL'} {text}")
        if not ok:
            failures.append(text)


def compare_printed(d, failures):
    rng = random.Random(11)
    differs = set()
    for eq, pr, der in printed(d):
        ok = equal(sp.sympify(pr), sp.sympify(der), rng, points=2)
        print(f"  ({eq}) {'agrees' if ok else 'DIFFERS from the derivation'}")
        if not ok:
            differs.add(eq)
    if differs != EXPECTED_ERRATA:
        failures.append(f"printed formulas differing: {sorted(differs)}, "
                        f"ERRATA.md lists {sorted(EXPECTED_ERRATA)}")


# ---------------------------------------------------------------------------------------
# Goldens.

R_ = sp.Rational
SETS = {
    # Appendix C of the paper.
    "leine2002": dict(m=1, c=R_("0.3"), k=1, m_f=1, d=R_("0.1"), r=2, r_c=1, k_b=50,
                      mu_b=R_("0.5"), b1=R_("0.1"), b2=0),
    # mu_b omega_f m_f / c < 1: e3 leaves f with a positive slope (and m_f/m < 1).
    "stable_f": dict(m=1, c=2, k=1, m_f=R_("0.5"), d=R_("0.1"), r=R_("1.5"), r_c=R_("0.5"),
                     k_b=100, mu_b=R_("0.2"), b1=R_("0.2"), b2=0),
    # Nonlinear fluid damping B2 > 0.
    "fluid_b2": dict(m=R_("1.5"), c=R_("0.2"), k=2, m_f=R_("0.8"), d=R_("0.3"), r=1,
                     r_c=R_("0.8"), k_b=400, mu_b=R_("0.3"), b1=R_("0.5"), b2=R_("0.05")),
    # Case (a): frictionless fluid, D = B2 = 0, and B1 = 0.
    "case_a": dict(m=1, c=R_("0.3"), k=1, m_f=1, d=0, r=2, r_c=1, k_b=50, mu_b=R_("0.5"),
                   b1=0, b2=0),
    # Case (b): no structural damping, c = 0, and B1 = 0.
    "case_b": dict(m=1, c=0, k=1, m_f=R_("0.5"), d=R_("0.2"), r=2, r_c=1, k_b=50,
                   mu_b=R_("0.5"), b1=0, b2=0),
}
OMEGAS_R_P = ["0.25", "0.5", "1", "2", "4", "8", "16"]
OMEGAS_FORCES = ["0.5", "2"]
POINTS_OMEGA_E = [("0.5", "3"), ("1", "0.75")]
POINTS_ROLLING = [("2", "1.25"), ("0.5", "0.75")]
SCALARS = ["omega_c", "omega_ca", "omega_cb", "omega_b", "omega_d", "omega_d_approx",
           "omega_f", "drs_domega_f", "drs_domega_f_case_a", "drs_domega_f_case_b"]


def mp_value(expr, subs):
    """Evaluate at 50 digits; None where the expression is undefined (division by zero)."""
    val = expr.subs(subs)
    if val.has(sp.zoo, sp.nan, sp.oo, -sp.oo):
        return None
    val = sp.N(val, 50)
    if not val.is_real:
        return None
    return mpmath.mpf(str(val))


def fmt(x):
    return mpmath.nstr(x, DIGITS, min_fixed=-4, max_fixed=6, strip_zeros=False)


def undefined_reason(name, P):
    """The Undefined variant the Rust function must return for this set, or None."""
    if name == "drs_domega_f_case_a" and P["c"] == 0:
        return "NotPositive"
    if name == "drs_domega_f_case_b" and P["d"] == 0:
        return "NotPositive"
    return None


def goldens(d):
    lines = ["# Golden values of the analytics crate, written by derive.py: do not edit.",
             "# Format: name set value. 'param.X' lines give the parameter set;",
             "# 'undefined:KIND' is the Undefined variant the function must return.",
             f"# mpmath {DIGITS} significant digits of the derived expressions."]
    mpmath.mp.dps = 50
    for set_name, P in SETS.items():
        subs = {FIELDS[f]: sp.Rational(v) for f, v in P.items()}
        for f, v in P.items():
            lines.append(f"param.{f} {set_name} {sp.Rational(v)}")

        def emit(name, expr, extra=None, reason=None):
            s = dict(subs)
            if extra:
                s.update(extra)
            val = None if reason else mp_value(expr, s)
            text = f"undefined:{reason}" if reason else fmt(val)
            if val is None and not reason:
                raise AssertionError(f"{name} undefined for {set_name} without a reason")
            lines.append(f"{name} {set_name} {text}")

        for name in SCALARS:
            emit(name, d[name], reason=undefined_reason(name, P))
        for re_, om in POINTS_OMEGA_E:
            emit(f"omega_e@r_e={re_},omega={om}", d["omega_e"], {r: R_(re_), w: R_(om)})
        emit(f"omega_e2@r_e={POINTS_OMEGA_E[0][0]}", d["omega_e2"], {r: R_(POINTS_OMEGA_E[0][0])})
        for om in OMEGAS_FORCES:
            emit(f"stiff_wall_normal_force@omega={om}", d["stiff_wall_normal_force"], {w: R_(om)})
            emit(f"stiff_wall_tangential_force@omega={om}", d["stiff_wall_tangential_force"],
                 {w: R_(om)})
        for om, rr in POINTS_ROLLING:
            emit(f"rolling_normal_force@omega={om},r={rr}", d["rolling_normal_force"],
                 {w: R_(om), r: R_(rr)})
            emit(f"rolling_tangential_force@omega={om},r={rr}", d["rolling_tangential_force"],
                 {w: R_(om), r: R_(rr)})
        for om in OMEGAS_R_P:
            s = dict(subs)
            s[w] = R_(om)
            reason = None
            a_r = sp.N((k + k_b - m_f * w**2 / 4).subs(s), 50)
            if a_r <= 0:
                reason = "NotPositive"
            else:
                rp = mp_value(d["r_p"], s)
                f_bn = mp_value(k_b * (r - R_c), {**s, r: sp.Float(rp, 50)})
                f_bt = abs(mp_value(d["rolling_tangential_force"], {**s, r: sp.Float(rp, 50)}))
                if f_bn <= 0:
                    reason = "NoContact"
                elif f_bt > mp_value(mu_b, s) * f_bn:
                    reason = "Slips"
            emit(f"r_p@omega={om}", d["r_p"], {w: R_(om)}, reason=reason)
    return "\n".join(lines) + "\n"


def main():
    if os.environ.get("PYTHONHASHSEED") != "0":
        # SymPy's simplification paths (and so its run time) depend on set ordering:
        # fix the hash seed so that every run does the same work.
        os.environ["PYTHONHASHSEED"] = "0"
        os.execv(sys.executable, [sys.executable, *sys.argv])
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true",
                    help="do not write goldens.txt; fail if it differs from fresh values")
    opts = ap.parse_args()
    t0 = time.time()
    failures = []
    print("derivation from the equilibrium equations of (7.4)")
    d = derive()
    print("Rust expressions (analytics/src) against the derivation")
    prove(d, failures)
    print("statements of the paper")
    extra_proofs(d, failures)
    print("formulas as printed in the paper against the derivation")
    compare_printed(d, failures)
    text = goldens(d)
    if opts.check:
        on_disk = GOLDENS.read_text() if GOLDENS.exists() else ""
        if on_disk != text:
            failures.append(f"{GOLDENS.name} is stale: run derive.py without --check")
    else:
        GOLDENS.write_text(text)
        print(f"wrote {GOLDENS}")
    print(f"{time.time() - t0:.1f} s")
    if failures:
        print("FAILED:\n  " + "\n  ".join(failures))
        return 1
    print("all proofs hold" + (", goldens up to date" if opts.check else ""))
    return 0


if __name__ == "__main__":
    sys.exit(main())
