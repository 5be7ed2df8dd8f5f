#!/usr/bin/env python3
"""Derives the constants of src/kinematics/sincos.h and prints them.

- pi/2 to 60 digits (Machin's formula), split for the Cody-Waite reduction:
  double: a 33-bit leading part and the rest rounded to double;
  float: a 9-bit and an 11-bit leading part and the rest rounded to float.
- Minimax polynomials on [-pi/4, pi/4] for the absolute error, by a Remez
  exchange in 60-digit decimal arithmetic:
  sin(r) = r + r^3 (s3 + s5 r^2 + ...), cos(r) = 1 - r^2/2 + r^4 (c4 + ...),
  odd degree 13 / even degree 14 in double, 7 / 8 in float.

Standard library only; takes a few seconds. Not part of the build: run it
by hand when changing a kernel, and paste the printed hex literals.
"""
from decimal import Decimal as D, getcontext
import math
import struct

getcontext().prec = 60


def arctan_inverse(n):
    """arctan(1/n) by its Taylor series."""
    x, total, power, k, sign = D(n), D(0), 1 / D(n), 1, 1
    while power > D(10) ** -58:
        total += sign * power / k
        power /= x * x
        k += 2
        sign = -sign
    return total


PI = 16 * arctan_inverse(5) - 4 * arctan_inverse(239)
HALF_PI = PI / 2


def series(x, first_term, first_n):
    """Sum of the sin (first_n = 1) or cos (first_n = 0) Taylor series."""
    total, term, n = D(0), first_term, first_n
    while abs(term) > D(10) ** -58:
        total += term
        term = -term * x * x / ((n + 1) * (n + 2))
        n += 2
    return total


def sin(x):
    return series(x, x, 1)


def cos(x):
    return series(x, D(1), 0)


def truncate_bits(x, bits):
    """x truncated to `bits` significant bits."""
    exponent = math.floor(math.log2(float(x)))
    scale = D(2) ** (bits - 1 - exponent)
    return D(int(x * scale)) / scale


def to_float32(x):
    return struct.unpack("<f", struct.pack("<f", float(x)))[0]


def solve(matrix, rhs):
    """Gaussian elimination with partial pivoting, in Decimal."""
    n = len(rhs)
    m = [row[:] + [rhs[i]] for i, row in enumerate(matrix)]
    for c in range(n):
        p = max(range(c, n), key=lambda r: abs(m[r][c]))
        m[c], m[p] = m[p], m[c]
        for r in range(n):
            if r != c:
                f = m[r][c] / m[c][c]
                for k in range(c, n + 1):
                    m[r][k] -= f * m[c][k]
    return [m[i][n] / m[i][i] for i in range(n)]


def remez(target, powers, upper=PI / 4, grid=4000, iterations=30):
    """Coefficients c_j minimising max |target(x) - sum c_j x^powers_j| on [0, upper]."""
    count = len(powers)
    nodes = [upper * (1 - D(math.cos(math.pi * i / count))) / 2 for i in range(count + 1)]
    xs = [upper * i / grid for i in range(grid + 1)]
    for _ in range(iterations):
        rows = [[x ** p for p in powers] + [D(-1) ** i] for i, x in enumerate(nodes)]
        solution = solve(rows, [target(x) for x in nodes])
        coefficients = solution[:-1]

        def error(x):
            return target(x) - sum(c * x ** p for c, p in zip(coefficients, powers))

        errors = [error(x) for x in xs]
        extrema = []
        for i, e in enumerate(errors):
            left = errors[i - 1] if i > 0 else None
            right = errors[i + 1] if i < grid else None
            if (left is None or abs(e) >= abs(left)) and (right is None or abs(e) >= abs(right)):
                if extrema and (extrema[-1][1] > 0) == (e > 0):
                    if abs(e) > abs(extrema[-1][1]):
                        extrema[-1] = (xs[i], e)
                else:
                    extrema.append((xs[i], e))
        while len(extrema) > count + 1:
            extrema.pop(0 if abs(extrema[0][1]) < abs(extrema[-1][1]) else -1)
        if len(extrema) != count + 1:
            break
        nodes = [x for x, _ in extrema]
    return coefficients, max(abs(e) for e in errors)


def main():
    double_half_pi = float(HALF_PI)
    bits = struct.unpack("<Q", struct.pack("<d", double_half_pi))[0]
    hi = struct.unpack("<d", struct.pack("<Q", bits & ~((1 << 20) - 1)))[0]
    print("double: 2/pi =", float(2 / PI).hex())
    print("double: pi/2 hi (33 bits) =", hi.hex(), " lo =", float(HALF_PI - D(hi)).hex())
    f_hi = truncate_bits(HALF_PI, 12)
    f_mid = truncate_bits(HALF_PI - f_hi, 12)
    f_lo = to_float32(HALF_PI - f_hi - f_mid)
    print("float: 2/pi =", float(to_float32(2 / PI)).hex())
    print("float: pi/2 hi =", float(f_hi).hex(), " mid =", float(f_mid).hex(), " lo =",
          float(f_lo).hex())

    for label, sin_degree, cos_degree in (("double", 13, 14), ("float", 7, 8)):
        sin_powers = list(range(3, sin_degree + 1, 2))
        s, s_err = remez(lambda x: sin(x) - x, sin_powers)
        print(f"{label} sin degree {sin_degree}: max error {float(s_err):.3g}")
        print("   ", ", ".join(f"s{p} = {float(c).hex()}" for p, c in zip(sin_powers, s)))
        cos_powers = list(range(4, cos_degree + 1, 2))
        c, c_err = remez(lambda x: cos(x) - 1 + x * x / 2, cos_powers)
        print(f"{label} cos degree {cos_degree}: max error {float(c_err):.3g}")
        print("   ", ", ".join(f"c{p} = {float(v).hex()}" for p, v in zip(cos_powers, c)))


if __name__ == "__main__":
    main()
