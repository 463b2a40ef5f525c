"""Readers: dump custom (one/many frames, gzip), dump local of pair/gran/local, .vtu, logs;
documented errors for truncated and malformed files."""

from __future__ import annotations

import gzip
import warnings
from pathlib import Path

import numpy as np
import pytest

from drumpost.dumpio import iter_text_frames, read_text_frames
from drumpost.errors import DumpFormatError, MissingColumnError, TruncatedFrameWarning
from drumpost.pairs import PairLayout, iter_pair_frames
from drumpost.particles import iter_particle_frames, read_vtu_particles
from drumpost.runinfo import TimeAxis, parse_log

HEADER = """ITEM: TIMESTEP
{step}
ITEM: NUMBER OF ATOMS
{n}
ITEM: BOX BOUNDS ff ff ff
-0.3 0.3
-0.0075 0.0075
-0.3 0.3
ITEM: ATOMS id type radius x y z vx vy vz c_nbridge
"""


def frame_text(step: int, rows) -> str:
    return HEADER.format(step=step, n=len(rows)) + "".join(
        " ".join(str(v) for v in r) + "\n" for r in rows
    )


ROWS = [
    [1, 1, 0.002, 0.1, 0.0, -0.1, 0.0, 0.0, 0.0, 2],
    [2, 2, 0.001, -0.1, 0.001, -0.12, 0.01, 0.0, -0.01, 0],
    [3, 2, 0.001, -0.05, -0.001, -0.2, 0.0, 0.0, 0.0, 1],
]


def three_frames() -> str:
    return frame_text(0, ROWS) + frame_text(1000, ROWS) + frame_text(2000, ROWS[:2])


def test_multi_frame_text_and_gzip_read_the_same(tmp_path: Path):
    p = tmp_path / "particles.dump"
    p.write_text(three_frames())
    g = tmp_path / "particles.dump.gz"
    with gzip.open(g, "wt") as fh:
        fh.write(three_frames())
    for path in (p, g):
        frames = list(iter_particle_frames([path]))
        assert [f.step for f in frames] == [0, 1000, 2000]
        assert [f.n for f in frames] == [3, 3, 2]
        f = frames[0]
        np.testing.assert_array_equal(f.ids, [1, 2, 3])
        np.testing.assert_array_equal(f.types, [1, 2, 2])
        np.testing.assert_allclose(f.radius, [0.002, 0.001, 0.001])
        np.testing.assert_allclose(f.pos[1], [-0.1, 0.001, -0.12])
        np.testing.assert_allclose(f.vel[1], [0.01, 0.0, -0.01])
        np.testing.assert_allclose(f.extra["c_nbridge"], [2, 0, 1])


def test_columns_found_by_name_not_position(tmp_path: Path):
    p = tmp_path / "p.txt"
    p.write_text(
        "ITEM: TIMESTEP\n5\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n"
        "-1 1\n-1 1\n-1 1\nITEM: ATOMS z x diameter type y id\n0.3 0.1 0.004 2 0.2 7\n"
    )
    f = next(iter_particle_frames([p]))
    np.testing.assert_allclose(f.pos[0], [0.1, 0.2, 0.3])
    assert f.radius[0] == pytest.approx(0.002) and f.ids[0] == 7 and f.types[0] == 2


def test_scaled_coordinates_use_the_box(tmp_path: Path):
    p = tmp_path / "p.txt"
    p.write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n"
        "-0.2 0.2\n0 0.01\n-0.4 0\nITEM: ATOMS id xs ys zs\n1 0.25 0.5 1.0\n"
    )
    f = next(iter_particle_frames([p]))
    np.testing.assert_allclose(f.pos[0], [-0.1, 0.005, 0.0])


def test_truncated_last_frame_warns_and_keeps_complete_frames(tmp_path: Path):
    text = three_frames()
    cases = {
        "missing_lines": text.rsplit("\n", 2)[0] + "\n",  # last frame: 1 of 2 lines
        "cut_mid_line": text[: text.rstrip("\n").rfind(" ")],  # last value missing
        "cut_in_header": text[: text.rfind("ITEM: BOX BOUNDS") + 20],
    }
    for name, body in cases.items():
        p = tmp_path / f"{name}.dump"
        p.write_text(body)
        with pytest.warns(TruncatedFrameWarning, match=str(p)):
            frames = read_text_frames(p)
        assert [f.step for f in frames] == [0, 1000], name


def test_garbage_value_reports_file_and_line(tmp_path: Path):
    lines = three_frames().splitlines(keepends=True)
    # frame 1: header lines 1-9, body 10-12; frame 2 header 13-21, body 22-24; corrupt line 23
    assert lines[12] == "ITEM: TIMESTEP\n" and lines[21].startswith("1 1 ")
    lines[22] = lines[22].replace("0.001", "0.0x1", 1)
    p = tmp_path / "bad.dump"
    p.write_text("".join(lines))
    with pytest.raises(DumpFormatError) as ei:
        read_text_frames(p)
    assert ei.value.path == str(p) and ei.value.line == 23
    assert "0.0x1" in str(ei.value) and f"{p}:23:" in str(ei.value)


def test_wrong_number_of_values_reports_line(tmp_path: Path):
    lines = three_frames().splitlines(keepends=True)
    lines[10] = "2 2 0.001 -0.1 0.001\n"  # second body line of frame 1 -> 5 of 10 values
    p = tmp_path / "short.dump"
    p.write_text("".join(lines))
    with pytest.raises(DumpFormatError) as ei:
        read_text_frames(p)
    assert ei.value.line == 11 and "5 values" in str(ei.value) and "10 columns" in str(ei.value)


def test_not_a_dump_and_bad_header(tmp_path: Path):
    p = tmp_path / "x.dump"
    p.write_text("hello\n")
    with pytest.raises(DumpFormatError, match=r"x\.dump:1: expected 'ITEM: TIMESTEP'"):
        read_text_frames(p)
    p.write_text("ITEM: TIMESTEP\nabc\n")
    with pytest.raises(DumpFormatError, match=r":2: expected an integer \(timestep\)"):
        read_text_frames(p)
    p.write_text("ITEM: TIMESTEP\n1\nITEM: WHATEVER\n")
    with pytest.raises(DumpFormatError, match=r":3: unknown header item"):
        read_text_frames(p)


def test_missing_columns_name_file_and_header_line(tmp_path: Path):
    p = tmp_path / "nox.dump"
    p.write_text(
        "ITEM: TIMESTEP\n0\nITEM: NUMBER OF ATOMS\n1\nITEM: BOX BOUNDS ff ff ff\n"
        "-1 1\n-1 1\n-1 1\nITEM: ATOMS id type y z\n1 1 0 0\n"
    )
    with pytest.raises(MissingColumnError, match=r"nox\.dump:9: .*'x y z'"):
        list(iter_particle_frames([p]))


# --------------------------------------------------------------------------- pair dumps
def pair_dump_text(step: int, rows) -> str:
    cols = " ".join(f"c_pgl[{k}]" for k in range(1, len(rows[0]) + 1))
    head = (
        f"ITEM: TIMESTEP\n{step}\nITEM: NUMBER OF ENTRIES\n{len(rows)}\n"
        "ITEM: BOX BOUNDS ff ff ff\n-0.3 0.3\n-0.0075 0.0075\n-0.3 0.3\n"
        f"ITEM: ENTRIES {cols}\n"
    )
    return head + "".join(" ".join(repr(float(v)) for v in r) + "\n" for r in rows)


def test_pair_dump_columns_follow_compute_order(tmp_path: Path):
    # the cases' compute: pos id force force_normal force_tangential delta = 6+3+3+3+3+1 = 19
    row = list(range(1, 20))
    p = tmp_path / "pairs_0.dump"
    p.write_text(pair_dump_text(0, [row]))
    f = next(iter_pair_frames([p]))
    expect = {
        "x1": 1,
        "z2": 6,
        "id1": 7,
        "id2": 8,
        "periodic": 9,
        "fx": 10,
        "fz": 12,
        "fnx": 13,
        "ftz": 18,
        "delta": 19,
    }
    for k, v in expect.items():
        assert f.values[k][0] == v, k
    # keyword order on the command line does not matter (LIGGGHTS fixed order)
    g = next(
        iter_pair_frames([p], PairLayout.parse("delta force_tangential force_normal force id pos"))
    )
    assert g.values["delta"][0] == 19 and g.values["x1"][0] == 1


def test_pair_layout_from_the_cases_print_line_when_commands_are_not_echoed(tmp_path: Path):
    # a log written with -echo none has no compute line; the cases print the keywords
    # (cases/include/system.in): a wet layout of 26 values (6 + 3 + 3 + 3 + 3 + 8 history)
    log = tmp_path / "log.liggghts"
    log.write_text(
        "drum: pair dump layout: compute pgl keywords "
        "pos id force force_normal force_tangential history\n"
    )
    rows = [list(range(1, 27))]
    p = tmp_path / "pairs_0.dump"
    p.write_text(pair_dump_text(0, rows))
    f = next(iter_pair_frames([p], None, parse_log(log).pair_computes))
    assert [f.values[f"hist{k}"][0] for k in range(1, 9)] == list(range(19, 27))
    assert f.values["ftx"][0] == 16


def test_pair_layout_from_log_and_history(tmp_path: Path):
    log = tmp_path / "log.liggghts"
    log.write_text("compute pgl all pair/gran/local pos id force history delta\n")
    rows = [list(range(1, 20))]  # 6 + 3 + 3 + history + 1 = 19 -> 6 history values
    p = tmp_path / "pairs_0.dump"
    p.write_text(pair_dump_text(0, rows))
    info = parse_log(log)
    f = next(iter_pair_frames([p], None, info.pair_computes))
    assert [f.values[f"hist{k}"][0] for k in range(1, 7)] == [13, 14, 15, 16, 17, 18]
    assert f.values["delta"][0] == 19
    lay = PairLayout.parse("pos id force history delta", "a,b,c,d,e,F_bridge")
    f = next(iter_pair_frames([p], lay))
    assert f.values["F_bridge"][0] == 18


def test_pair_layout_mismatch_is_explained(tmp_path: Path):
    p = tmp_path / "pairs_0.dump"
    p.write_text(pair_dump_text(0, [list(range(1, 20))]))
    with pytest.raises(DumpFormatError, match="--pair-layout"):
        next(iter_pair_frames([p], PairLayout.parse("pos vel id force")))
    with pytest.raises(Exception, match="unknown compute pair/gran/local keyword"):
        PairLayout.parse("pos forces")


# --------------------------------------------------------------------------- vtu and logs
def test_vtu_particles_via_meshio(tmp_path: Path):
    import meshio

    pts = np.array([[0.1, 0.0, -0.1], [-0.1, 0.001, -0.12]])
    mesh = meshio.Mesh(
        pts,
        [("vertex", np.array([[0], [1]]))],
        point_data={
            "id": np.array([1.0, 2.0]),
            "type": np.array([1.0, 2.0]),
            "radius": np.array([0.002, 0.001]),
            "v": np.array([[0, 0, 1.0], [0, 2.0, 0]]),
        },
    )
    p = tmp_path / "particles_4000.vtu"
    meshio.write(p, mesh)
    f = read_vtu_particles(p)
    assert f.step == 4000
    np.testing.assert_allclose(f.pos, pts)
    np.testing.assert_allclose(f.radius, [0.002, 0.001])
    np.testing.assert_array_equal(f.types, [1, 2])
    np.testing.assert_allclose(f.vel[:, 2], [1.0, 0.0])
    bad = tmp_path / "particles_1.vtk"
    bad.write_text("# vtk DataFile Version 5.1\n")
    with pytest.raises(DumpFormatError, match="legacy .vtk"):
        list(iter_particle_frames([bad]))


def test_log_time_step_rotation_and_thermo(tmp_path: Path):
    log = tmp_path / "log.liggghts"
    log.write_text("""timestep ${dt}
timestep 0.0002
fix rotate all move/mesh mesh drum rotate origin 0. 0. 0. axis 0. 1. 0. period ${period}
fix rotate all move/mesh mesh drum rotate origin 0. 0. 0. axis 0. 1. 0. period 60
Step Time v_revs Atoms
       0            0            0       10
    5000            1  0.016666667       10
Loop time of 1.0 on 1 procs
Step Time v_revs Atoms
    5000            1  0.016666667       10
   10000            2  0.033333333       10
Loop time of 1.0 on 1 procs
""")
    info = parse_log(log)
    assert info.timestep == 0.0002 and info.rpm == pytest.approx(1.0)
    np.testing.assert_array_equal(info.thermo["Step"], [0, 5000, 10000])
    ta = TimeAxis.build(None, None, 0, info)
    assert ta.time(7500) == pytest.approx(1.5)  # thermo Time interpolated
    assert ta.revolutions(7500, 1.5) == pytest.approx(0.025)
    ta2 = TimeAxis.build(0.001, 2.0, 1000, parse_log(None))
    assert ta2.time(4000) == pytest.approx(4.0)
    assert ta2.revolutions(4000, 4.0) == pytest.approx((4.0 - 1.0) * 2.0 / 60.0)
    assert TimeAxis().time(10) is None and TimeAxis().revolutions(10, None) is None


def test_empty_frame_and_no_trailing_newline(tmp_path: Path):
    p = tmp_path / "e.dump"
    p.write_text(frame_text(0, []) + frame_text(10, ROWS).rstrip("\n"))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        frames = read_text_frames(p)
    assert [f.n for f in frames] == [0, 3]
    assert list(iter_text_frames(p, want=lambda s: s == 10))[0].step == 10


def test_thermo_after_reset_timestep_uses_the_last_chain(tmp_path: Path):
    # settling run (steps 0..2000) then reset_timestep 0 and the rotation (steps 0..4000)
    log = tmp_path / "log.liggghts"
    log.write_text("""Step Time revs
0 0 0
2000 0.2 0.5
Loop time of 1
Step Time revs
0 0 0
2000 1.0 0.01
Loop time of 1
Step Time revs
2000 1.0 0.01
4000 2.0 0.02
Loop time of 1
""")
    info = parse_log(log)
    np.testing.assert_array_equal(info.thermo["Step"], [0, 2000, 4000])
    np.testing.assert_array_equal(info.thermo["revs"], [0, 0.01, 0.02])
    ta = TimeAxis.build(None, None, 0, info)
    assert ta.time(1000) == pytest.approx(0.5) and ta.revolutions(3000, None) == pytest.approx(
        0.015
    )


def test_needed_columns_only_still_report_bad_values(tmp_path: Path):
    lines = three_frames().splitlines(keepends=True)
    lines[10] = lines[10].replace("-0.1", "nonsense", 1)  # x of particle 2, frame 1, line 11
    p = tmp_path / "bad.dump"
    p.write_text("".join(lines))
    with pytest.raises(DumpFormatError) as ei:
        list(iter_particle_frames([p], columns=("id", "type", "radius", "x", "y", "z")))
    assert ei.value.line == 11 and "nonsense" in str(ei.value)
    # parsing a subset returns the same numbers as parsing everything
    good = tmp_path / "good.dump"
    good.write_text(three_frames())
    full = list(iter_particle_frames([good]))
    part = list(iter_particle_frames([good], columns=("radius", "x", "y", "z")))
    for a, b in zip(full, part):
        np.testing.assert_array_equal(a.pos, b.pos)
        np.testing.assert_array_equal(a.radius, b.radius)
        assert b.types is None and "c_nbridge" not in b.extra


def test_command_line_dt_and_rpm_win_over_thermo(tmp_path: Path):
    log = tmp_path / "log.liggghts"
    log.write_text("timestep 0.001\nStep Time revs\n0 0 0\n1000 1 0.5\nLoop time of 1\n")
    info = parse_log(log)
    assert TimeAxis.build(None, None, 0, info).revolutions(500, 0.5) == pytest.approx(0.25)
    ta = TimeAxis.build(0.002, 6.0, 0, info)
    assert ta.time(500) == pytest.approx(1.0)
    assert ta.revolutions(500, 1.0) == pytest.approx(0.1)
