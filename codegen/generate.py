#!/usr/bin/env python3
"""Generate modalkin's mode shape function (MSF) headers from the curve-parametric transform.

    python3 codegen/generate.py            write include/modalkin/generated/
    python3 codegen/generate.py --check    regenerate into a temporary folder, compare, exit 1 on a difference

What it does, in order (every step is symbolic, none samples):
  1. proves that the curve-parametric (CP) transform of eq. (3) with the curve parameters of eq. (2)
     equals the closed form of docs/mathematics.md (a, b, w, S(w), G(w)), whose elements are entire in q;
     and that the same closed form, written in the bending vector b = kappa*ell*(cos phi, sin phi) and
     the arc length s = ell, is the Webster-Jones constant-curvature transform in (kappa, phi, ell);
  2. builds, for every order N, the Taylor polynomial of that closed form in configuration
     coordinates: the bending vector b = (bx, by) in radians and the arc length split into a rest part
     s0 and an actuated part s1 (s = s0 + s1), truncated at weighted degree <= N with b and s1 of
     degree 1 and s0 of degree 0 (xi stays symbolic). A configuration-space section passes its whole
     length as s0 (truncated in b alone, the length exact); the paper's extensors pass s0 = L0 and
     s1 = (l1 + l2 + l3)/3, and b, s1 linear in (l1, l2, l3): that is the paper's truncation at total
     degree <= N in the actuator lengths;
  3. writes the nine distinct elements, and their partial derivatives along any columns
     dc = d(bx, by, s0, s1)/dq, as Horner-form statements in w = (xi*|b|)^2, and proves that those very
     statements expand to exactly the polynomials of step 2 and to their directional derivatives, and
     that with the paper's map substituted they expand to exactly the Taylor polynomials of total
     degree <= N in (l1, l2, l3) and to their 27 partial derivatives;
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
# Symbols. Inputs of the paper's map and of the emitted core, then the core's intermediates.
L0, r, xi = sp.symbols("L0 r xi", positive=True)
l1, l2, l3 = sp.symbols("l1 l2 l3", real=True)
bx, by, s0, s1 = sp.symbols("bx by s_rest s_ext", real=True)      # configuration: b (rad), s = s0 + s1 (m)
a, b, w, arc0, arc1 = sp.symbols("a b w arc0 arc1", real=True)     # xi*b, (xi*|b|)^2, xi*s0, xi*s1
da, db, dw, darc0, darc1 = sp.symbols("da db dw darc0 darc1", real=True)  # their change along one column
CONFIGURATION = (bx, by, s0, s1)
SQRT3 = sp.sqrt(3)


def g_coefficient(j: int) -> sp.Rational:   # G(w) = (1 - cos sqrt w) / w = sum (-w)^j / (2j+2)!
    return sp.Rational((-1) ** j, math.factorial(2 * j + 2))


def s_coefficient(j: int) -> sp.Rational:   # S(w) = sin(sqrt w) / sqrt w = sum (-w)^j / (2j+1)!
    return sp.Rational((-1) ** j, math.factorial(2 * j + 1))


COEFFICIENT = {"g": g_coefficient, "s": s_coefficient}


def closed_form(A, B, W, arc, S, G) -> dict:
    """The section transform's nine elements from a = xi*bx, b = xi*by, w = a^2 + b^2, the arc length
    up to xi and the two entire functions S(w), G(w) (docs/mathematics.md)."""
    return {
        "R11": 1 - A**2 * G, "R12": -A * B * G, "R13": A * S,
        "R22": 1 - B**2 * G, "R23": B * S, "R33": 1 - W * G,
        "px": arc * A * G, "py": arc * B * G, "pz": arc * S,
    }


# ---------------------------------------------------------------------------------------------
# Step 1: CP (eq. 2-3) == closed form == Webster-Jones in (kappa, phi, ell).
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
    # The closed form, with a = xi*bx = k X, b = xi*by = k Y (the paper's map), sqrt(w) = xi*phi = t.
    kk = xi / (3 * r)
    aa, bb = kk * xs, kk * ys
    ww = aa**2 + bb**2
    ss = xi * (3 * L0 + sigma) / 3
    closed = closed_form(aa, bb, ww, ss, Sn / t, (1 - C) / t**2)
    # sqrt(w) = t is what ties the two: t = xi*phi and w = k^2 (X^2 + Y^2) = (2 k U)^2.
    assert sp.simplify(t.subs(t, xi * phi_u) - 2 * kk * U) == 0
    assert sp.simplify(ss - xi * lam_u * phi_u) == 0
    t_value = 2 * kk * U
    for name in ELEMENT_NAMES:
        difference = sp.together((cp[name] - closed[name]).subs(t, t_value))
        numerator = sp.expand(sp.numer(difference))
        numerator = sp.expand(numerator.subs(ys**2, 4 * U**2 - xs**2))
        assert numerator == 0, f"CP and closed form differ in {name}: {numerator}"

    # Webster-Jones (2010): T = Rz(phi) [Ry(kappa ell), p(kappa, ell)] Rz(-phi), kappa > 0, with the
    # bending vector b = kappa*ell*(cos phi, sin phi) and s = ell: the same closed form, elementwise.
    kappa, ell = sp.symbols("kappa ell", positive=True)
    varphi = sp.Symbol("varphi", real=True)
    Rz = sp.Matrix([[sp.cos(varphi), -sp.sin(varphi), 0], [sp.sin(varphi), sp.cos(varphi), 0], [0, 0, 1]])
    angle = xi * kappa * ell
    Ry = sp.Matrix([[sp.cos(angle), 0, sp.sin(angle)], [0, 1, 0], [-sp.sin(angle), 0, sp.cos(angle)]])
    R_wj = Rz * Ry * Rz.T
    p_wj = Rz * sp.Matrix([(1 - sp.cos(angle)) / kappa, 0, sp.sin(angle) / kappa])
    wj = {"R11": R_wj[0, 0], "R12": R_wj[0, 1], "R13": R_wj[0, 2], "R22": R_wj[1, 1], "R23": R_wj[1, 2],
          "R33": R_wj[2, 2], "px": p_wj[0], "py": p_wj[1], "pz": p_wj[2]}
    assert sp.simplify(R_wj[1, 0] - R_wj[0, 1]) == 0 and sp.simplify(R_wj[2, 0] + R_wj[0, 2]) == 0
    assert sp.simplify(R_wj[2, 1] + R_wj[1, 2]) == 0              # the symmetries of section 3.1
    aa, bb = angle * sp.cos(varphi), angle * sp.sin(varphi)       # xi * b
    closed = closed_form(aa, bb, angle**2, xi * ell, sp.sin(angle) / angle, (1 - sp.cos(angle)) / angle**2)
    for name in ELEMENT_NAMES:
        assert sp.simplify(sp.expand_trig(wj[name] - closed[name])) == 0, f"Webster-Jones differs in {name}"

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
    """Highest power j of w kept in each series so that every term has weighted degree <= order
    (b and s1 degree 1, s0 degree 0; for the paper's map that is total degree in q).

    a, b are of degree 1, w of 2 and arc1 of 1: a^2 w^j has degree 2 + 2j, a w^j 1 + 2j,
    the rest part of p_x (arc0 a w^j) 1 + 2j, its actuated part (arc1 a w^j) 2 + 2j; p_z: 2j and 1 + 2j.
    """
    return {
        "g_rot": ("g", (order - 2) // 2),   # R11 R12 R22 R33, and the actuated part of p_x p_y
        "g_len": ("g", (order - 1) // 2),   # the rest part of p_x p_y
        "s_rot": ("s", (order - 1) // 2),   # R13 R23, and the actuated part of p_z
        "s_len": ("s", order // 2),         # the rest part of p_z
    }


def order_statements(order: int):
    """Return (intermediates, elements, column_intermediates, partials): lists of (name, expr);
    partials[i] is d e_i along one column, in da, db, darc0, darc1 and dw."""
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

    hx = arc0 * g_len + arc1 * g_rot       # p_x = a hx, p_y = b hx
    elements = [
        1 - a * a * g_rot,
        -a * b * g_rot,
        a * s_rot,
        1 - b * b * g_rot,
        b * s_rot,
        1 - w * g_rot,
        a * hx,
        b * hx,
        arc0 * s_len + arc1 * s_rot,
    ]
    # Chain rule through the intermediates along one column; the series depend on q through w only.
    series_pairs = [(series_symbol[role], derivative_symbol[role]) for role in degrees]
    partials = []
    for e in elements:
        d = (sp.diff(e, a) * da + sp.diff(e, b) * db + sp.diff(e, arc0) * darc0 + sp.diff(e, arc1) * darc1
             + sp.diff(e, w) * dw)
        seen = set()
        for value, derivative in series_pairs:
            if isinstance(value, sp.Symbol) and value not in seen:
                seen.add(value)
                d += sp.diff(e, value) * derivative * dw
        partials.append(sp.factor_terms(d))

    intermediates = [
        (a, xi * bx),
        (b, xi * by),
        (w, a * a + b * b),                      # (xi*|b|)^2
        (arc0, xi * s0),
        (arc1, xi * s1),                         # arc0 + arc1 = arc length up to xi
        (W2, w * w),
        (W4, W2 * W2),
    ]
    intermediates += [(sp.Symbol(n), e) for n, e in sorted(series_expr.items(), key=lambda kv: kv[0])]
    intermediates += [(sp.Symbol(n), e) for n, e in sorted(derivative_expr.items(), key=lambda kv: kv[0])]
    dc = [sp.Symbol(f"dc({row}, m)") for row in range(4)]
    column_intermediates = [
        (da, xi * dc[0]),
        (db, xi * dc[1]),
        (darc0, xi * dc[2]),
        (darc1, xi * dc[3]),
        (dw, 2 * (a * da + b * db)),
    ]
    elements = [sp.factor_terms(e) for e in elements]
    return intermediates, elements, column_intermediates, partials


# ---------------------------------------------------------------------------------------------
# Printing C++.
def literal(value: sp.Rational) -> str:
    if value.q == 1:
        return f"Scalar({value.p})"
    return f"Scalar({float(Fraction(value.p, value.q))!r})"   # correctly rounded double


def cxx(expr: sp.Expr) -> str:
    if isinstance(expr, sp.Symbol):
        return expr.name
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
        for factor in expr.args:
            if isinstance(factor, sp.Pow) and factor.exp.is_negative:
                raise ValueError(f"the core never divides: {expr!r}")
        return " * ".join(_factor(f) for f in expr.args)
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


def emit_order(order: int, sympy_version: str) -> str:
    intermediates, elements, column_intermediates, partials = order_statements(order)
    # Keep only the intermediates the outputs need (no unused variables under -Wall -Wextra).
    needed_by_values = _closure(intermediates, used_symbols(elements))
    needed_by_columns = _closure(column_intermediates, used_symbols(partials))
    needed_by_partials = _closure(intermediates, used_symbols(partials) |
                                  used_symbols([e for s, e in column_intermediates if s in needed_by_columns]))
    inputs = "const Scalar& xi, const Scalar& bx, const Scalar& by, const Scalar& s_rest, const Scalar& s_ext"

    def unused(referenced: set) -> list:
        missing = {"xi", "bx", "by", "s_rest", "s_ext"} - {s.name for s in referenced}
        return [f"  static_cast<void>({m});" for m in sorted(missing)]

    values = [f"  const Scalar {s.name} = {cxx(e)};" for s, e in intermediates if s in needed_by_values]
    values += [f"  e[{i}] = {cxx(expr)};  // {ELEMENT_NAMES[i]}" for i, expr in enumerate(elements)]
    all_inputs = used_symbols([e for s, e in intermediates if s in needed_by_values | needed_by_partials])
    lines = [
        _banner(sympy_version),
        "//",
        f"// Msf<{order}>::evaluate: the mode shape functions of order {order}, in configuration coordinates.",
        "//",
        "// The nine distinct elements of the section transform (eq. 6 of the paper) at xi, for a section bent",
        f"// by b = (bx, by) with arc length s_rest + s_ext, as polynomials of weighted degree <= {order} (b and",
        "// s_ext of degree 1, s_rest of 0), and their derivatives along the columns of dc.",
        "//",
        "// Args:",
        "//   xi      point along the section, in [0, 1]",
        "//   bx, by  the bending vector b, rad (the bend of the whole section)",
        "//   s_rest  the arc length's unactuated part, m",
        "//   s_ext   its actuated part, m",
        "//   dc      (optional) 4 x M: d(bx, by, s_rest, s_ext)/dq along M directions",
        "// Outputs:",
        "//   e       [R11 R12 R13 R22 R23 R33 px py pz] at xi",
        "//   de      (with dc) 9 x M: de(i, m) = sum over c of (d e_i / d c) dc(c, m)",
        "// Scalar: anything with + - * (a double, an autodiff scalar, a lane of one value per configuration);",
        "// e, dc and de: anything indexed like Eigen's matrices. Without dc the compiler drops the partials.",
        "// Proven by the generator: equal to the Taylor polynomial of the exact transform in b, and through",
        "// the paper's map to the paper's truncation by total degree in (l1, l2, l3).",
        "#pragma once",
        "",
        '#include "modalkin/core/detail/no_columns.hpp"',
        "",
        "namespace modalkin::generated {",
        "",
        "template <int Order>",
        "struct Msf;  // one specialisation per generated order (generated/msf.hpp lists them)",
        "",
        "template <>",
        f"struct Msf<{order}> {{",
        "  template <class Scalar, class Elements, class Columns, class Partials>",
        f"  static void evaluate({inputs},",
        "                       Elements& e, const Columns& dc, Partials& de) noexcept {",
    ]
    body = unused(all_inputs) + values
    body += [f"  const Scalar {s.name} = {cxx(e)};" for s, e in intermediates
             if s in needed_by_partials and s not in needed_by_values]
    body.append("  for (int m = 0; m < dc.cols(); ++m) {")
    body += [f"    const Scalar {s.name} = {cxx(e)};" for s, e in column_intermediates if s in needed_by_columns]
    body += [f"    de({i}, m) = {cxx(expr)};  // d{ELEMENT_NAMES[i]}" for i, expr in enumerate(partials)]
    body += ["  }"]
    lines += ["  " + line for line in body]
    lines += ["  }", ""]
    lines += [
        "  template <class Scalar, class Elements>",
        f"  static void evaluate({inputs},",
        "                       Elements& e) noexcept {",
        "    const detail::NoColumns<Scalar> no_columns;",
        "    detail::NoPartials none;",
        "    evaluate(xi, bx, by, s_rest, s_ext, e, no_columns, none);",
        "  }",
        "};",
    ]
    lines += ["", "}  // namespace modalkin::generated", ""]
    return "\n".join(lines)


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
        "//",
        "// The generated MSF orders: Msf<Order>::evaluate for each, one header per order.",
        "#pragma once",
        "",
    ]
    lines += [f'#include "msf_order_{o:02d}.hpp"' for o in orders]
    listed = ", ".join(str(o) for o in orders)
    lines += [
        "",
        "namespace modalkin::generated {",
        "",
        f"inline constexpr int msf_orders[] = {{{listed}}};",
        f"inline constexpr int msf_lowest_order = {orders[0]};",
        f"inline constexpr int msf_highest_paper_order = {max(o for o in orders if o != full_order)};",
        "// Smallest order whose truncation error, bounded rigorously, is below 1e-15 of each element's",
        "// scale for bending angles up to 360 degrees (xi*|b| <= 2*pi).",
        f"inline constexpr int msf_full_precision_order = {full_order};",
        "",
        "}  // namespace modalkin::generated",
        "",
    ]
    return "\n".join(lines)


# ---------------------------------------------------------------------------------------------
# Steps 2 and 3 (proof): exact polynomial arithmetic over QQ, in two rings: the configuration
# coordinates with one column of their derivatives (D*), and the paper's actuator lengths with L0,
# 1/r and s3 = sqrt(3) (reduced by s3^2 = 3 after every product).
B_RING, *B_GENS = ring("bx by s0 s1 xi Dbx Dby Ds0 Ds1", QQ)
RBX, RBY, RS0, RS1, RXI, RDBX, RDBY, RDS0, RDS1 = B_GENS
L_RING, *L_GENS = ring("l1 l2 l3 L0 xi rinv s3", QQ)
RL1, RL2, RL3, RL0, RLXI, RRINV, RS3 = L_GENS
S3_INDEX = 6


def truncate(poly, degree: int, weights: dict):
    return poly.ring({m: cf for m, cf in poly.terms() if sum(m[i] * wt for i, wt in weights.items()) <= degree})


def reduce_sqrt3(poly):
    """s3^n -> 3^(n // 2) s3^(n % 2), in the actuator ring."""
    if all(monomial[S3_INDEX] <= 1 for monomial in poly.monoms()):
        return poly
    out = {}
    for monomial, cf in poly.terms():
        n = monomial[S3_INDEX]
        reduced = monomial[:S3_INDEX] + (n % 2,) + monomial[S3_INDEX + 1:]
        out[reduced] = out.get(reduced, QQ(0)) + cf * QQ(3) ** (n // 2)
    return L_RING({m: cf for m, cf in out.items() if cf != 0})


class RingInterpreter:
    """Expands emitted statements (SymPy trees) into exact polynomials of one ring, node by node, from
    what the inputs are bound to."""

    def __init__(self, ring_, inputs: dict, reduce=lambda p: p):
        self.ring, self.env, self.reduce = ring_, dict(inputs), reduce
        self.cache = {}

    def bind(self, symbol, expr, cached=True):
        key = sp.srepr(expr)
        if not cached or key not in self.cache:
            self.cache[key] = self.value(expr)
        self.env[symbol] = self.cache[key]

    def value(self, expr):
        if isinstance(expr, sp.Symbol):
            return self.env[expr]
        if isinstance(expr, sp.Rational):
            return self.ring(QQ(int(expr.p), int(expr.q)))
        if isinstance(expr, sp.Add):
            return self.ring.add(*(self.value(term) for term in expr.args))
        if isinstance(expr, sp.Mul):
            out = self.ring.one
            for factor in expr.args:
                out = self.reduce(out * self.value(factor))
            return out
        if isinstance(expr, sp.Pow) and expr.exp.is_Integer and expr.exp > 0:
            out = self.ring.one
            for _ in range(int(expr.exp)):
                out = self.reduce(out * self.value(expr.base))
            return out
        raise ValueError(f"cannot expand {expr!r}")


def column_symbols():
    return [sp.Symbol(f"dc({row}, m)") for row in range(4)]


# The paper's extensors (kinds/extensors.hpp): b = ((l2 + l3 - 2 l1), sqrt(3) (l3 - l2)) / (3 r),
# s0 = L0, s1 = (l1 + l2 + l3) / 3; column m of dc = d(bx, by, s0, s1)/dl_m.
PAPER_MAP = {bx: RRINV * QQ(1, 3) * (RL2 + RL3 - 2 * RL1), by: RS3 * RRINV * QQ(1, 3) * (RL3 - RL2),
             s0: RL0, s1: QQ(1, 3) * (RL1 + RL2 + RL3), xi: RLXI}
PAPER_COLUMNS = [
    [-2 * RRINV * QQ(1, 3), L_RING.zero, L_RING.zero, L_RING(QQ(1, 3))],
    [RRINV * QQ(1, 3), -RS3 * RRINV * QQ(1, 3), L_RING.zero, L_RING(QQ(1, 3))],
    [RRINV * QQ(1, 3), RS3 * RRINV * QQ(1, 3), L_RING.zero, L_RING(QQ(1, 3))],
]


class TaylorReference:
    """Taylor polynomials of the closed form from the series of S and G, truncated: in configuration
    coordinates by weighted degree, and in the paper's actuator lengths by total degree."""

    def __init__(self):
        self.powers = {}

    def _series(self, key, w_poly, kind: str, top: int, reduce):
        powers = self.powers.setdefault(key, [w_poly.ring.one])
        while len(powers) <= top:
            powers.append(reduce(powers[-1] * w_poly))
        out = w_poly.ring.zero
        for j in range(top + 1):
            cf = COEFFICIENT[kind](j)
            out += powers[j] * QQ(int(cf.p), int(cf.q))
        return out

    def _elements(self, key, A, B, arc, order: int, weights: dict, reduce=lambda p: p) -> list:
        W = reduce(A**2 + B**2)
        top = order // 2 + 1       # every term beyond has weighted degree > order
        S, G = self._series(key, W, "s", top, reduce), self._series(key, W, "g", top, reduce)
        full = closed_form(A, B, W, arc, S, G)
        return [truncate(reduce(full[name]), order, weights) for name in ELEMENT_NAMES]

    def configuration(self, order: int) -> list:
        weights = {0: 1, 1: 1, 3: 1}       # bx, by, s1; s0 and xi weigh nothing
        return self._elements("b", RXI * RBX, RXI * RBY, RXI * (RS0 + RS1), order, weights)

    def actuators(self, order: int) -> list:
        k = RLXI * RRINV * QQ(1, 3)
        A, B = k * (RL2 + RL3 - 2 * RL1), RS3 * k * (RL3 - RL2)
        arc = RLXI * (3 * RL0 + RL1 + RL2 + RL3) * QQ(1, 3)
        return self._elements("l", A, B, arc, order, {0: 1, 1: 1, 2: 1}, reduce_sqrt3)


def prove_order(order, intermediates, elements, column_intermediates, partials, reference) -> None:
    # In configuration coordinates: the elements, and their derivative along a symbolic column D.
    dc = column_symbols()
    inputs = {bx: RBX, by: RBY, s0: RS0, s1: RS1, xi: RXI, dc[0]: RDBX, dc[1]: RDBY, dc[2]: RDS0, dc[3]: RDS1}
    core = RingInterpreter(B_RING, inputs)
    for symbol, expr in intermediates + column_intermediates:
        core.bind(symbol, expr)
    expected = reference.configuration(order)
    for i, expr in enumerate(elements):
        assert core.value(expr) == expected[i], f"order {order}: {ELEMENT_NAMES[i]} is not the Taylor polynomial in b"
        along = sum((expected[i].diff(c) * d for c, d in zip((RBX, RBY, RS0, RS1), (RDBX, RDBY, RDS0, RDS1))),
                    B_RING.zero)
        assert core.value(partials[i]) == along, f"order {order}: d{ELEMENT_NAMES[i]} along a column is wrong"
    # The same statements with the paper's map as their inputs: the paper's Taylor polynomials in
    # (l1, l2, l3) at total degree <= order, and their partial derivatives column by column.
    paper = RingInterpreter(L_RING, PAPER_MAP, reduce_sqrt3)
    for symbol, expr in intermediates:
        paper.bind(symbol, expr)
    expected = reference.actuators(order)
    for i, expr in enumerate(elements):
        got = paper.value(expr)
        assert got == expected[i], f"order {order}: {ELEMENT_NAMES[i]} in (l1, l2, l3) is not the paper's"
    for m, gen in enumerate((RL1, RL2, RL3)):
        for row in range(4):
            paper.env[dc[row]] = PAPER_COLUMNS[m][row]
        for symbol, expr in column_intermediates:
            paper.bind(symbol, expr, cached=False)
        for i, expr in enumerate(partials):
            got = paper.value(expr)
            assert got == expected[i].diff(gen), f"order {order}: d{ELEMENT_NAMES[i]}/dl{m + 1} is wrong"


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
    reference = TaylorReference()
    folder.mkdir(parents=True, exist_ok=True)
    written = []
    for order in orders:
        prove_order(order, *order_statements(order), reference)
        text = emit_order(order, sympy_version)
        path = folder / f"msf_order_{order:02d}.hpp"
        path.write_text(text)
        written.append(path.name)
        if verbose:
            print(f"  order {order:2d}: 9 elements and their derivatives proven equal to the Taylor polynomials "
                  "in b and, through the paper's map, in (l1, l2, l3)")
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
