"""``studies liquid``: where the liquid sits at the end of the wet members of one setting."""

from __future__ import annotations

import argparse

from .. import liquid
from ..config import load_study
from ..runner import StudyError
from . import _common as c

NAME = "liquid"
HELP = "film and held liquid per species and radial ring (drumpost liquid) of the wet members"
DESCRIPTION = liquid.__doc__


def add_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("study", help="study name in the config")
    p.add_argument("--rings", type=int, default=5, help="radial rings of equal width (default 5)")


def run(a: argparse.Namespace) -> int:
    study = load_study(a.study, a.config)
    paths = c.paths(a, study)
    try:
        dest = liquid.run(study, study.reference, paths.results, paths.runs, a.rings)
    except ValueError as e:
        raise StudyError(str(e)) from None
    print(f"liquid of {study.name} {study.reference.name}: {dest}")
    return 0
