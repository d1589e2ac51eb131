"""Grid-convergence index (GCI) of a quantity computed on three grids (solver-agnostic).

The procedure of Celik, Ghia, Roache, Freitas, Coleman & Raad (2008), "Procedure for
estimation and reporting of uncertainty due to discretization in CFD applications",
J. Fluids Eng. 130, 078001 (the J. Fluids Eng. editorial policy), built on Roache (1994),
J. Fluids Eng. 116, 405-413, and Roache (1997), Annu. Rev. Fluid Mech. 29, 123-160.

Grids 1 (finest), 2, 3 (coarsest) with representative cell sizes h1 < h2 < h3 and
solutions phi1, phi2, phi3; r21 = h2/h1, r32 = h3/h2 (Celik: r > 1.3 recommended);
eps21 = phi2 - phi1, eps32 = phi3 - phi2, s = sign(eps32/eps21). Apparent order p
(Celik eqs. 3a-3c), solved by fixed-point iteration:

    p = |ln|eps32/eps21| + q(p)| / ln r21,
    q(p) = ln((r21^p - s) / (r32^p - s))        (q = 0 when r21 = r32).

Richardson extrapolation (eq. 4): phi_ext21 = (r21^p phi1 - phi2) / (r21^p - 1).
Approximate and extrapolated relative errors (eqs. 5): e_a21 = |(phi1 - phi2)/phi1|,
e_ext21 = |(phi_ext21 - phi1)/phi_ext21|. Fine-grid convergence index (eq. 6, safety factor
Fs = 1.25 for three grids, Roache 1997):

    GCI_fine21 = Fs e_a21 / (r21^p - 1)       (relative; times |phi1| in the quantity's units).

Where the extrapolation does not apply, :func:`gci` says so instead of giving a number
that looks like an error bar. ``u_abs`` is the uncertainty a band is drawn with (quantity's
units): GCI_fine where it exists, 0 when converged, the oscillation's half-range when
oscillatory, None otherwise; ``u_method`` names which.

* ``oscillatory``: s < 0 (the solution does not change monotonically with the grid;
  Celik: "oscillatory convergence", the order is not defined). No GCI; the uncertainty is
  then bounded by half the range of the oscillation, U = (S_U - S_L)/2 with S_U, S_L the
  largest and smallest of the three solutions (Stern, Wilson, Coleman & Paterson 2001,
  "Comprehensive approach to verification and validation of CFD simulations - Part 1",
  J. Fluids Eng. 123, 793-802, doi:10.1115/1.1412235, section on oscillatory convergence);
* ``converged``: eps21 = eps32 = 0 to round-off (no discretisation error measurable);
* ``indeterminate``: only one of eps21, eps32 is zero (no ratio, no order);
* ``order out of range``: monotone, but p <= ``p_min`` or p > ``p_max``
  (default (0.5, 2 x formal order): a p near 0 makes r^p - 1 tiny and the GCI meaningless;
  a p far above the scheme's formal order means the grids are not in the asymptotic
  range). Then, as Roache (1997) recommends when the observed order is unreliable, a
  conservative index with the FORMAL order and Fs = 3 (the two-grid safety factor) is
  reported alongside, flagged;
* ``not converged``: the fixed-point iteration did not settle.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

__all__ = ["GCIResult", "gci", "apparent_order", "probe_table"]


@dataclass(frozen=True)
class GCIResult:
    """Outcome of :func:`gci`. ``status`` is ``"ok"`` or the plain reason why not (module docstring)."""

    status: str
    h: tuple  # (h1, h2, h3), finest first
    phi: tuple  # (phi1, phi2, phi3)
    r21: float
    r32: float
    p: float | None  # apparent order (None where undefined)
    phi_ext: float | None  # Richardson-extrapolated value (None unless status ok)
    e_a21: float | None  # approximate relative error |(phi1 - phi2)/phi1|
    e_ext21: float | None  # extrapolated relative error
    gci_fine: float | None  # relative GCI of the fine-grid value (status ok)
    gci_fine_abs: float | None  # GCI in the quantity's units: gci_fine * |phi1|
    gci_conservative_abs: float | None  # formal order, Fs = 3 (order out of range only)
    message: str  # one line for a table or a report
    u_abs: float | None = None  # the band's half-width: GCI_fine, or the oscillation half-range (module docstring)
    u_method: str = ""  # "GCI_fine" | "oscillation half-range" | "converged" | "" (no band)

    def as_dict(self) -> dict:
        return asdict(self)

    def table_row(self) -> dict:
        """The columns of a GCI table row (:func:`probe_table`; units in the names, Pa for the quantity)."""
        return {"h1_m": self.h[0], "h2_m": self.h[1], "h3_m": self.h[2], "phi1_pa": self.phi[0],
                "phi2_pa": self.phi[1], "phi3_pa": self.phi[2], "status": self.status, "p": self.p,
                "phi_ext_pa": self.phi_ext, "gci_fine_pa": self.gci_fine_abs, "gci_fine_rel": self.gci_fine,
                "gci_conservative_pa": self.gci_conservative_abs, "u_pa": self.u_abs, "u_method": self.u_method,
                "message": self.message}


def apparent_order(r21: float, r32: float, eps21: float, eps32: float, *, tol: float = 1e-10,
                   max_iter: int = 200) -> float | None:
    """Celik et al. (2008) eqs. 3a-3c by fixed-point iteration; None if it does not converge or
    eps21/eps32 is zero."""
    if eps21 == 0.0 or eps32 == 0.0:
        return None
    s = math.copysign(1.0, eps32 / eps21)
    ln_ratio = math.log(abs(eps32 / eps21))
    p = abs(ln_ratio) / math.log(r21)  # the r21 = r32 value as the starting guess
    for _ in range(max_iter):
        a, b = r21 ** p - s, r32 ** p - s
        if a <= 0 or b <= 0:
            return None
        q = math.log(a / b)
        p_new = abs(ln_ratio + q) / math.log(r21)
        if abs(p_new - p) <= tol * max(1.0, p):
            return p_new
        p = p_new
    return None


def gci(h, phi, *, formal_order: float = 2.0, p_min: float = 0.5, p_max: float | None = None,
        fs: float = 1.25, round_off: float = 1e-12) -> GCIResult:
    """GCI of ``phi`` computed on three grids of sizes ``h`` (any order; sorted finest first).

    ``formal_order``: the scheme's nominal order (2 for interFoam's linear/Gauss schemes in
    space; used for the range check and the conservative fallback). ``p_max`` default
    2 x formal order. ``round_off``: |eps| below ``round_off * max|phi|`` counts as zero.
    Raises ``ValueError`` (one line) for input that is not three finite grids with distinct
    positive sizes.
    """
    hs, ps = list(map(float, h)), list(map(float, phi))
    if len(hs) != 3 or len(ps) != 3:
        raise ValueError(f"gci needs three grid sizes and three values, got {len(hs)} and {len(ps)}")
    if not all(math.isfinite(x) for x in hs + ps) or min(hs) <= 0:
        raise ValueError(f"gci needs finite values and positive grid sizes, got h={hs}, phi={ps}")
    order = sorted(range(3), key=lambda i: hs[i])
    (h1, h2, h3), (f1, f2, f3) = [hs[i] for i in order], [ps[i] for i in order]
    if not (h1 < h2 < h3):
        raise ValueError(f"gci needs three distinct grid sizes, got {hs}")
    r21, r32 = h2 / h1, h3 / h2
    p_hi = 2.0 * formal_order if p_max is None else float(p_max)
    eps21, eps32 = f2 - f1, f3 - f2
    scale = max(abs(f1), abs(f2), abs(f3), 1e-300)
    e_a21 = abs(eps21 / f1) if f1 != 0 else None
    base = dict(h=(h1, h2, h3), phi=(f1, f2, f3), r21=r21, r32=r32, e_a21=e_a21)
    none = dict(phi_ext=None, e_ext21=None, gci_fine=None, gci_fine_abs=None, gci_conservative_abs=None)
    ratio_note = f" (r21 = {r21:.3g}, r32 = {r32:.3g}; Celik: r > 1.3)" if min(r21, r32) < 1.3 else ""
    if abs(eps21) <= round_off * scale and abs(eps32) <= round_off * scale:
        return GCIResult(status="converged", p=None, message="no change between the grids (round-off): converged",
                         u_abs=0.0, u_method="converged",
                         **base, **{**none, "gci_fine": 0.0, "gci_fine_abs": 0.0})
    if abs(eps21) <= round_off * scale or abs(eps32) <= round_off * scale:
        return GCIResult(status="indeterminate", p=None, **base, **none,
                         message=f"one grid pair shows no change (phi = {f1:.4g}, {f2:.4g}, {f3:.4g} fine to coarse): "
                                 f"no apparent order, no Richardson extrapolation, no GCI{ratio_note}")
    if eps32 / eps21 < 0:
        u_osc = 0.5 * (max(f1, f2, f3) - min(f1, f2, f3))
        return GCIResult(status="oscillatory", p=None, **base, **none, u_abs=u_osc, u_method="oscillation half-range",
                         message=f"oscillatory convergence (phi = {f1:.4g}, {f2:.4g}, {f3:.4g} fine to coarse): "
                                 f"no apparent order, no Richardson extrapolation, no GCI; oscillation bound "
                                 f"U = (max - min)/2 = {u_osc:.3g} (Stern et al. 2001){ratio_note}")
    p = apparent_order(r21, r32, eps21, eps32)
    if p is None:
        return GCIResult(status="not converged", p=None, **base, **none,
                         message=f"apparent-order iteration did not converge{ratio_note}")
    if not (p_min < p <= p_hi):
        cons = 3.0 * abs(eps21) / (r21 ** formal_order - 1.0)
        return GCIResult(status="order out of range", p=p, **base, **{**none, "gci_conservative_abs": cons},
                         message=f"apparent order p = {p:.3g} outside ({p_min:g}, {p_hi:g}]: not in the asymptotic "
                                 f"range, no Richardson extrapolation; conservative GCI (formal order "
                                 f"{formal_order:g}, Fs = 3) = {cons:.3g}{ratio_note}")
    rp = r21 ** p
    phi_ext = (rp * f1 - f2) / (rp - 1.0)
    e_ext = abs((phi_ext - f1) / phi_ext) if phi_ext != 0 else None
    g = fs * e_a21 / (rp - 1.0) if e_a21 is not None else None
    g_abs = fs * abs(eps21) / (rp - 1.0)
    return GCIResult(status="ok", p=p, phi_ext=phi_ext, e_ext21=e_ext, gci_fine=g, gci_fine_abs=g_abs,
                     gci_conservative_abs=None, u_abs=g_abs, u_method="GCI_fine", **base,
                     message=f"p = {p:.3g}, phi_ext = {phi_ext:.4g}, GCI_fine = {g_abs:.3g}"
                             + (f" ({100 * g:.3g} %)" if g is not None else "") + ratio_note)


def probe_table(datasets, t_start: float, t_end: float, period: float | None = None, *, n_cycles: int = 9,
                formal_order: float = 2.0, h_from: str = "n_elements"):
    """GCI of the mean and the mean peak pressure at every gauge from three runs of one scene.

    ``datasets``: three ``sloshing.probes`` datasets (any order). Grid sizes: ``h_from =
    "n_elements"`` (default) uses Celik et al.'s representative size h = (V/N)^(1/dim)
    (eq. 1), scaled to metres by the finest run's ``resolution_m`` (only the ratios enter the
    GCI); ``"resolution_m"`` uses the nominal cell sizes. Mean over ``[t_start, t_end]``
    (``sloshing.metrics.mean_pressure``); mean peak over ``n_cycles`` periods from
    ``t_start`` (``sloshing.metrics.mean_peak_pressure``; skipped when ``period`` is None).
    Returns a ``pandas.DataFrame``: probe, quantity, h1..h3 (m), phi1..phi3 (Pa, finest
    first), status, p, phi_ext, gci_fine_pa, gci_fine_rel, gci_conservative_pa, u_pa, u_method
    (the band's half-width and its kind, :class:`GCIResult`), message.
    """
    import pandas as pd

    from sloshing import metrics

    ds = list(datasets)
    if len(ds) != 3:
        raise ValueError(f"probe_table needs three runs, got {len(ds)}")
    scenes = {d.attrs.get("scene") for d in ds}
    if len(scenes) != 1:
        raise ValueError(f"probe_table needs three runs of one scene, got {sorted(map(str, scenes))}")
    if h_from == "resolution_m":
        hs = [float(d.attrs["resolution_m"]) for d in ds]
    elif h_from == "n_elements":
        n = [float(d.attrs["n_elements"]) for d in ds]
        dims = {int(d.attrs["dim"]) for d in ds}
        if len(dims) != 1:
            raise ValueError(f"probe_table needs runs of one dimension, got {sorted(dims)}")
        dim = dims.pop()
        fine = max(range(3), key=lambda i: n[i])
        hs = [float(ds[fine].attrs["resolution_m"]) * (n[fine] / x) ** (1.0 / dim) for x in n]
    else:
        raise ValueError(f"h_from must be 'n_elements' or 'resolution_m', got {h_from!r}")
    probes = [str(p) for p in ds[0]["probe"].values]
    values = metrics.run_values(ds, t_start, t_end, period, n_cycles)
    rows = []
    for probe in probes:
        for q, per_run in values.items():
            r = gci(hs, [v[probe] for v in per_run], formal_order=formal_order)
            rows.append({"probe": probe, "quantity": q, **r.table_row()})
    return pd.DataFrame(rows)
