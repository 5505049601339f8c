"""The reachable tube drawn over the scene (:mod:`pathval.report.tube_plot`), in the
figure of ``pathval verify --plot`` when the evaluation carries a tube and in the
rollouts figure of ``pathval simulate --plot``; the tube is the hand-built carried tube of
a free path (tests/pathval/carried_tube.py).

What would make these fail: a swept region that is not the hull of the deviation box at
the two ends of each straight part (its area and its vertices are checked), a piece with
a possible jam or past the tube's failure drawn in the certified colour, a figure that
is not a valid image or draws nothing of the tube, a verify figure that changes when the
evaluation has no tube.
"""

from __future__ import annotations

import dataclasses
from pathlib import Path

import pytest
from flint import fmpq
from matplotlib.colors import to_rgba

from exactgeo import Interval
from pathval.cli import main
from pathval.interface import cmd_verify
from pathval.report.path_report import evaluate_path
from pathval.report.plot import _draw_path_panel, plot_path, require_matplotlib
from pathval.report.tube_plot import (TUBE_COLORS, draw_swept, draw_tube, nominal_at,
                                      swept_polygons, tube_points)
from pathval.simulation.montecarlo import simulate
from pathval.simulation.plot import plot_rollouts
from pathval.task.loader import load_task, parse_task
from pathval.tube.model import PathPoint, Tube, TubeFailure, TubePiece
from tests.pathval.carried_tube import carried_tube

FREE = Path(__file__).resolve().parents[3] / "examples" / "free_cluttered.toml"
PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def task():
    return load_task(FREE)


def _valid_png(path) -> None:
    plt = require_matplotlib()
    data = Path(path).read_bytes()
    assert data[:8] == PNG_MAGIC
    img = plt.imread(path)
    assert img.ndim == 3 and img.shape[0] > 100 and img.shape[1] > 100
    assert img.std() > 0.01  # not a blank canvas


def _polygon_area(poly) -> float:
    return abs(sum(a[0] * b[1] - b[0] * a[1] for a, b in zip(poly, poly[1:] + poly[:1]))) / 2


def _line_task():
    return parse_task({"object": {"vertices": [[-1, -1], [1, -1], [1, 1], [-1, 1]]},
                       "control": {"damping": {"b": 1, "b_theta": 1}, "friction": "0.3"},
                       "path": {"configurations": [[0, 0, 0], [4, 0, 0], [4, 3, 0]],
                                "step": "0.5"}})


def test_the_swept_region_is_the_hull_of_the_end_boxes():
    # fails if the region is not the hull of the box at both ends of each straight part:
    # a piece along x from (0, 0) to (4, 0) with |dx| <= 1, |dy| <= 1/2 sweeps the
    # rectangle [-1, 5] x [-1/2, 1/2]; a piece over the corner (4, 0) sweeps two hulls
    t = _line_task()
    box = (Interval(-1, 1), Interval(fmpq(-1, 2), fmpq(1, 2)), Interval(0, 0))
    one = TubePiece(PathPoint(0, fmpq(0)), PathPoint(0, fmpq(1)), box)
    [poly] = swept_polygons(t, one)
    assert sorted(poly) == sorted([(-1.0, -0.5), (5.0, -0.5), (5.0, 0.5), (-1.0, 0.5)])
    assert _polygon_area(poly) == pytest.approx(6.0)
    corner = TubePiece(PathPoint(0, fmpq(1, 2)), PathPoint(1, fmpq(1, 3)), box)
    polys = swept_polygons(t, corner)
    assert len(polys) == 2
    assert _polygon_area(polys[0]) == pytest.approx(4 * 1)  # (2, 0) -> (4, 0): [1, 5] x [-1/2, 1/2]
    assert _polygon_area(polys[1]) == pytest.approx(2 * 2)  # (4, 0) -> (4, 1): [3, 5] x [-1/2, 3/2]
    assert nominal_at(t, PathPoint(1, fmpq(1, 3))) == (4.0, 1.0, 0.0)


def _faces(ax) -> set:
    return {tuple(round(c, 4) for c in p.get_facecolor()) for p in ax.patches if p.get_fill()}


def _rgba(c) -> tuple:
    return tuple(round(x, 4) for x in to_rgba(c))


def test_draw_tube_draws_regions_and_outlines_to_a_png(task, tmp_path):
    # fails if the patches are not those of the swept regions plus about 8 pieces' nine
    # outlines (nominal + 8 corners), or if the colours do not follow the pieces: a piece
    # with a possible jam and the pieces from the failure on are drawn in the other colour
    tube = carried_tube(task, per_segment=4)
    pieces = list(tube.pieces)
    pieces[3] = dataclasses.replace(pieces[3], possible_jam=True)
    tube = Tube(tuple(pieces), False, None, None,
                TubeFailure(pieces[20].start, "motion undetermined", "test"))
    plt = require_matplotlib()
    fig, ax = plt.subplots()
    try:
        n = draw_tube(ax, task, tube)
        n_polys = sum(len(swept_polygons(task, p)) for p in pieces)
        drawn_pieces = len(pieces[::4])
        assert 7 <= drawn_pieces <= 8
        assert n == n_polys + 9 * drawn_pieces
        assert len(ax.patches) == 2 * n_polys + 9 * drawn_pieces
        assert _rgba(TUBE_COLORS["certified"][0]) in _faces(ax)
        assert _rgba(TUBE_COLORS["uncertain"][0]) in _faces(ax)
        uncertain = [p for p in ax.patches if p.get_fill()
                     and tuple(round(c, 4) for c in p.get_facecolor())
                     == _rgba(TUBE_COLORS["uncertain"][0])]
        assert len(uncertain) == 1 + (len(pieces) - 20)
        ax.set_xlim(-30, 30)
        ax.set_ylim(-25, 15)
        fig.savefig(tmp_path / "tube.png")
    finally:
        plt.close(fig)
    _valid_png(tmp_path / "tube.png")


def test_verify_plot_draws_the_tube_only_when_the_evaluation_has_one(task, tmp_path):
    # fails if the path panel draws anything of a tube when the evaluation has none (the
    # figure must stay as it was), or misses the tube's polygons and outlines when it has
    report = evaluate_path(task)
    plt = require_matplotlib()
    counts = []
    for tube in (None, carried_tube(task)):
        if tube is not None:
            object.__setattr__(report, "tube", tube)
        fig, ax = plt.subplots()
        try:
            _draw_path_panel(ax, report, task, max_outlines=8, max_ghosts=12, legend=True)
            counts.append((len(ax.patches), _faces(ax)))
        finally:
            plt.close(fig)
    (plain, plain_faces), (with_tube, tube_faces) = counts
    assert _rgba(TUBE_COLORS["certified"][0]) not in plain_faces
    assert _rgba(TUBE_COLORS["certified"][0]) in tube_faces and with_tube > plain
    n_polys = sum(len(swept_polygons(task, p)) for p in report.tube.pieces)
    assert with_tube - plain == 2 * n_polys + 9 * len(report.tube.pieces[::4])
    assert tube_points(task, report.tube)
    out = plot_path(report, task, tmp_path / "verify.png")
    _valid_png(out)


def test_the_simulate_figure_draws_the_tube_under_the_traces(task, tmp_path):
    # fails if the rollouts figure breaks with a tube, or draws the swept region above the
    # rollouts' traces (zorder 3 and 6)
    tube = carried_tube(task)
    rep = simulate(task, 4, tube=tube, step_check=0, verify=False)
    out = plot_rollouts(rep, tmp_path / "sim.png")
    _valid_png(out)
    plt = require_matplotlib()
    fig, ax = plt.subplots()
    try:
        assert draw_swept(ax, task, tube) == len(tube.pieces)  # one straight part each
        assert all(p.get_zorder() < 3 for p in ax.patches)      # the traces are at 3 and 6
    finally:
        plt.close(fig)


def test_pathval_verify_plot_draws_the_evaluations_tube(task, monkeypatch, capsys, tmp_path):
    # the command end to end: fails if ``pathval verify --plot`` ignores the evaluation's
    # tube (the two figures would be the same) or breaks with one
    plain, with_tube = tmp_path / "plain.png", tmp_path / "tube.png"
    assert main(["verify", str(FREE), "--plot", str(plain)]) == 0
    tube = carried_tube(task)

    def evaluate(t, **options):
        report = evaluate_path(t, **options)
        object.__setattr__(report, "tube", tube)
        return report

    monkeypatch.setattr(cmd_verify, "evaluate_path", evaluate)
    assert main(["verify", str(FREE), "--plot", str(with_tube)]) == 0
    capsys.readouterr()
    _valid_png(plain)
    _valid_png(with_tube)
    plt = require_matplotlib()
    a, b = plt.imread(plain), plt.imread(with_tube)
    assert a.shape != b.shape or abs(a - b).max() > 0.1
