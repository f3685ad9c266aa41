"""Independent reference for the two-delay test model ``x' = -a x(t - t1) - b x(t - t2)``
(characteristic function ``lam + a e^{-lam t1} + b e^{-lam t2}``).

Its Hopf curve is ``(a(w), b(w))`` from ``i w + a e^{-i w t1} + b e^{-i w t2} = 0`` (Cramer's
rule on the real and imaginary parts); a double-Hopf point is a self-crossing ``a(u) = a(v)``,
``b(u) = b(v)`` with ``u != v``, found here by mpmath ``findroot`` at the current precision.
"""

import mpmath


def hopf_curve_point(w, t1, t2):
    """``(a, b)`` of the Hopf curve at frequency ``w``."""
    c1, c2, s1, s2 = (mpmath.cos(w * t1), mpmath.cos(w * t2), mpmath.sin(w * t1),
                      mpmath.sin(w * t2))
    det = c1 * s2 - c2 * s1
    return -c2 * w / det, c1 * w / det


def double_hopf_point(t1, t2, guess):
    """``(omega_low, omega_high, a, b)`` of the self-crossing near the frequencies ``guess``."""
    def F(u, v):
        (au, bu), (av, bv) = hopf_curve_point(u, t1, t2), hopf_curve_point(v, t1, t2)
        return [au - av, bu - bv]
    u, v = mpmath.findroot(F, tuple(mpmath.mpf(g) for g in guess))
    return (u, v) + hopf_curve_point(u, t1, t2)
