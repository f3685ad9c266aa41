"""Split a one-delay characteristic function into ``P + Q exp(-(lam + i sigma) tau)``.

Used by :func:`characteristic_hopf_points` (the model-free Hopf points on the
delay axis, also importable from :mod:`ddecont.roots.crossing`).  The symbolic
expression of a :class:`~ddecont.characteristic.CharacteristicFunction` is
decomposed by :func:`~ddecont.characteristic.exp_decomposition` into
``sum_d c_d(lam) exp(-lam d)``; it has the form of Eq. (1) of
:mod:`ddecont.roots.crossing` when

* there is exactly one non-zero delay ``d`` and it is one parameter ``tau``;
* the undelayed part ``P = c_0`` is a polynomial in ``lam`` free of ``tau``;
* the delayed part is ``c_d = Q(lam) exp(g tau)`` with ``Q`` a polynomial in
  ``lam`` free of ``tau`` and ``g`` free of ``lam`` and ``tau`` (found as
  ``g = (dc_d/dtau) / c_d``), and ``g`` is purely imaginary at the parameter
  values: ``sigma = i g`` real (otherwise ``|Q exp(g tau)|`` depends on ``tau``
  and Eq. (2) does not apply).

Anything else is refused with a ``ValueError`` naming the reason.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = ["OneDelaySplit", "split_symbolic", "split_one_delay", "split_delay_name",
           "characteristic_hopf_points"]


def _refuse(cf, why):
    raise ValueError(f"{cf.name or 'the characteristic function'} is not of the form "
                     f"P(lam) + Q(lam) exp(-(lam + i sigma) tau): {why}")


def _delay_symbol(cf, delay):
    import sympy as sp

    delays = [d for d in cf.delay_terms if d != 0]
    if len(delays) != 1:
        _refuse(cf, f"it has {len(delays)} delays ({', '.join(map(str, delays)) or 'none'}), "
                    "not exactly one")
    d = delays[0]
    if delay is None:
        if not (isinstance(d, sp.Symbol) and d.name in cf.parameters):
            _refuse(cf, f"the delay {d} is not one parameter")
        return d, d
    if delay not in cf.parameters:
        raise ValueError(f"delay parameter {delay!r} is not a parameter of "
                         f"{cf.name or 'f'} ({list(cf.parameters)})")
    tau = next((s for s in d.free_symbols if s.name == delay), None)
    if tau is None or sp.simplify(d - tau) != 0:
        _refuse(cf, f"the delay is {d}, not the parameter {delay!r}")
    return d, tau


def _poly_coeffs(cf, expr, what):
    import sympy as sp

    lam = cf.lam
    try:
        poly = sp.Poly(sp.expand(expr), lam)
    except sp.PolynomialError:
        _refuse(cf, f"{what} is not a polynomial in {lam}")
    coeffs = poly.all_coeffs()
    if any(c.has(lam) for c in coeffs):
        _refuse(cf, f"{what} is not a polynomial in {lam}")
    return coeffs


def _split_phase(cf, Qe, tau):
    """``(Q, g)`` with ``Qe = Q exp(g tau)``, ``Q`` and ``g`` free of ``tau``: every term of ``Qe``
    must carry the same exponential factor in ``tau``."""
    import sympy as sp

    phases, parts = [], []
    for term in sp.Add.make_args(sp.expand(Qe)):
        arg, rest = sp.Integer(0), sp.Integer(1)
        for f in sp.Mul.make_args(term):
            if isinstance(f, sp.exp) and f.has(tau):
                arg += f.args[0]
            else:
                rest *= f
        arg = sp.expand(arg)
        g = arg.coeff(tau, 1)
        c0 = sp.expand(arg - g * tau)
        if rest.has(tau) or g.has(tau) or g.has(cf.lam) or c0.has(tau):
            _refuse(cf, f"the delayed part depends on {tau} otherwise than by a factor "
                        f"exp(g {tau})")
        phases.append(g)
        parts.append(rest * sp.exp(c0))
    g = phases[0]
    if any(h != g and sp.simplify(h - g) != 0 for h in phases[1:]):
        _refuse(cf, f"the delayed terms carry different factors exp(g {tau}): "
                    f"{sorted(set(map(str, phases)))}")
    return sp.Add(*parts), g


@dataclass(frozen=True)
class OneDelaySplit:
    """Symbolic Eq. (1): ``f = P(lam) + Q(lam) exp(-(lam + i sigma) tau)``.

    Attributes
    ----------
    p, q : list of sympy.Expr
        Coefficients of ``P`` and ``Q`` in ``lam``, highest degree first, free of ``tau``.
    sigma : sympy.Expr
        The shift (``i g``), free of ``lam`` and ``tau``.
    tau : sympy.Symbol
        The delay parameter.
    names, symbols : tuple
        The other parameters, in ``cf.parameters`` order, and their symbols.
    """

    p: list
    q: list
    sigma: object
    tau: object
    names: tuple
    symbols: tuple


def split_symbolic(cf, delay: str | None = None) -> OneDelaySplit:
    """The symbolic split of ``cf`` (computed once per ``cf`` and ``delay``); ``ValueError`` if none."""
    from ..characteristic import derived_function

    return derived_function(cf, f"one-delay-split/{delay}", lambda: _split(cf, delay))


def _split(cf, delay):
    import sympy as sp

    terms = cf.delay_terms
    for c in terms.values():  # exp_decomposition leaves an exponential in a denominator here
        if any(isinstance(x, sp.exp) and x.has(cf.lam) for x in sp.preorder_traversal(c)):
            _refuse(cf, f"a term {c} is not a polynomial in {cf.lam} times exp(-{cf.lam} d)")
    d, tau = _delay_symbol(cf, delay)
    P = terms.get(sp.Integer(0), sp.Integer(0))
    if P.has(tau):
        _refuse(cf, f"the undelayed part depends on the delay {tau}")
    Q, g = _split_phase(cf, terms[d], tau)
    p_c, q_c = _poly_coeffs(cf, P, "the undelayed part"), _poly_coeffs(cf, Q, "the delayed part")
    names = tuple(n for n in cf.parameters if n != tau.name)
    syms = tuple(next((s for s in cf.expr.free_symbols if s.name == n), sp.Symbol(n))
                 for n in names)
    return OneDelaySplit(p_c, q_c, sp.expand(sp.I * g), tau, names, syms)


def split_one_delay(cf, values: dict, delay: str | None = None, dps: int | None = None):
    """``(p, q, sigma)`` of Eq. (1) at the parameter ``values`` (the delay's own value unused).

    ``p, q``: coefficient lists, highest degree first -- Python complex numbers
    (``dps=None``) or mpmath numbers at ``dps`` digits; ``sigma`` likewise real.
    Each coefficient is evaluated in mpmath (at ``dps + 10`` digits, or 30 before
    rounding to double), so no precision is lost before the crossing
    polynomial is formed.  Raises ``ValueError`` for a function not of the form,
    or a missing parameter value.
    """
    import mpmath

    tau, names, n_p, sigma, fns = _split_code(cf, delay)
    vals = []
    for n in names:
        if n in values:
            vals.append(values[n])
        elif n in cf.defaults:
            vals.append(cf.defaults[n])
        else:
            raise ValueError(f"parameter {n!r} is required by {cf.name or 'f'}")
    extra = set(values) - set(cf.parameters)
    if extra:
        raise ValueError(f"unknown parameter(s) {sorted(extra)} for {cf.name or 'f'}; "
                         f"expected {list(cf.parameters)}")
    with mpmath.workdps(30 if dps is None else int(dps) + 10):
        mv = [mpmath.mpmathify(v) for v in vals]
        ev = [mpmath.mpmathify(fn(*mv)) for fn in fns]
        sig = ev.pop()
        if abs(mpmath.im(sig)) > mpmath.mpf(10) ** (-12 if dps is None else -dps) \
                * max(1, abs(sig)):
            _refuse(cf, f"the delayed part carries exp(-i ({sigma}) {tau}) with a "
                        f"complex shift here, so |Q| depends on {tau}")
        sig = mpmath.re(sig)
        if dps is None:
            ev, sig = [complex(v) for v in ev], float(sig)
        else:
            ev, sig = [+v for v in ev], +sig
    return ev[:n_p], ev[n_p:], sig


def _split_code(cf, delay):
    """``(delay name, other names, len(P), sigma text, mpmath functions of P, Q, sigma)``:
    from a cached function's entry (``cf.one_delay_code``, no sympy when warm), else from
    :func:`split_symbolic`; ``ValueError`` if ``cf`` is not of the form."""
    code = getattr(cf, "one_delay_code", None)
    if code is not None:
        return code(delay, split_symbolic)
    s = split_symbolic(cf, delay)
    return s.tau.name, s.names, len(s.p), str(s.sigma), _mp_functions(cf, delay)


def split_delay_name(cf, delay: str | None = None) -> str:
    """The name of the one delay of ``cf`` (see :func:`split_one_delay`); ``ValueError`` if
    ``cf`` is not of the one-delay form."""
    return _split_code(cf, delay)[0]


def _mp_functions(cf, delay):
    from ..characteristic import derived_function

    def build():
        import sympy as sp

        s = split_symbolic(cf, delay)
        return [sp.lambdify(s.symbols, e, modules="mpmath") for e in s.p + s.q + [s.sigma]]

    return derived_function(cf, f"one-delay-split-mp/{delay}", build)


def characteristic_hopf_points(cf, params=None, /, *, tau_max, delay: str | None = None,
                               dps: int | None = None, **kw) -> list:
    """Hopf points ``(omega, tau_k)`` of a characteristic function with exactly one delay.

    ``cf`` must have the form (1) of :mod:`ddecont.roots.crossing` in its delay
    parameter (see the module docstring): ``f = P(lam) + Q(lam) exp(-lam tau)
    exp(g tau)``, ``sigma = i g`` real.  Roots that do not depend on ``tau``
    (such as a symmetry's neutral root) are left out, as in
    :func:`~ddecont.roots.crossing.hopf_crossings`.

    Parameters
    ----------
    cf : CharacteristicFunction
    params : mapping, optional
        Values of every parameter but the delay (keywords also accepted); a
        value given for the delay is ignored.
    tau_max : float
        Largest delay searched.
    delay : str, optional
        The delay parameter; by default the one parameter the delay is.
    dps : int, optional
        mpmath digits (default: floating point).

    Returns
    -------
    list of HopfCrossing

    Raises
    ------
    ValueError
        When ``cf`` is not of the form (1) (several delays, a delay that is not
        one parameter, ``P`` or ``Q`` depending on the delay otherwise than by
        ``exp(g tau)``, a non-polynomial term, a real part in ``g``).
    """
    from ..characteristic import merge_params
    from .crossing import hopf_crossings

    values = dict(merge_params(params, kw))
    p, q, sigma = split_one_delay(cf, values, delay, dps)
    return hopf_crossings(p, q, tau_max, sigma=sigma, dps=dps)
