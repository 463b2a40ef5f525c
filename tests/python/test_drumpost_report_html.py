"""The report as a reader sees it: contents and links in summary.html, figures whose labels are
true (tracked species, distinct frames), drawn where they belong (cells inside the drum, titles
inside the figure), and the random-mix floor on the S plot."""

from __future__ import annotations

import re

import numpy as np
from drumpost_testdata import bed_points, mix_fraction, write_particles
from matplotlib.backends.backend_agg import FigureCanvasAgg
from test_drumpost_cli import make_run

from drumpost.cli import main
from drumpost.geometry import DrumGeometry
from drumpost.particles import ParticleFrame
from drumpost.plots import composition_figure, segregation_figure, snapshot_grid_figure
from drumpost.segregation import segregation_of_frame
from drumpost.species import SpeciesSpec


def test_summary_html_has_contents_csv_links_and_rendered_code(tmp_path):
    dry = make_run(tmp_path / "runs" / "dry", 6, 0.5, 7)
    out = tmp_path / "rep"
    assert main(["report", str(dry), "-o", str(out), "--no-progress"]) == 0
    page = (out / "summary.html").read_text()
    ids = set(re.findall(r'<h2 id="([^"]+)">', page))
    links = re.findall(r'<li><a href="#([^"]+)">', page)
    assert links and set(links) <= ids and "contents" in ids
    for csv in out.glob("*.csv"):
        assert f'<a href="{csv.name}">{csv.name}</a>' in page, csv.name
    assert "`" not in re.sub(r"<[^>]+>", "", page)  # every `code` span rendered
    assert "<code>" in page


def test_snapshot_labels_of_distinct_frames_differ(tmp_path):
    # frames 0.02 s apart: one decimal would label two of them "t = 0.0 s"
    rng = np.random.default_rng(8)
    pos = bed_points(400, rng, radius=0.02, margin=0.0021)
    r, t = mix_fraction(pos, 0.5, rng)
    run = tmp_path / "r"
    run.mkdir()
    for k in range(4):
        write_particles(run / f"particles_{k * 100}.dump", [(k * 100, pos, r, t)])
    out = tmp_path / "rep"
    assert (
        main(
            [
                "report",
                str(run),
                "-o",
                str(out),
                "--dt",
                "2e-4",
                "--rpm",
                "1",
                "--radius",
                "0.02",
                "--cell",
                "auto",
                "--no-progress",
            ]
        )
        == 0
    )
    md = (out / "summary.md").read_text()
    caps = re.findall(r"^### r, (t = .*)$", md, re.M)
    assert caps == [
        "t = 0.00 s (0.0000 rev)",
        "t = 0.02 s (0.0003 rev)",
        "t = 0.04 s (0.0007 rev)",
        "t = 0.06 s (0.0010 rev)",
    ]


def _frame(n=600, seed=9):
    rng = np.random.default_rng(seed)
    pos = bed_points(n, rng, radius=0.02, margin=0.0021)
    return ParticleFrame(step=0, pos=pos, radius=np.where(pos[:, 0] > 0, 0.002, 0.001))


def test_composition_cells_are_clipped_to_the_drum_and_the_colour_bar_names_the_species():
    fr, geo = _frame(), DrumGeometry(radius=0.02)
    sp = SpeciesSpec(tracked="small")
    fig = composition_figure(
        segregation_of_frame(fr, sp, geo, 0.008), geo, tracked=sp.tracked_label()
    )
    FigureCanvasAgg(fig).draw()
    ax, cax = fig.axes
    assert cax.get_ylabel() == "a_i: volume fraction of the small particles per cell"
    im = ax.images[0]
    # cells of 8 mm on a 20 mm drum stick out of the circle unless the image is clipped to it
    ext = im.get_extent()
    assert min(ext[0], ext[2]) < -20 or max(ext[1], ext[3]) > 20
    clip = im.get_clip_path().get_fully_transformed_path().get_extents()
    disc = ax.transData.transform([[-20, -20], [20, 20]])
    np.testing.assert_allclose([clip.x0, clip.y0, clip.x1, clip.y1], disc.ravel(), atol=1.0)


def test_snapshot_titles_stay_inside_the_figure_and_clear_the_row_above():
    fr, geo = _frame(), DrumGeometry(radius=0.02)
    title = "drum_wet_demo_long_label\nt = 120.0 s (0.99 rev)\nS = 0.123"
    fig = snapshot_grid_figure([[(fr, title)] * 4] * 2, SpeciesSpec(), [geo, geo])
    canvas = FigureCanvasAgg(fig)
    canvas.draw()
    rend = canvas.get_renderer()
    axes = np.array(fig.axes[:8]).reshape(2, 4)
    for i in range(2):
        for j in range(4):
            tb = axes[i][j].title.get_window_extent(rend)
            assert fig.bbox.x0 <= tb.x0 and tb.x1 <= fig.bbox.x1 and tb.y1 <= fig.bbox.y1
            if i:
                above = axes[i - 1][j].get_tightbbox(rend)
                assert tb.y1 < above.y0  # the title clears the tick labels above


def test_random_mix_floor_is_drawn_on_the_S_plot():
    x = np.linspace(0, 2, 11)
    fig = segregation_figure(
        [{"label": "dry", "x": x, "S": 0.5 * np.exp(-x) + 0.1, "floor": (0.08, 0.01)}]
    )
    ax = fig.axes[0]
    floor = [ln for ln in ax.get_lines() if ln.get_linestyle() == "-." and len(ln.get_ydata())]
    assert any(np.allclose(ln.get_ydata(), 0.08) for ln in floor)
    assert "S of a random mix" in [t.get_text() for t in ax.get_legend().get_texts()]
