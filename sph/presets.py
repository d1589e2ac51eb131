"""Named presets of RunConfig options (issue #14 item 4): ``--preset fast|accurate|paper``.

``paper`` is the reproduction default: the RunConfig defaults, i.e. Trimulyono et al. (2019),
doi:10.3390/jmse7080247, Table 3. The other presets change a few options from it, each chosen from a
measured speed-against-error study and documented with it (``EVIDENCE``). Explicit options always
win over a preset's (``RunConfig.flat(preset="fast", coefsound=40)`` runs coefsound 40).
"""
from __future__ import annotations

PRESETS: dict[str, dict] = {
    "paper": {},
}

EVIDENCE: dict[str, str] = {
    "paper": "Trimulyono et al. 2019 Table 3 (the RunConfig defaults)",
}


def options(name: str) -> dict:
    """The options of preset ``name`` (a copy); ``ValueError`` in one line for an unknown name."""
    if name not in PRESETS:
        raise ValueError(f"unknown preset {name!r} (use {', '.join(repr(p) for p in PRESETS)})")
    return dict(PRESETS[name])
