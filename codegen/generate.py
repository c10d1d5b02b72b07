#!/usr/bin/env python3
"""Generate modalkin's mode shape function (MSF) headers from the curve-parametric transform.

    python3 codegen/generate.py            write include/modalkin/generated/
    python3 codegen/generate.py --check    regenerate into a temporary folder, compare, exit 1 on a difference

What it does, in order (every step is symbolic, none samples):
  1. proves that the curve-parametric (CP) transform of eq. (3) with the curve parameters of eq. (2)
     equals the closed form of docs/mathematics.md (a, b, w, S(w), G(w)), whose elements are entire in q;
  2. builds, for every order N, the multivariate Taylor polynomial of that closed form in (l1, l2, l3)
     at 0, truncated at total degree <= N (L0, r and xi stay symbolic);
  3. writes the nine distinct elements and their 27 partial derivatives as Horner-form statements in
     w = (xi*phi)^2, and proves that those very statements expand to exactly the polynomials of step 2
     and to their partial derivatives;
  4. picks the full-precision order: the smallest whose truncation error, bounded rigorously, is below
     1e-15 of each element's scale for bending angles up to 360 degrees.
"""
from __future__ import annotations

import argparse
import filecmp
import math
import pathlib
import sys
import tempfile
import time
from fractions import Fraction

import mpmath
import sympy as sp
from sympy import QQ
from sympy.polys.rings import ring

ROOT = pathlib.Path(__file__).resolve().parent.parent
OUTPUT = ROOT / "include" / "modalkin" / "generated"
ORDERS = range(1, 16)                  # the paper's Figures 10-12 range
FULL_PRECISION_TOLERANCE = Fraction(1, 10**15)
FULL_PRECISION_TURNS = 1              # bending angles up to 360 degrees
ELEMENT_NAMES = ["R11", "R12", "R13", "R22", "R23", "R33", "px", "py", "pz"]


def pinned_sympy_version() -> str:
    for line in (ROOT / "codegen" / "requirements.txt").read_text().splitlines():
        if line.strip().lower().startswith("sympy=="):
            return line.split("==", 1)[1].strip()
    raise SystemExit("codegen/requirements.txt does not pin sympy")


# ---------------------------------------------------------------------------------------------
# Symbols. Inputs of the emitted function, then its intermediates.
L0, r, xi = sp.symbols("L0 r xi", positive=True)
l1, l2, l3 = sp.symbols("l1 l2 l3", real=True)
k, a, c, w, s0, s1 = sp.symbols("k a c w arc0 arc1", real=True)   # arc0 + arc1 = s
SQRT3 = sp.sqrt(3)


def g_coefficient(j: int) -> sp.Rational:   # G(w) = (1 - cos sqrt w) / w = sum (-w)^j / (2j+2)!
    return sp.Rational((-1) ** j, math.factorial(2 * j + 2))


def s_coefficient(j: int) -> sp.Rational:   # S(w) = sin(sqrt w) / sqrt w = sum (-w)^j / (2j+1)!
    return sp.Rational((-1) ** j, math.factorial(2 * j + 1))


COEFFICIENT = {"g": g_coefficient, "s": s_coefficient}


# ---------------------------------------------------------------------------------------------
# Step 1: CP (eq. 2-3) == closed form.
def prove_cp_equals_closed_form() -> None:
    sigma = l1 + l2 + l3
    u = sp.sqrt(l1**2 + l2**2 + l3**2 - l1 * l2 - l1 * l3 - l2 * l3)     # eq. (2)
    lam = (3 * L0 + sigma) * r / (2 * u)
    phi = 2 * u / (3 * r)
    X, Y = l2 + l3 - 2 * l1, SQRT3 * (l3 - l2)
    theta = sp.atan2(Y, X)                                              # tan^-1 of eq. (2), by quadrant
    # The chord identity that makes theta and phi fit together: X^2 + Y^2 = 4 u^2.
    assert sp.expand(X**2 + Y**2 - 4 * u**2) == 0
    cos_theta, sin_theta = sp.cos(theta), sp.sin(theta)
    assert sp.simplify(cos_theta - X / sp.sqrt(X**2 + Y**2)) == 0
    assert sp.simplify(sin_theta - Y / sp.sqrt(X**2 + Y**2)) == 0

    # Away from the straight pose (u > 0) write everything with U = u > 0 and t = xi*phi > 0.
    U, t, C, Sn = sp.symbols("U t C Sn", positive=True)     # C = cos t, Sn = sin t
    xs, ys = sp.symbols("X Y", real=True)
    to_u = {u: U}
    ct, st = xs / (2 * U), ys / (2 * U)
    lam_u, phi_u = lam.subs(to_u), phi.subs(to_u)
    cp = {
        "R11": ct**2 * C + st**2, "R12": ct * st * (C - 1), "R13": ct * Sn,
        "R22": st**2 * C + ct**2, "R23": st * Sn, "R33": C,
        "px": lam_u * ct * (1 - C), "py": lam_u * st * (1 - C), "pz": lam_u * Sn,
    }
    # The closed form, with a = k X, b = k Y, sqrt(w) = xi*phi = t.
    kk = xi / (3 * r)
    aa, bb = kk * xs, kk * ys
    ww = aa**2 + bb**2
    S, G = Sn / t, (1 - C) / t**2
    ss = xi * (3 * L0 + sigma) / 3
    closed = {
        "R11": 1 - aa**2 * G, "R12": -aa * bb * G, "R13": aa * S,
        "R22": 1 - bb**2 * G, "R23": bb * S, "R33": 1 - ww * G,
        "px": ss * aa * G, "py": ss * bb * G, "pz": ss * S,
    }
    # sqrt(w) = t is what ties the two: t = xi*phi and w = k^2 (X^2 + Y^2) = (2 k U)^2.
    assert sp.simplify(t.subs(t, xi * phi_u) - 2 * kk * U) == 0
    assert sp.simplify(ss - xi * lam_u * phi_u) == 0
    t_value = 2 * kk * U
    for name in ELEMENT_NAMES:
        difference = sp.together((cp[name] - closed[name]).subs(t, t_value))
        numerator = sp.expand(sp.numer(difference))
        numerator = sp.expand(numerator.subs(ys**2, 4 * U**2 - xs**2))
        assert numerator == 0, f"CP and closed form differ in {name}: {numerator}"
    # The two series, term by term, against SymPy's own expansion of the functions.
    x = sp.Symbol("x", positive=True)
    for kind, f in (("s", sp.sin(x) / x), ("g", (1 - sp.cos(x)) / x**2)):
        expansion = sp.series(f, x, 0, 24).removeO()
        for j in range(12):
            assert expansion.coeff(x, 2 * j) == COEFFICIENT[kind](j), (kind, j)


# ---------------------------------------------------------------------------------------------
# Step 3 (emission): the statements of one order, as SymPy trees in the intermediates.
def horner(coefficients: list, variable: sp.Symbol) -> sp.Expr:
    """c0 + v*(c1 + v*(c2 + ...)), kept nested (evaluate=False) so that what is printed is Horner."""
    if not coefficients:
        return sp.Integer(0)
    expr = coefficients[-1]
    for coefficient in reversed(coefficients[:-1]):
        expr = sp.Add(coefficient, sp.Mul(variable, expr, evaluate=False), evaluate=False)
    return expr


W2, W4 = sp.symbols("w2 w4", real=True)


def series_polynomial(coefficients: list) -> sp.Expr:
    """sum_j c_j w^j in Horner form. Long series are split into 2 or 4 interleaved Horner chains in
    w^2 or w^4 (second- and fourth-order Horner): the same nesting, but chains a quarter as long, so
    the multiply-add latency no longer bounds the high orders."""
    n = len(coefficients)
    if n <= 8:
        return horner(coefficients, w)
    if n <= 16:
        even, odd = coefficients[0::2], coefficients[1::2]
        return sp.Add(horner(even, W2), sp.Mul(w, horner(odd, W2), evaluate=False), evaluate=False)
    chains = [horner(coefficients[r::4], W4) for r in range(4)]
    low = sp.Add(chains[0], sp.Mul(w, chains[1], evaluate=False), evaluate=False)
    high = sp.Add(chains[2], sp.Mul(w, chains[3], evaluate=False), evaluate=False)
    return sp.Add(low, sp.Mul(W2, high, evaluate=False), evaluate=False)


def series_degrees(order: int) -> dict:
    """Highest power j of w kept in each series so that every term has total degree <= order in q.

    a, c are linear in q, w quadratic and s1 linear: a^2 w^j has degree 2 + 2j, a w^j 1 + 2j,
    the L0 part of p_x (s0 a w^j) 1 + 2j, its sigma part (s1 a w^j) 2 + 2j; p_z: 2j and 1 + 2j.
    """
    return {
        "g_rot": ("g", (order - 2) // 2),   # R11 R12 R22 R33, and the sigma part of p_x p_y
        "g_len": ("g", (order - 1) // 2),   # the L0 part of p_x p_y
        "s_rot": ("s", (order - 1) // 2),   # R13 R23, and the sigma part of p_z
        "s_len": ("s", order // 2),         # the L0 part of p_z
    }


def order_statements(order: int):
    """Return (intermediates, elements, partials): lists of (name, expr); partials[m][i]."""
    degrees = series_degrees(order)
    series_symbol, series_expr, derivative_symbol, derivative_expr = {}, {}, {}, {}
    for role, (kind, top) in degrees.items():
        name = f"{kind}{top}"
        series_symbol[role] = sp.Symbol(name) if top >= 0 else sp.Integer(0)
        derivative_symbol[role] = sp.Symbol("d" + name) if top >= 1 else sp.Integer(0)
        if top >= 0:
            series_expr[name] = series_polynomial([COEFFICIENT[kind](j) for j in range(top + 1)])
        if top >= 1:
            derivative_expr["d" + name] = series_polynomial([j * COEFFICIENT[kind](j) for j in range(1, top + 1)])
    g_rot, g_len, s_rot, s_len = (series_symbol[k_] for k_ in ("g_rot", "g_len", "s_rot", "s_len"))

    hx = s0 * g_len + s1 * g_rot       # p_x = a hx, p_y = b hx
    elements = [
        1 - a * a * g_rot,
        -SQRT3 * a * c * g_rot,
        a * s_rot,
        1 - 3 * c * c * g_rot,
        SQRT3 * c * s_rot,
        1 - w * g_rot,
        a * hx,
        SQRT3 * c * hx,
        s0 * s_len + s1 * s_rot,
    ]
    # Chain rule through the intermediates; the series depend on q through w only.
    da = [-2 * k, k, k]
    dc = [sp.Integer(0), -k, k]
    ds1 = xi / 3
    series_pairs = [(series_symbol[role], derivative_symbol[role]) for role in degrees]
    partials = []
    dw_symbols = [sp.Symbol(f"dw{m}") for m in range(3)]
    for m in range(3):
        dw = dw_symbols[m]
        column = []
        for e in elements:
            d = sp.diff(e, a) * da[m] + sp.diff(e, c) * dc[m] + sp.diff(e, s1) * ds1 + sp.diff(e, w) * dw
            seen = set()
            for value, derivative in series_pairs:
                if isinstance(value, sp.Symbol) and value not in seen:
                    seen.add(value)
                    d += sp.diff(e, value) * derivative * dw
            column.append(sp.factor_terms(d))
        partials.append(column)

    intermediates = [
        (k, sp.Mul(xi, sp.Pow(sp.Mul(3, r, evaluate=False), -1, evaluate=False), evaluate=False)),
        (a, k * (l2 + l3 - 2 * l1)),
        (c, k * (l3 - l2)),                      # b = sqrt(3) c
        (w, a * a + 3 * c * c),                  # (xi*phi)^2
        (s0, xi * L0),
        (s1, xi * (l1 + l2 + l3) / 3),           # s0 + s1 = arc length up to xi
        (W2, w * w),
        (W4, W2 * W2),
    ]
    intermediates += [(sp.Symbol(n), e) for n, e in sorted(series_expr.items(), key=lambda kv: kv[0])]
    intermediates += [(sp.Symbol(n), e) for n, e in sorted(derivative_expr.items(), key=lambda kv: kv[0])]
    intermediates += [(dw_symbols[m], 2 * (a * da[m] + 3 * c * dc[m])) for m in range(3)]  # dw/dl_m
    elements = [sp.factor_terms(e) for e in elements]
    return intermediates, elements, partials


# ---------------------------------------------------------------------------------------------
# Printing C++.
def literal(value: sp.Rational) -> str:
    if value.q == 1:
        return f"Scalar({value.p})"
    return f"Scalar({float(Fraction(value.p, value.q))!r})"   # correctly rounded double


def cxx(expr: sp.Expr) -> str:
    if isinstance(expr, sp.Symbol):
        return expr.name
    if expr == SQRT3:
        return f"Scalar({math.sqrt(3)!r})"
    if isinstance(expr, sp.Rational):
        return literal(expr)
    if isinstance(expr, sp.Add):
        # Numbers first (so a Horner sum reads c0 + w*(...)), the rest in SymPy's canonical order.
        terms = sorted(expr.args, key=lambda term: (not term.is_Number, sp.default_sort_key(term)))
        out = cxx(terms[0])
        for term in terms[1:]:
            coefficient, rest = term.as_coeff_Mul()
            if coefficient.is_negative:
                out += " - " + cxx(-coefficient * rest if rest != 1 else -coefficient)
            else:
                out += " + " + cxx(term)
        return out
    if isinstance(expr, sp.Mul):
        coefficient, rest = expr.as_coeff_Mul()
        if coefficient == -1:
            return "-" + _factor(rest)
        numerator, denominator = [], []
        for factor in expr.args:
            if isinstance(factor, sp.Pow) and factor.exp.is_negative:
                denominator.append(factor.base ** (-factor.exp))
            else:
                numerator.append(factor)
        text = " * ".join(_factor(f) for f in numerator) if numerator else "Scalar(1)"
        if denominator:  # only r is divided by: rational coefficients are multiplied, never divided
            den = " * ".join(_factor(d) for d in denominator)
            text += " / " + (f"({den})" if len(denominator) > 1 or isinstance(denominator[0], sp.Mul) else den)
        return text
    if isinstance(expr, sp.Pow) and expr.exp.is_Integer and expr.exp > 0:
        return " * ".join([_factor(expr.base)] * int(expr.exp))
    raise ValueError(f"cannot print {expr!r}")


def _factor(expr: sp.Expr) -> str:
    text = cxx(expr)
    return f"({text})" if isinstance(expr, sp.Add) else text


def used_symbols(exprs) -> set:
    found = set()
    for e in exprs:
        found |= e.free_symbols
    return found


def emit_order(order: int, sympy_version: str) -> tuple[str, list, list, list]:
    intermediates, elements, partials = order_statements(order)
    # Keep only the intermediates the outputs need (no unused variables under -Wall -Wextra).
    needed_by_values = _closure(intermediates, used_symbols(elements))
    needed_by_partials = _closure(intermediates, used_symbols([e for col in partials for e in col]))
    name = f"msf_order_{order:02d}"
    lines = [
        _banner(sympy_version),
        f"// Mode shape functions of total degree <= {order} in (l1, l2, l3): the nine distinct elements",
        "// of the section transform (eq. 6 of the paper) and, when asked, their 27 partial derivatives.",
        "#pragma once",
        "",
        "#include <Eigen/Core>",
        "",
        "namespace modalkin::generated {",
        "",
        "// e = [R11 R12 R13 R22 R23 R33 px py pz]; de(i, m) = d e_i / d l_m (filled when de != nullptr).",
        "template <class Scalar>",
        f"inline void {name}(const Scalar& L0, const Scalar& r, const Scalar& xi,",
        "    const Scalar& l1, const Scalar& l2, const Scalar& l3,",
        "    Eigen::Matrix<Scalar, 9, 1>& e, Eigen::Matrix<Scalar, 9, 3>* de) noexcept {",
    ]
    referenced = used_symbols([e for _, e in intermediates if _ in needed_by_values | needed_by_partials])
    referenced |= used_symbols(elements) | used_symbols([e for col in partials for e in col])
    unused_inputs = {"L0", "r", "xi", "l1", "l2", "l3"} - {s.name for s in referenced}
    for unused in sorted(unused_inputs):
        lines.append(f"  static_cast<void>({unused});")
    for symbol, expr in intermediates:
        if symbol in needed_by_values:
            lines.append(f"  const Scalar {symbol.name} = {cxx(expr)};")
    for i, expr in enumerate(elements):
        lines.append(f"  e[{i}] = {cxx(expr)};  // {ELEMENT_NAMES[i]}")
    lines.append("  if (de == nullptr) return;")
    lines.append("  auto& d = *de;")
    for symbol, expr in intermediates:
        if symbol in needed_by_partials and symbol not in needed_by_values:
            lines.append(f"  const Scalar {symbol.name} = {cxx(expr)};")
    for m in range(3):
        for i, expr in enumerate(partials[m]):
            lines.append(f"  d({i}, {m}) = {cxx(expr)};  // d{ELEMENT_NAMES[i]}/dl{m + 1}")
    lines += ["}", "", "}  // namespace modalkin::generated", ""]
    return "\n".join(lines), intermediates, elements, partials


def _closure(intermediates, wanted: set) -> set:
    needed = set()
    for symbol, expr in reversed(intermediates):
        if symbol in wanted or symbol in needed:
            needed.add(symbol)
            wanted = wanted | expr.free_symbols
    return needed


def _banner(sympy_version: str) -> str:
    return (f"// Generated by codegen/generate.py with SymPy {sympy_version}. DO NOT EDIT: change the\n"
            "// generator and run `python3 codegen/generate.py`; CI fails when this file and it disagree.")


def emit_index(orders: list, full_order: int, sympy_version: str) -> str:
    lines = [
        _banner(sympy_version),
        "// Index of the generated MSF orders: Msf<Order>::evaluate dispatches to msf_order_NN.",
        "#pragma once",
        "",
        "#include <Eigen/Core>",
        "",
    ]
    lines += [f'#include "msf_order_{o:02d}.hpp"' for o in orders]
    lines += [
        "",
        "namespace modalkin::generated {",
        "",
        f"inline constexpr int msf_lowest_order = {orders[0]};",
        f"inline constexpr int msf_highest_paper_order = {max(o for o in orders if o != full_order)};",
        "// Smallest order whose truncation error, bounded rigorously, is below 1e-15 of each element's",
        "// scale for bending angles up to 360 degrees (xi*phi <= 2*pi).",
        f"inline constexpr int msf_full_precision_order = {full_order};",
        "",
        "template <int Order>",
        "struct Msf;  // defined for the generated orders only",
        "",
    ]
    for o in orders:
        lines += [
            "template <>",
            f"struct Msf<{o}> {{",
            "  template <class Scalar>",
            "  static void evaluate(const Scalar& L0, const Scalar& r, const Scalar& xi, const Scalar& l1,",
            "      const Scalar& l2, const Scalar& l3, Eigen::Matrix<Scalar, 9, 1>& e,",
            "      Eigen::Matrix<Scalar, 9, 3>* de) noexcept {",
            f"    msf_order_{o:02d}(L0, r, xi, l1, l2, l3, e, de);",
            "  }",
            "};",
            "",
        ]
    lines += ["}  // namespace modalkin::generated", ""]
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# Steps 2 and 3 (proof): exact polynomial arithmetic over QQ.
RING, *GENS = ring("l1 l2 l3 L0 xi rinv s3", QQ)
RL1, RL2, RL3, RL0, RXI, RRINV, RS3 = GENS
Q_DEGREE_INDEX = (0, 1, 2)


def check_sqrt3_linear(poly):
    """s3 stands for sqrt(3); every statement is written so that it appears at most linearly."""
    assert all(monomial[6] <= 1 for monomial in poly.monoms()), "sqrt(3) squared in a statement"
    return poly


def truncate(poly, degree: int):
    return RING({m: cf for m, cf in poly.terms() if sum(m[i] for i in Q_DEGREE_INDEX) <= degree})


class RingInterpreter:
    """Expands emitted statements (SymPy trees) into exact polynomials, node by node."""

    def __init__(self):
        self.env = {l1: RL1, l2: RL2, l3: RL3, L0: RL0, xi: RXI}
        self.cache = {}

    def bind(self, symbol, expr):
        key = sp.srepr(expr)
        if key not in self.cache:
            self.cache[key] = check_sqrt3_linear(self.value(expr))
        self.env[symbol] = self.cache[key]

    def value(self, expr):
        if expr == SQRT3:
            return RS3
        if isinstance(expr, sp.Symbol):
            return self.env[expr]
        if isinstance(expr, sp.Rational):
            return RING(QQ(int(expr.p), int(expr.q)))
        if isinstance(expr, sp.Add):
            return RING.add(*(self.value(term) for term in expr.args))
        if isinstance(expr, sp.Mul):
            out = RING.one
            for factor in expr.args:
                out *= self.value(factor)
            return out
        if isinstance(expr, sp.Pow) and expr.exp == -1:   # only ever 1 / (q r) with a rational q
            coefficient, rest = expr.base.as_coeff_Mul()
            assert rest == r, f"cannot invert {expr.base}"
            return RRINV * QQ(int(coefficient.q), int(coefficient.p))
        if isinstance(expr, sp.Pow) and expr.exp.is_Integer and expr.exp > 0:
            return self.value(expr.base) ** int(expr.exp)
        raise ValueError(f"cannot expand {expr!r}")


class TaylorReference:
    """Taylor polynomials of the closed form, from the series of S and G, truncated by total degree."""

    def __init__(self):
        kk = RXI * RRINV * QQ(1, 3)
        self.a = kk * (RL2 + RL3 - 2 * RL1)
        self.c = kk * (RL3 - RL2)               # b = sqrt(3) c, so b^2 = 3 c^2
        self.w = self.a**2 + 3 * self.c**2
        self.s = RXI * (3 * RL0 + RL1 + RL2 + RL3) * QQ(1, 3)
        self.powers = [RING.one]

    def series(self, kind: str, degree: int):
        """sum_j coefficient_j w^j with every term of degree <= degree in q (w^j has degree 2j)."""
        while len(self.powers) <= degree // 2:
            self.powers.append(self.powers[-1] * self.w)
        out = RING.zero
        for j in range(degree // 2 + 1):
            cf = COEFFICIENT[kind](j)
            out += self.powers[j] * QQ(int(cf.p), int(cf.q))
        return out

    def elements(self, order: int) -> list:
        big = order + 2
        S, G = self.series("s", big), self.series("g", big)
        a, c, w, s = self.a, self.c, self.w, self.s
        full = [1 - a * a * G, -RS3 * a * c * G, a * S, 1 - 3 * c * c * G, RS3 * c * S, 1 - w * G,
                s * a * G, RS3 * s * c * G, s * S]
        return [truncate(e, order) for e in full]


def prove_order(order, intermediates, elements, partials, interpreter, reference) -> None:
    for symbol, expr in intermediates:
        interpreter.bind(symbol, expr)
    expected = reference.elements(order)
    for i, expr in enumerate(elements):
        got = check_sqrt3_linear(interpreter.value(expr))
        assert got == expected[i], f"order {order}: {ELEMENT_NAMES[i]} is not the Taylor polynomial"
        for m, gen in enumerate((RL1, RL2, RL3)):
            got_d = check_sqrt3_linear(interpreter.value(partials[m][i]))
            assert got_d == expected[i].diff(gen), f"order {order}: d{ELEMENT_NAMES[i]}/dl{m + 1} is wrong"


# ---------------------------------------------------------------------------------------------
# Step 4: the full-precision order.
def tail_bound(kind: str, top: int, t):
    """sum_{j > top} t^(2j) |coefficient_j| (mpmath, 50 digits): bounds |series - truncation| for
    xi*phi <= t. Summed until the term ratio is below 1/2, then closed with that geometric bound."""
    offset = 1 if kind == "s" else 2
    j = top + 1
    term = t ** (2 * j) / mpmath.factorial(2 * j + offset)
    total = mpmath.mpf(0)
    while True:
        total += term
        ratio = t**2 / ((2 * j + offset + 1) * (2 * j + offset + 2))
        term *= ratio
        j += 1
        if ratio < 0.5 and term < total * mpmath.mpf(10) ** -30:
            return total + 2 * term


def full_precision_order() -> int:
    """Smallest N whose truncation error is below the tolerance of each element's scale for t <= 2 pi.

    Scales: rotation elements 1; position elements the arc length s (the L0 and sigma parts of s are
    each at most s). Errors: |a^2 dG|, |w dG| <= t^2 tail_G; |a dS| <= t tail_S; |p_x| parts <= s t tail_G;
    |p_z| parts <= s tail_S. Rigorous: the tails are sums of absolute values, increasing in t.
    """
    mpmath.mp.dps = 50
    t = 2 * mpmath.pi * FULL_PRECISION_TURNS
    tolerance = mpmath.mpf(FULL_PRECISION_TOLERANCE.numerator) / FULL_PRECISION_TOLERANCE.denominator
    for order in range(1, 200):
        d = series_degrees(order)
        bounds = [
            t**2 * tail_bound("g", d["g_rot"][1], t),
            t * tail_bound("s", d["s_rot"][1], t),
            t * tail_bound("g", d["g_rot"][1], t),
            t * tail_bound("g", d["g_len"][1], t),
            tail_bound("s", d["s_len"][1], t),
            tail_bound("s", d["s_rot"][1], t),
        ]
        if all(bound < tolerance for bound in bounds):
            return order
    raise RuntimeError("no full-precision order below 200")


# ---------------------------------------------------------------------------------------------
def generate(folder: pathlib.Path, sympy_version: str, verbose: bool) -> list:
    started = time.perf_counter()
    prove_cp_equals_closed_form()
    full = full_precision_order()
    orders = sorted(set(ORDERS) | {full})
    interpreter, reference = RingInterpreter(), TaylorReference()
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for order in orders:
        text, intermediates, elements, partials = emit_order(order, sympy_version)
        prove_order(order, intermediates, elements, partials, interpreter, reference)
        path = folder / f"msf_order_{order:02d}.hpp"
        path.write_text(text)
        written.append(path.name)
        if verbose:
            print(f"  order {order:2d}: 9 elements + 27 partials proven equal to the Taylor polynomial")
    (folder / "msf.hpp").write_text(emit_index(orders, full, sympy_version))
    written.append("msf.hpp")
    if verbose:
        print(f"generated {len(written)} headers (full-precision order {full}) "
              f"in {time.perf_counter() - started:.1f} s")
    return written


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--check", action="store_true",
                        help="regenerate into a temporary folder and fail on any difference")
    args = parser.parse_args()
    pinned = pinned_sympy_version()
    if sp.__version__ != pinned:
        print(f"generate.py: needs SymPy {pinned} (codegen/requirements.txt), found {sp.__version__}",
              file=sys.stderr)
        return 2
    if not args.check:
        generate(OUTPUT, pinned, verbose=True)
        return 0
    with tempfile.TemporaryDirectory() as tmp:
        written = generate(pathlib.Path(tmp), pinned, verbose=False)
        stale = [name for name in written
                 if not (OUTPUT / name).exists() or not filecmp.cmp(pathlib.Path(tmp) / name, OUTPUT / name,
                                                                    shallow=False)]
        extra = sorted(p.name for p in OUTPUT.glob("*.hpp") if p.name not in written)
    for name in stale:
        print(f"generate.py --check: include/modalkin/generated/{name} differs from the generator's output",
              file=sys.stderr)
    for name in extra:
        print(f"generate.py --check: include/modalkin/generated/{name} is not written by the generator",
              file=sys.stderr)
    if stale or extra:
        print("run `python3 codegen/generate.py` and commit the result", file=sys.stderr)
        return 1
    print(f"generate.py --check: {len(written)} generated headers are in sync")
    return 0


if __name__ == "__main__":
    sys.exit(main())
