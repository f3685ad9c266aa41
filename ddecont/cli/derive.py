"""``ddecont derive``: print a characteristic function derived from Eq. (1)."""

from __future__ import annotations

from ._common import emit_json


def register(sub) -> None:
    p = sub.add_parser("derive", help="print a characteristic function derived symbolically from Eq. (1)",
                       description="Derive the linearised system and characteristic function of the "
                                   "swarm's ring or rotating state with sympy, starting from Eq. (1).")
    p.add_argument("--state", required=True, choices=["ring", "rotating"])
    p.add_argument("--family", choices=["first-harmonic", "other-harmonics", "homogeneous",
                                        "nonhomogeneous"],
                   help="mode family (default: first-harmonic for ring, nonhomogeneous for rotating)")
    p.add_argument("--latex", action="store_true", help="print LaTeX instead of plain text")
    p.add_argument("--json", action="store_true", help="print one JSON object")
    p.set_defaults(func=run)


def run(args) -> int:
    from ..models.swarm.report import derive

    result = derive(args.state, args.family)
    if args.json:
        out = result.to_dict()
        if args.latex:
            out["latex"] = result.latex()
        emit_json(out)
    elif args.latex:
        print(result.latex())
    else:
        print(result.text())
    return 0
