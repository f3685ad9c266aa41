"""High-precision check of a special point: where the saddle-node meets the double-Hopf curve.

The continuation marks a zero-Hopf point of the rotating state (labelled ZH in the appendix
figure) near a = 0.8536, tau = 1.9519 for m = alpha = beta = 1; there the quartic of Eq. (11)
has a double root at zero.  This script solves the three conditions -- Eq. (8), f(0) = 0 and
f'(0) = 0 for the quartic f -- with mpmath's Newton method at ``--dps`` digits, and compares
with the closed form that the digits reveal,

    a = (2 + sqrt 2)/4,   Omega = (1 + sqrt 2)/2,   Omega tau = 3 pi/4,

(so cos(Omega tau) = 1 - m Omega^2/a = -1/sqrt 2), and with the point the continuation found.
Writes ``special_point.json``.

Run: python examples/verify_special_point.py [--out DIR] [--dps 60] [--fast]
(``--fast``: 30 digits and a narrow continuation window.)
"""

import argparse
import json
import os

import mpmath

from ddecont.models.swarm.characteristic import rotating_nonhomogeneous
from ddecont.models.swarm.curves import swarm_curve


def conditions(cf, a, tau, Om, m=1):
    """Eq. (8) and the double-zero-root conditions of the quartic."""
    zero = mpmath.mpf(0)
    return [m * Om**2 - a * (1 - mpmath.cos(Om * tau)),
            cf.mp(zero, a=a, tau=tau, Omega=Om),
            cf.mp_dlam(zero, a=a, tau=tau, Omega=Om)]


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out", default="special_point_out")
    ap.add_argument("--dps", type=int, default=60)
    ap.add_argument("--fast", action="store_true", help="30 digits, narrow window (for tests)")
    args = ap.parse_args(argv)
    dps = 30 if args.fast else args.dps
    window = (0.80, 0.92) if args.fast else (0.5, 5.0)
    c = swarm_curve("rotating-double-hopf", *window, tau_max=4.5)  # also ends at the ZH point
    (zh,) = [s for s in c.special_points if s["type"] == "zero-hopf"]
    cf = rotating_nonhomogeneous()
    with mpmath.workdps(dps):
        x = mpmath.findroot(lambda a, t, o: conditions(cf, a, t, o),
                            (mpmath.mpf(zh["a"]), mpmath.mpf(zh["tau"]), mpmath.mpf(zh["Omega"])))
        a, tau, Om = x
        s2 = mpmath.sqrt(2)
        exact = {"a": (2 + s2) / 4, "Omega": (1 + s2) / 2, "tau": 3 * mpmath.pi / (2 * (1 + s2))}
        residual = max(abs(r) for r in conditions(cf, a, tau, Om))
        err = {k: abs(v - exact[k]) for k, v in zip(("a", "tau", "Omega"), (a, tau, Om))}
        rec = {"dps": dps, "a": mpmath.nstr(a, dps), "tau": mpmath.nstr(tau, dps),
               "Omega": mpmath.nstr(Om, dps), "residual": mpmath.nstr(residual, 5),
               "error_vs_closed_form": {k: mpmath.nstr(v, 5) for k, v in err.items()},
               "continuation": {k: zh[k] for k in ("a", "tau", "Omega")},
               "continuation_error": {k: float(abs(zh[k] - v))
                                      for k, v in zip(("a", "tau", "Omega"), (a, tau, Om))}}
    os.makedirs(args.out, exist_ok=True)
    with open(os.path.join(args.out, "special_point.json"), "w") as fh:
        json.dump(rec, fh, indent=1)
    print(json.dumps(rec, indent=1))


if __name__ == "__main__":
    main()
