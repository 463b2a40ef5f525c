"""The scale fit of `studies trend`: one rule, a weighted straight line in a model variable of
the drum diameter, for every measure, for the prediction at the paper's 500 mm drum and for the
backtests that predict a measured scale from the smaller ones.

Model. y = a + b x with x = d_large / D (d_large the large bead's diameter of the study's
cases, 4 mm), the alternative x = ln(D / 1 m) fitted beside it for comparison. The finite-size
effect of the bead/drum ratio vanishes as d_large / D -> 0, so a line in d_large / D has a
finite large-drum limit a (the value at D -> infinity) and 500 mm lies close to it
(d_large / D = 0.008 against 0.04 .. 0.1 for the 40 .. 100 mm ensembles); a line in ln D grows
without bound and its prediction moves by b ln(500 / D_max) beyond the largest scale. The
backtests compare both on the measured scales (docs/findings.md, "Scale trend").

Rule (:func:`fit_line`). Weighted least squares with weights 1 / SE^2 (drumpost.stats.wls_line),
the parameters' covariance from the SEs, dof = points - 2, chi^2 p-value for dof >= 1. The value
at a diameter has the SE sqrt(x0' C x0), x0 = (1, x(D)), and the 95 % interval value ± q SE,
q = t_0.975,dof (drumpost.stats.t_quantile), for dof 0 (two points: an exact line) the normal
quantile 1.96. An inconsistent fit (p < 0.05) predicts nothing: the line does not describe the
scales, and an inflated covariance (chi^2 / dof, the Birge ratio) would still assume that it
does while its dof-1 or dof-2 estimate of the scatter is itself uncertain by a factor of several.

Points. Per measure only ensemble scales (>= 2 members with the measure, an SE from the member
spread) enter a fit; a scale of one run per case is left out and named (its SE is its time
average's and leaves out the spread between insertion seeds), but with a finite SE it is still a
backtest target, marked as one run (its SE too small, so a disagreement is an upper bound).
The gaps are wet - dry of one study, SE sqrt(SE_dry^2 + SE_wet^2) (independent ensembles).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from drumpost.stats import chi2_sf, t_quantile, wls_line

TARGET_D = 0.5  # [m] the paper's drum
ALPHA = 0.05  # 95 % intervals, consistency p-value limit
CHOSEN = "d/D"
MODELS = {"d/D": "d_large / D", "ln D": "ln(D / 1 m)"}  # model -> its variable x

# (measure, label, row key, case or "gap" = wet - dry of one study)
MEASURES: tuple[tuple[str, str, str, str], ...] = (
    ("S dry", "steady S, dry", "S_ss [-]", "dry"),
    ("S wet", "steady S, wet", "S_ss [-]", "wet"),
    ("S gap", "steady S_wet - S_dry", "S_ss [-]", "gap"),
    ("t_ss dry", "time to steady state, dry [rev]", "t_ss [rev]", "dry"),
    ("t_ss wet", "time to steady state, wet [rev]", "t_ss [rev]", "wet"),
    ("core dry", "core contrast, dry", "core contrast [-]", "dry"),
    ("core wet", "core contrast, wet", "core contrast [-]", "wet"),
    ("core gap", "core contrast wet - dry", "core contrast [-]", "gap"),
)
_COUNT = {
    "S_ss [-]": "members",
    "t_ss [rev]": "t_ss members",
    "core contrast [-]": "pattern members",
}


def model_x(model: str, D: np.ndarray, d_large: np.ndarray) -> np.ndarray:
    """The model variable of diameters D [m] (d_large [m] the large bead's diameter)."""
    D = np.asarray(D, dtype=float)
    if model == "d/D":
        return np.asarray(d_large, dtype=float) / D
    if model == "ln D":
        return np.log(D)
    raise ValueError(f"unknown scale model {model!r} (models: {', '.join(MODELS)})")


@dataclass(frozen=True)
class Fit:
    """y = a + b x by weighted least squares over the points."""

    beta: np.ndarray  # (a, b)
    cov: np.ndarray  # their covariance from the SEs
    chi2: float
    dof: int
    p_value: float  # chi^2 p-value; NaN for dof 0
    q: float  # 97.5 % quantile: t at dof, the normal for dof 0

    @property
    def consistent(self) -> bool:
        return self.dof == 0 or self.p_value >= ALPHA

    def at(self, x0: float) -> tuple[float, float]:
        """The line's value at x0 and its SE from the parameters' covariance."""
        v = np.array([1.0, x0])
        return float(v @ self.beta), math.sqrt(float(v @ self.cov @ v))


def fit_line(x: np.ndarray, y: np.ndarray, se: np.ndarray) -> Fit:
    """The one fitting rule (module docstring); >= 2 points at >= 2 distinct x."""
    x = np.asarray(x, dtype=float)
    if x.size < 2 or np.unique(x).size < 2:
        raise ValueError(f"a line needs >= 2 distinct scales, got {np.unique(x).size}")
    beta, cov, chi2 = wls_line(x, y, se)
    dof = int(x.size - 2)
    p = chi2_sf(chi2, dof) if dof >= 1 else math.nan
    q = t_quantile(1.0 - ALPHA / 2, dof if dof >= 1 else math.inf)
    return Fit(beta, cov, chi2, dof, p, q)


def _why_not(r: dict, key: str) -> str | None:
    """Why a row's measure cannot enter a fit (None: it can)."""
    v, se = r[key], r[key.replace(" [", " SE [")]
    if key == "S_ss [-]" and not r["S_ss steady"]:
        return "no steady state"
    if r["members"] < 2 or (key == "S_ss [-]" and r["S_ss SE kind"] != "ensemble"):
        return "one run per case, its SE without the spread between insertion seeds"
    if not (np.isfinite(v) and np.isfinite(se) and se > 0):
        return f"no SE ({r[_COUNT[key]]} of {r['members']} members with the measure)"
    return None


def _point(r: dict, key: str) -> dict:
    return {
        "study": r["study"],
        "D": r["D [mm]"] / 1000.0,
        "d_large": r["d_large [mm]"] / 1000.0,
        "y": r[key],
        "se": r[key.replace(" [", " SE [")],
    }


def points(rows: list[dict], key: str, case: str) -> tuple[list[dict], list[dict], list[str]]:
    """(fit points, one-run targets with a finite SE, the left-out scales named) of a measure."""
    if case != "gap":
        pairs = [(r, None) for r in rows if r["case"] == case]
    else:
        wet = {r["study"]: r for r in rows if r["case"] == "wet"}
        pairs = [(r, wet[r["study"]]) for r in rows if r["case"] == "dry" and r["study"] in wet]
    fit, runs, left = [], [], []
    for dry, wet in pairs:
        why = [w for w in (_why_not(dry, key), wet and _why_not(wet, key)) if w]
        p = _point(dry, key)
        if wet is not None:
            w = _point(wet, key)
            p["y"], p["se"] = w["y"] - p["y"], math.hypot(w["se"], p["se"])
        if not why:
            fit.append(p)
            continue
        left.append(f"{dry['study']} ({dry['D [mm]']:g} mm: {why[0]})")
        if why[0].startswith("one run") and np.isfinite(p["y"]) and np.isfinite(p["se"]):
            runs.append(p | {"one run": True})
    return fit, runs, left


def _arrays(ps: list[dict], model: str) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    x = model_x(model, [p["D"] for p in ps], [p["d_large"] for p in ps])
    return x, np.array([p["y"] for p in ps]), np.array([p["se"] for p in ps])


def _x_at(ps: list[dict], model: str, D: float) -> float:
    """The model variable at D with the points' large bead (one d_large over the scales)."""
    d = {p["d_large"] for p in ps}
    if len(d) > 1:
        raise ValueError(f"the scales differ in d_large ({sorted(d)} m): one d_large / D axis")
    return float(model_x(model, np.array([D]), np.array([d.pop()]))[0])


def _refuse(out: dict, reason: str) -> dict:
    out["reason"] = reason
    out["sentence"] = f"no prediction at 500 mm: {reason}"
    return out


def at_target(ps: list[dict], model: str) -> dict:
    """The fit over the ensemble points and its 95 % interval at 500 mm: only with >= 3 scales
    and consistent scales, else the reason."""
    scales = sorted({1000.0 * p["D"] for p in ps})
    out: dict = {"model": model, "scales [mm]": scales, "points": len(ps), "allowed": False}
    if not scales:
        return _refuse(out, "no ensemble scale")
    if len(scales) < 3:
        listed = ", ".join(f"{s:g}" for s in scales)
        return _refuse(out, f"fewer than 3 ensemble scales ({len(scales)}: {listed} mm)")
    f = fit_line(*_arrays(ps, model))
    se_a, se_b = np.sqrt(np.diag(f.cov))
    out.update(intercept=float(f.beta[0]), intercept_se=float(se_a), slope=float(f.beta[1]))
    out.update(slope_se=float(se_b), chi2=f.chi2, dof=f.dof, p_value=f.p_value, q975=f.q)
    out.update(covariance=f.cov.tolist(), slope_resolved=bool(abs(f.beta[1]) > f.q * se_b))
    if not f.consistent:
        return _refuse(
            out, f"scales inconsistent: chi²/dof = {f.chi2 / f.dof:.2f}, p = {f.p_value:.2g}"
        )
    x0 = _x_at(ps, model, TARGET_D)
    out["d_large [mm]"] = 1000.0 * ps[0]["d_large"]
    value, se = f.at(x0)
    out.update(allowed=True, prediction=value, prediction_se=se)
    out.update(ci95_low=value - f.q * se, ci95_high=value + f.q * se)
    out["factor"] = 1000.0 * TARGET_D / max(scales)
    out["sentence"] = (
        f"{value:.3g} at 500 mm, 95 % interval [{value - f.q * se:.3g}, {value + f.q * se:.3g}] "
        f"(a = {f.beta[0]:.3g} ± {se_a:.2g}, b = {f.beta[1]:+.3g} ± {se_b:.2g} per {MODELS[model]}"
        f"{'' if out['slope_resolved'] else ', slope not resolved'}, chi²/dof = "
        f"{f.chi2 / f.dof:.2f}, p = {f.p_value:.2g}; a factor of {out['factor']:.3g} in D beyond "
        f"the largest scale)"
    )
    return out


def backtests(ps: list[dict], runs: list[dict], model: str) -> list[dict]:
    """Each scale with >= 2 smaller ensemble scales predicted from those only (fit_line) and
    compared with its measurement: difference measured - predicted, its SE (the prediction's and
    the measurement's combined), z, consistent when |z| <= the prediction's quantile q."""
    out = []
    for t in sorted(ps + runs, key=lambda p: p["D"]):
        base = [p for p in ps if p["D"] < t["D"]]
        if len({p["D"] for p in base}) < 2:
            continue
        f = fit_line(*_arrays(base, model))
        row = {"model": model, "target [mm]": 1000.0 * t["D"], "target study": t["study"]}
        row["from [mm]"] = sorted({1000.0 * p["D"] for p in base})
        row.update(points=len(base), dof=f.dof, p_value=f.p_value, q975=f.q)
        row.update(measured=t["y"], measured_se=t["se"], one_run=bool(t.get("one run")))
        if not f.consistent:
            row["verdict"] = f"no prediction: smaller scales inconsistent (p = {f.p_value:.2g})"
            out.append(row)
            continue
        pred, pse = f.at(_x_at(base + [t], model, t["D"]))
        diff, se = t["y"] - pred, math.hypot(pse, t["se"])
        row.update(predicted=pred, predicted_se=pse, difference=diff, difference_se=se)
        row.update(z=diff / se, consistent=bool(abs(diff / se) <= f.q))
        row["verdict"] = ("consistent" if row["consistent"] else "not consistent") + (
            " (target one run: its SE without the seed spread)" if row["one_run"] else ""
        )
        out.append(row)
    return out


def scale_fits(rows: list[dict]) -> dict:
    """Every measure's fits (the chosen model first, then the alternative) and backtests."""
    fits, tests = [], []
    for measure, label, key, case in MEASURES:
        ps, runs, left = points(rows, key, case)
        if not ps and not runs:
            continue
        for model in (CHOSEN, *(m for m in MODELS if m != CHOSEN)):
            v = {"measure": measure, "label": label} | at_target(ps, model)
            if left:
                v["left out"] = left
            fits.append(v)
            tests += [{"measure": measure, "label": label} | b for b in backtests(ps, runs, model)]
    return {"model": CHOSEN, "models": dict(MODELS), "fits": fits, "backtests": tests}
