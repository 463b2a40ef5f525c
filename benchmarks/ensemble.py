#!/usr/bin/env python3
"""Ensembles of drum runs: members = case (dry|wet) x setting (dt/t_crit, k_n factor) x insertion
seed.

Studies are defined in benchmarks/ensemble_studies.toml. Each member is one run of
cases/drum_{dry,wet}.in from a FROZEN copy of the case files and the binary (so that changes on
main do not alter a running study), one at a time; a finished member (its result files present
and complete) is never rerun, an interrupted one resumes from its newest checkpoint (or starts
again cleanly when it has none). Per member a small result goes to
benchmarks/results/ensemble/<study>/<member>/ (S.csv, thermo.csv, member.json), the run folder
to runs/ensemble/<study>/<member>/ (dumps; not committed), progress lines to
runs/ensemble/<study>/ensemble.log. After every member the per-setting aggregates (mean S(t) ±
SE, errors against the reference setting) are rewritten, with a table and a figure.

    ensemble.py freeze 1a2b3c4                 # frozen case tree + binary for that commit
    nohup .venv/bin/python benchmarks/ensemble.py run dtkn60 --case dry \\
        > runs/ensemble/dtkn60.nohup 2>&1 &    # start or resume (same command)
    ensemble.py status dtkn60                  # members finished, CPU times
    ensemble.py report dtkn60 --markdown       # aggregates, figure, table
    ensemble.py findings dtkn60                # the paper's findings, dry vs wet ensembles
    ensemble.py trend findings40 dtkn60        # the findings against drum size
    ensemble.py compare findings60 fill60      # two ensembles of one drum, B - A
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))

from ensemblekit import compare, findings, plots, report, trend  # noqa: E402
from ensemblekit.config import (  # noqa: E402
    DEFAULT_CONFIG,
    REPO,
    ConfigError,
    Setting,
    Study,
    load_study,
)
from ensemblekit.member import case_setting, command, read_result, sha256, summary  # noqa: E402
from ensemblekit.runner import (  # noqa: E402
    Log,
    Paths,
    StudyError,
    acquire_lock,
    eta,
    resolve_frozen,  # noqa: E402
    run_study,
)


def _paths(a, study: Study) -> Paths:
    return Paths(runs=(a.runs / study.name).resolve(), results=(a.results / study.name).resolve())


def write_reports(
    study: Study, paths: Paths, figures: Path | None, cases: list[str] | None = None
) -> None:
    """Aggregates, table and figure of each case (default: every case) with finished members;
    the figure (errors against cost) only for a study of several settings."""
    paths.results.mkdir(parents=True, exist_ok=True)
    for case in cases or study.cases:
        sums = report.write_aggregates(study, paths.results, case)
        if not sums:
            continue
        complete = all(s.row["members"] == len(study.seed_pairs) for s in sums) and len(
            sums
        ) == len(study.settings)
        text = (
            f"{study.name}, {case}: {report.choice(sums, complete)}\n\n"
            + report.markdown_table(sums)
            + "\n\n"
            + report.caption(sums, study)
            + "\n"
        )
        (paths.results / f"{case}_table.md").write_text(text)
        report.dump_json(sums, paths.results / f"{case}_settings.json")
        if figures is not None and len(study.settings) > 1:  # error against cost of settings
            figures.mkdir(parents=True, exist_ok=True)
            plots.figure(
                sums,
                figures / f"ensemble_{study.name}_{case}.png",
                f"{study.name} {case}: D = {1000 * study.D:g} mm, "
                f"{study.revolutions:g} revolutions, ensemble mean S(t)",
            )


def cmd_run(a) -> int:
    study = load_study(a.study, a.config)
    if a.case and a.case not in study.cases:
        raise ConfigError(f"--case {a.case}: study {study.name} has cases {list(study.cases)}")
    paths = _paths(a, study)
    members = study.members(a.case)
    if a.dry_run:
        frozen_by = {
            c: resolve_frozen(study, c, a.frozen_root, a.binary, a.casedir)
            for c in dict.fromkeys(m.case for m in members)
        }
        for m in members:
            done = read_result(paths.resdir(m))
            state = "pending" if done is None else done["status"]
            steps_per_tc, kn_seed = case_setting(m, study, frozen_by[m.case])
            print(f"{m.name:24s} {state:9s} steps_per_tc {steps_per_tc:.4f} kn_seed {kn_seed:g}")
        frozen = frozen_by[members[0].case]
        print(
            "command of the first member:",
            " ".join(command(members[0], study, frozen, paths.rundir(members[0]), a.nice)),
        )
        return 0
    paths.runs.mkdir(parents=True, exist_ok=True)
    cases = sorted({m.case for m in members})
    locks = acquire_lock(paths.runs, cases)
    log = Log(paths.runs / "ensemble.log")
    cache: dict = {}

    def frozen_of(case: str):
        if case not in cache:
            cache[case] = resolve_frozen(study, case, a.frozen_root, a.binary, a.casedir)
        return cache[case]

    figures = None if a.figures == "none" else Path(a.figures)

    def stop(signum, frame):
        raise StudyError(
            f"runner stopped by signal {signum} (the running member ends with it and "
            "continues from its newest checkpoint on resume: rerun the same command)"
        )

    signal.signal(signal.SIGTERM, stop)
    signal.signal(signal.SIGINT, stop)
    try:
        if a.max_members:
            pending = [m for m in members if read_result(paths.resdir(m)) is None]
            members = [m for m in members if m not in pending[a.max_members :]]
        run_study(
            study,
            members,
            frozen_of,
            paths,
            a.nice,
            log,
            lambda: write_reports(study, paths, figures, cases),
            a.tick,
        )
        log(f"study {study.name}: runner finished")
    except (StudyError, ConfigError) as e:
        log(f"ERROR: {e}")
        return 1
    finally:
        for lock in locks:
            lock.unlink(missing_ok=True)
    return 0


def cmd_status(a) -> int:
    study = load_study(a.study, a.config)
    paths = _paths(a, study)
    n_done = 0
    for m in study.members(a.case):
        r = read_result(paths.resdir(m))
        if r is None:
            print(f"{m.name:24s} pending")
            continue
        n_done += 1
        print(f"{m.name:24s} {summary(r)}")
    print(
        f"{n_done}/{len(study.members(a.case))} finished, ETA {eta(study.members(a.case), paths)}"
    )
    return 0


def cmd_report(a) -> int:
    study = load_study(a.study, a.config)
    paths = _paths(a, study)
    write_reports(study, paths, None if a.figures == "none" else Path(a.figures))
    if a.markdown:
        for case in study.cases:
            p = paths.results / f"{case}_table.md"
            if p.exists():
                print(p.read_text())
    return 0


def cmd_findings(a) -> int:
    """The paper's findings (drumpost report) on the dry and wet ensembles of one setting."""
    study = load_study(a.study, a.config)
    paths = _paths(a, study)
    setting = study.reference if a.setting is None else Setting(*a.setting)
    if setting not in study.settings:
        raise StudyError(
            f"--setting {setting.fraction:g} {setting.kn_factor:g} is not a setting of "
            f"{study.name} (settings: {', '.join(s.name for s in study.settings)})"
        )
    if a.min_members < 1:
        raise StudyError(f"--min-members must be >= 1, got {a.min_members}")
    try:
        dest = findings.run(study, setting, paths.results, paths.runs, a.min_members)
    except ValueError as e:
        raise StudyError(str(e)) from None
    print(f"findings of {study.name} {setting.name}: {dest}")
    return 0


def cmd_trend(a) -> int:
    """The paper's measures against drum size, and whether they extrapolate to 500 mm."""
    out = a.out if a.out is not None else a.results / "trend"
    fig = None if a.figure == "none" else Path(a.figure)
    try:
        doc = trend.run(a.inputs, a.config, a.results, out, fig)
    except trend.TrendError as e:
        raise StudyError(str(e)) from None
    for case, v in doc["extrapolation"].items():
        print(f"{case}: {v['sentence']}")
    print(f"trend of {len(doc['rows'])} rows: {out / 'trend.csv'}, {out / 'trend.json'}")
    if fig is not None:
        print(f"figure: {fig}")
    return 0


def cmd_compare(a) -> int:
    """Two ensembles of one drum: every measure of both, B - A with its 95 % interval."""
    name = f"compare_{a.a}_vs_{a.b}.png".replace(":", "-")
    fig = None if a.figure == "none" else Path(a.figure or REPO / "docs" / "figures" / name)
    try:
        doc = compare.run(a.a, a.b, a.config, a.results, fig)
    except trend.TrendError as e:
        raise StudyError(str(e)) from None
    print(compare.markdown(doc))
    print(f"\n{doc['json']}" + (f", figure {fig}" if fig is not None else ""))
    return 0


def cmd_freeze(a) -> int:
    """Frozen case tree <root>/study-<sha> (git worktree, detached) and
    <root>/bin/liggghts-<sha>."""
    short = subprocess.run(
        ["git", "-C", str(REPO), "rev-parse", "--short=7", a.sha],
        check=True,
        capture_output=True,
        text=True,
    ).stdout.strip()
    tree, binary = a.frozen_root / f"study-{short}", a.frozen_root / "bin" / f"liggghts-{short}"
    if not tree.exists():
        subprocess.run(
            ["git", "-C", str(REPO), "worktree", "add", "--detach", str(tree), short], check=True
        )
    if binary.exists():
        print(f"{binary} exists (sha256 {sha256(binary)}); not replaced")
    else:
        if not a.binary.is_file():
            raise StudyError(f"--binary {a.binary} not found")
        binary.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(a.binary, binary)
        os.chmod(binary, 0o555)
    print(
        f"frozen commit {short}: cases {tree / 'cases'}, binary {binary} (sha256 {sha256(binary)})"
    )
    print(f'set frozen.<case> = "{short}" in the study\'s config to use it')
    return 0


def _add_member_commands(sub) -> None:
    """run, status, report: a study and optionally one case."""
    for name, fn, hlp in (
        ("run", cmd_run, "run (or resume) the unfinished members of a study"),
        ("status", cmd_status, "list the members: finished (CPU time, S) or pending"),
        ("report", cmd_report, "rewrite the aggregates, table and figure"),
    ):
        p = sub.add_parser(name, help=hlp)
        p.add_argument("study", help="study name in the config")
        p.add_argument("--case", choices=("dry", "wet"), default=None, help="only this case")
        p.set_defaults(func=fn)
        if name in ("run", "report"):
            p.add_argument(
                "--figures",
                default=str(REPO / "docs" / "figures"),
                help="folder of the figure ensemble_<study>_<case>.png (a study of several "
                "settings), or 'none'",
            )
        if name == "report":
            p.add_argument("--markdown", action="store_true", help="print the tables")
        if name == "run":
            _add_run_options(p)


def _add_run_options(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--nice", type=int, default=5, help="niceness of the LIGGGHTS runs (0 = no nice)"
    )
    p.add_argument(
        "--binary",
        type=Path,
        default=None,
        help="LIGGGHTS binary instead of the frozen one (with --casedir; tests)",
    )
    p.add_argument(
        "--casedir", type=Path, default=None, help="case folder instead of the frozen one"
    )
    p.add_argument(
        "--dry-run", action="store_true", help="list the members and the first command only"
    )
    p.add_argument("--max-members", type=int, default=0, help="run at most N members now (0 = all)")
    p.add_argument(
        "--tick", type=float, default=60.0, help="seconds between progress lines of a member"
    )


def _add_findings(sub) -> None:
    p = sub.add_parser("findings", help=cmd_findings.__doc__)
    p.add_argument("study", help="study name in the config")
    p.add_argument(
        "--setting",
        type=float,
        nargs=2,
        metavar=("DT_OVER_TCRIT", "KN_FACTOR"),
        default=None,
        help="the setting (default: the study's reference)",
    )
    p.add_argument(
        "--min-members",
        type=int,
        default=2,
        help="finished members needed per case (>= 1; one member: the SE of its time average)",
    )
    p.set_defaults(func=cmd_findings)


def _add_trend(sub) -> None:
    p = sub.add_parser(
        "trend",
        help="the findings against drum size",
        description=trend.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    p.add_argument(
        "inputs",
        nargs="+",
        metavar="STUDY[:SETTING]",
        help="studies with findings (`ensemble.py findings`); SETTING a setting name such as "
        "f0.1_k1 (default: the study's first setting)",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder of trend.csv / trend.json (default RESULTS/trend)",
    )
    p.add_argument(
        "--figure",
        default=str(REPO / "docs" / "figures" / "scale_trend.png"),
        help="the figure, or 'none'",
    )
    p.set_defaults(func=cmd_trend)


def _add_compare(sub) -> None:
    p = sub.add_parser(
        "compare",
        help="two ensembles of the same drum that differ in one choice",
        description=compare.__doc__,
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    for side in ("a", "b"):
        p.add_argument(
            side, metavar=f"STUDY_{side.upper()}[:SETTING]", help="a study with findings"
        )
    p.add_argument(
        "--figure",
        default=None,
        help="the figure (default docs/figures/compare_<A>_vs_<B>.png), or 'none'",
    )
    p.set_defaults(func=cmd_compare)


def _add_freeze(sub) -> None:
    p = sub.add_parser("freeze", help=cmd_freeze.__doc__)
    p.add_argument("sha", help="commit of the case files (main's commit the binary was built from)")
    p.add_argument(
        "--binary",
        type=Path,
        default=Path(os.environ.get("LIGGGHTS_BIN", REPO / "build" / "liggghts")),
        help="binary to copy (default $LIGGGHTS_BIN, else build/liggghts)",
    )
    p.set_defaults(func=cmd_freeze)


def parser() -> argparse.ArgumentParser:
    ap = argparse.ArgumentParser(
        description=__doc__.split("\n")[0],
        epilog=__doc__.split("\n", 2)[2],
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    ap.add_argument("--config", type=Path, default=DEFAULT_CONFIG, help="study definitions (TOML)")
    ap.add_argument(
        "--runs", type=Path, default=REPO / "runs" / "ensemble", help="parent of the run folders"
    )
    ap.add_argument(
        "--results",
        type=Path,
        default=REPO / "benchmarks" / "results" / "ensemble",
        help="parent of the result folders",
    )
    ap.add_argument(
        "--frozen-root",
        type=Path,
        default=REPO.parent / "frozen",
        help="frozen case trees (study-<sha>/) and binaries (bin/liggghts-<sha>)",
    )
    sub = ap.add_subparsers(dest="cmd", required=True)
    _add_member_commands(sub)
    _add_findings(sub)
    _add_trend(sub)
    _add_compare(sub)
    _add_freeze(sub)
    return ap


def main(argv: list[str] | None = None) -> int:
    a = parser().parse_args(argv)
    try:
        return a.func(a)
    except (StudyError, ConfigError) as e:
        print(f"ensemble.py: error: {e}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())
