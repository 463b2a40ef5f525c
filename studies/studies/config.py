"""Study definitions (studies/ensemble_studies.toml) and the members they expand to."""

from __future__ import annotations

from dataclasses import dataclass, field
from pathlib import Path

import tomllib

from .casevars import case_float
from .paths import DEFAULT_CONFIG, REPO

__all__ = ["REPO", "DEFAULT_CONFIG", "ConfigError", "Setting", "Member", "Study", "load_study"]

CASES = ("dry", "wet")
KN_SEED = case_float("kn_seed")  # the cases' default [N/m] (k_n = kn_seed D / 0.5 m)
RESTITUTION = case_float("restitution")  # the cases' default (enters t_c / t_crit)


KEYS = {
    "preset",
    "D",
    "revolutions",
    "cases",
    "settings",
    "seeds",
    "cell",
    "frozen",
    "vars",
    "ranks",
    "keep_frames",
}
# -var names the runner sets itself (member.command): a study's `vars` may not set them
RUNNER_VARS = (
    {"casedir", "preset", "D", "revolutions", "seed_small", "seed_large"}
    | {
        "steps_per_tc",
        "kn_seed",
        "dt_check_warn",
        "rundir",
        "resume",
        "overwrite",
    }
    | {"kn", "dt", "restitution", "D_seed"}
)  # these set or enter dt and k_n: the setting's job


class ConfigError(ValueError):
    """A study definition is missing a key or has a value outside what is allowed."""


@dataclass(frozen=True)
class Setting:
    fraction: float  # dt / t_crit of the small-small normal spring-dashpot
    kn_factor: float  # k_n / the cases' k_n

    @property
    def name(self) -> str:
        return f"f{self.fraction:g}_k{self.kn_factor:g}"


@dataclass(frozen=True)
class Member:
    case: str
    setting: Setting
    seed_index: int  # 1-based
    seeds: tuple[int, int]

    @property
    def name(self) -> str:
        return f"{self.case}_{self.setting.name}_s{self.seed_index}"


@dataclass(frozen=True)
class Study:
    name: str
    preset: str
    D: float
    revolutions: float
    cases: tuple[str, ...]
    settings: tuple[Setting, ...]
    seed_pairs: tuple[tuple[int, int], ...]
    cell: float | None  # None = drumpost's auto rule
    frozen: dict[str, str]
    vars: dict[str, str] = field(default_factory=dict)  # further -var NAME VALUE of every member
    ranks: int = 1  # MPI ranks of every member (mpirun -np)
    keep_frames: tuple[float, ...] = ()  # revolutions whose particle frames results keep (gzip)

    @property
    def reference(self) -> Setting:
        return self.settings[0]

    def members(self, case: str | None = None) -> list[Member]:
        """Run order: case, then setting (config order), then insertion seed."""
        return [
            Member(c, s, k + 1, pair)
            for c in self.cases
            if case in (None, c)
            for s in self.settings
            for k, pair in enumerate(self.seed_pairs)
        ]


def _need(table: dict, key: str, where: str):
    if key not in table:
        raise ConfigError(f"{where}: missing key '{key}'")
    return table[key]


def _positive(value, key: str, where: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ConfigError(f"{where}: {key} must be a number > 0, got {value!r}") from None
    if not v > 0.0:
        raise ConfigError(f"{where}: {key} must be a number > 0, got {value!r}")
    return v


def _settings(raw, where: str) -> tuple[Setting, ...]:
    out = []
    for item in raw:
        if not isinstance(item, list) or len(item) != 2:
            raise ConfigError(
                f"{where}: settings must be [dt/t_crit, k_n factor] pairs, got {item!r}"
            )
        f = _positive(item[0], "dt/t_crit", where)
        if f >= 1.0:
            raise ConfigError(
                f"{where}: dt/t_crit must be in (0, 1) (1 = the stability limit), got {f}"
            )
        out.append(Setting(f, _positive(item[1], "k_n factor", where)))
    if not out:
        raise ConfigError(f"{where}: settings is empty")
    if len({s.name for s in out}) != len(out):
        raise ConfigError(f"{where}: settings repeat a [dt/t_crit, k_n factor] pair")
    return tuple(out)


def _seed_pairs(raw, n: int, where: str) -> tuple[tuple[int, int], ...]:
    pairs = [tuple(int(x) for x in p) for p in raw]
    if any(len(p) != 2 or min(p) <= 10000 for p in pairs):
        raise ConfigError(f"{where}: seed_pairs must be [seed_small, seed_large] primes > 10000")
    if not 1 <= n <= len(pairs):
        raise ConfigError(
            f"{where}: seeds must be 1..{len(pairs)} (the number of seed_pairs), got {n}"
        )
    return tuple(pairs[:n])


def load_study(name: str, path: Path = DEFAULT_CONFIG) -> Study:
    """The study `name` of the TOML file `path`, validated."""
    with open(path, "rb") as fh:
        doc = tomllib.load(fh)
    studies = doc.get("studies", {})
    if name not in studies:
        raise ConfigError(
            f"study '{name}' is not defined in {path} (defined: {', '.join(studies) or 'none'})"
        )
    t, where = studies[name], f"{path}: studies.{name}"
    unknown = sorted(set(t) - KEYS)
    if unknown:
        raise ConfigError(
            f"{where}: unknown key(s) {', '.join(unknown)} (allowed: {', '.join(sorted(KEYS))})"
        )
    cases = tuple(_need(t, "cases", where))
    bad = [c for c in cases if c not in CASES]
    if bad or not cases:
        raise ConfigError(f"{where}: cases must be a non-empty list of {CASES}, got {list(cases)}")
    cell = t.get("cell", "auto")
    frozen = dict(t.get("frozen", {}))
    return Study(
        name=name,
        preset=str(_need(t, "preset", where)),
        D=_positive(_need(t, "D", where), "D", where),
        revolutions=_positive(_need(t, "revolutions", where), "revolutions", where),
        cases=cases,
        settings=_settings(_need(t, "settings", where), where),
        seed_pairs=_seed_pairs(
            _need(doc, "seed_pairs", str(path)), int(_need(t, "seeds", where)), where
        ),
        cell=None if cell == "auto" else _positive(cell, "cell", where),
        frozen={c: str(frozen.get(c, "")) for c in cases},
        vars=_vars(t.get("vars", {}), where),
        ranks=_ranks(t.get("ranks", 1), where),
        keep_frames=_keep_frames(t.get("keep_frames", []), float(t["revolutions"]), where),
    )


def _ranks(raw, where: str) -> int:
    if isinstance(raw, bool) or not isinstance(raw, int) or raw < 1:
        raise ConfigError(f"{where}: ranks must be an integer >= 1 (MPI ranks), got {raw!r}")
    return raw


def _keep_frames(raw, revolutions: float, where: str) -> tuple[float, ...]:
    """Revolutions of the rotation whose particle frames the results keep, in [0, revolutions]."""
    ok = isinstance(raw, list) and all(
        isinstance(r, (int, float)) and not isinstance(r, bool) and 0.0 <= r <= revolutions
        for r in raw
    )
    if not ok:
        raise ConfigError(
            f"{where}: keep_frames must be a list of revolutions in [0, {revolutions:g}], "
            f"got {raw!r}"
        )
    return tuple(sorted(float(r) for r in raw))


def _vars(raw, where: str) -> dict[str, str]:
    """Further case variables: names the runner does not set, plain numbers or words as values
    (whether the case defines each name is checked against the frozen case files at run time)."""
    if not isinstance(raw, dict):
        raise ConfigError(f"{where}: vars must be a table NAME = value, got {raw!r}")
    out = {}
    for name, value in raw.items():
        if name in RUNNER_VARS:
            raise ConfigError(
                f"{where}: vars.{name}: set by the runner (from preset, D, revolutions, "
                "settings, seeds); allowed are the cases' other variables"
            )
        if isinstance(value, bool) or not isinstance(value, (int, float, str)) or not str(value):
            raise ConfigError(f"{where}: vars.{name} must be a number or a word, got {value!r}")
        out[name] = repr(value) if isinstance(value, float) else str(value)
    return out
