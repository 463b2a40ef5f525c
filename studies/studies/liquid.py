"""Where the liquid sits at the end of a study's wet members (liquid migration on).

`drumpost liquid` over the finished wet members of one setting (their last particle frames, with
the columns f_liquidFilm f_liquidInBridges: vars liquid_migration = 1, dump_liquid = 1): film and
held liquid over the particle volume per species and radial ring, the ensemble mean with its
95 % interval, and the whole bed's per species at every frame (the drift over time;
docs/postprocessing.md, "Where the liquid sits"). Kept in studies/results/<study>/liquid_<setting>/:
liquid.csv, liquid_series.csv, liquid.png, command.txt.
"""

from __future__ import annotations

import shlex
import tempfile
from pathlib import Path

from drumpost.atomic import write_text_atomic

from .config import REPO, Setting, Study
from .findings import finished_runs

KEEP = ("liquid.csv", "liquid_series.csv", "liquid.png")


def out_dir(results: Path, setting: Setting) -> Path:
    return results / f"liquid_{setting.name}"


def run(study: Study, setting: Setting, results: Path, runs: Path, rings: int = 5) -> Path:
    """drumpost liquid over the finished wet members; returns the folder of the kept files."""
    from drumpost._cli import main as drumpost_main

    if "wet" not in study.cases:
        raise ValueError(f"{study.name} has no wet case: liquid needs wet members")
    folders = finished_runs(study, setting, "wet", results, runs)
    if not folders:
        raise ValueError(f"{study.name} {setting.name}: no finished wet member with its run folder")
    argv = ["liquid", *map(str, folders), "--rings", str(rings), "--no-progress"]
    command = shlex.join(["drumpost", *argv]).replace(f"{REPO}/", "")
    dest = out_dir(results, setting)
    with tempfile.TemporaryDirectory() as tmp:
        files = {name: Path(tmp) / name for name in KEEP}
        status = drumpost_main([*argv, "--csv", str(files["liquid.csv"]), "--series",
                                str(files["liquid_series.csv"]), "--plot",
                                str(files["liquid.png"])])  # fmt: skip
        if status != 0:
            raise ValueError(f"drumpost liquid: exit status {status} (its message above)")
        dest.mkdir(parents=True, exist_ok=True)
        for name, path in files.items():
            path.replace(dest / name)
    write_text_atomic(dest / "command.txt", command + "\n")
    return dest
