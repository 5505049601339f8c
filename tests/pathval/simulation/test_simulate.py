"""``pathval simulate`` with the real engine (pymunk): the damping law against its closed
form, jams and penetrations reported as failures, the halved-step check, the JSON shape,
reproduction of a rollout from its seed and index, and bad input.

What would make these fail: an engine whose mass matrix is not proportional to B (the
sliding speed would not be 1 - µ), a friction coefficient not taken from the
realization, a jam or a start inside an obstacle counted as a success, a report whose
counts do not add up, an ``--index`` that draws a different realization than the one a
failure names, a traceback on bad input.
"""

from __future__ import annotations

import json
import math
from pathlib import Path

import pytest

from pathval.cli import main
from pathval.simulation import Realization, default_tolerances, rollout, sample_realization
from pathval.simulation.montecarlo import is_defect, simulate
from pathval.simulation.realization import realization_rng
from pathval.task.loader import load_task, parse_task

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"
COMPLIANT = EXAMPLES / "peg_in_hole_compliant.toml"
GUARDED = EXAMPLES / "guarded_wedge_on_floor.toml"

BOX_ON_FLOOR = """
name = "box-pushed-into-floor"
[object]
vertices = [[-1, 0], [1, 0], [1, 2], [-1, 2]]
tolerance = "0.01"
[[obstacle]]
name = "floor"
vertices = [[-50, -5], [50, -5], [50, 0], [-50, 0]]
[uncertainty]
gripper = {{ x = "0.01", y = "0.01", theta = "0.001" }}
[control]
damping = {{ b = 1, b_theta = 4 }}
friction = "{mu}"
[path]
configurations = [[0, {y0}, 0], [4, -4, 0]]
step = "0.1"
"""


def _box(mu, path=((0, 0, 0), (4, -4, 0))):
    return parse_task({"object": {"vertices": [[-1, 0], [1, 0], [1, 2], [-1, 2]]},
                       "obstacle": [{"name": "floor",
                                     "vertices": [[-50, -5], [50, -5], [50, 0], [-50, 0]]}],
                       "control": {"damping": {"b": 1, "b_theta": 4}, "friction": mu},
                       "path": {"configurations": [list(c) for c in path], "step": "0.1"}})


def run(capsys, *argv):
    code = main(list(map(str, argv)))
    out, err = capsys.readouterr()
    return code, out, err


@pytest.mark.parametrize("mu", ["0.3", "0.6"])
def test_sliding_on_the_floor_follows_the_damping_law(mu):
    # box resting on the floor, command (1, -1) per unit: B v = B v_c + w_R gives
    # f_n = b, sliding v = (1 - µ, 0) (torque arm 0: r is on the bottom edge)
    task = _box(mu)
    r = rollout(task, Realization.nominal(task))
    x, y, th = r.final_configuration
    assert abs(x - 4 * (1 - float(mu))) < 0.02
    assert abs(y) < 0.01 and abs(th) < 1e-6
    assert r.failure == "goal missed"  # the path ends 4 below the floor


def test_a_sticking_tip_rotates_as_the_damping_law_says():
    # a wedge's tip (d = (-2, -5) from r) on a floor, command (0, -1), B = diag(1, 1, 100),
    # µ = 0.5: the closed form of the stick mode (docs/conventions.md; mechanics notes)
    # gives f_n = 0.969, f_t = 0.0775 (inside the cone) and v = (0.0775, -0.031, -0.0155)
    # per unit of command, a rotation about the tip. A moment of inertia not in the ratio
    # b_theta / b would turn it at another rate.
    task = parse_task({"object": {"vertices": [[-2, -5], [5, 5], [-5, 5]]},
                       "obstacle": [{"name": "floor",
                                     "vertices": [[-30, -10], [30, -10], [30, 0], [-30, 0]]}],
                       "control": {"damping": {"b": 1, "b_theta": 100}, "friction": "0.5"},
                       "path": {"configurations": [[0, 5, 0], [0, 4, 0]], "step": "0.1"}})
    x, y, th = rollout(task, Realization.nominal(task), dt=0.002).final_configuration
    assert th == pytest.approx(-0.0155, rel=0.05)
    assert x == pytest.approx(0.0775, rel=0.05)
    assert y == pytest.approx(5 - 0.031, abs=0.004)


def test_sticking_on_the_floor_is_a_jam():
    task = _box("1.5")  # µ >= 1: the command is inside the friction cone: stick
    r = rollout(task, Realization.nominal(task))
    assert not r.succeeded and r.failure == "jam"
    assert any(e.kind == "jam" for e in r.events)


def test_a_start_inside_an_obstacle_is_a_penetration():
    task = _box("0.3", path=((0, -1, 0), (4, -1, 0)))
    r = rollout(task, Realization.nominal(task))
    assert r.failure == "penetration" and r.max_penetration > 0.9


def test_free_motion_keeps_the_grasp_error():
    # no contact: the deviation from the nominal path is the grasp error |δ| throughout
    task = load_task(EXAMPLES / "free_cluttered.toml")
    real = sample_realization(task, realization_rng(3, 0))
    r = rollout(task, real)
    g = real.grasp
    L2 = float(task.control.b_theta / task.control.b)
    want = math.sqrt(g[0] ** 2 + g[1] ** 2 + L2 * g[2] ** 2)
    assert r.succeeded
    assert r.max_deviation == pytest.approx(want, abs=1e-6)
    assert r.final_deviation == pytest.approx(want, abs=1e-6)


def test_realizations_stay_within_the_bounds():
    task = load_task(COMPLIANT)
    lo, hi = float(task.control.mu_lo), float(task.control.mu_hi)
    g = task.uncertainty.gripper
    for i in range(30):
        real = sample_realization(task, realization_rng(1, i), seed=1, index=i)
        assert lo <= real.friction <= hi
        assert abs(real.gripper[0]) <= float(g.x) and abs(real.gripper[2]) <= float(g.theta)
        for (x, y), (bx, by) in zip(real.object_vertices, task.object.vertices):
            assert math.hypot(x - float(bx), y - float(by)) <= float(task.object.tolerance)
        assert abs(real.force_sensor[2]) <= float(task.uncertainty.force_sensor.torque)


def test_halving_the_step_keeps_the_outcome_on_the_wedge():
    task = load_task(GUARDED)
    tol = default_tolerances(task)
    L2 = float(task.control.b_theta / task.control.b)
    checked = 0
    for i in range(12):
        real = sample_realization(task, realization_rng(0, i))
        a = rollout(task, real, tolerances=tol)
        if a.contact_time == 0:
            continue  # the tip stays above the floor: nothing to compare
        checked += 1
        b = rollout(task, real, tolerances=tol.halved())
        assert b.contact_time > 0
        assert a.failure == b.failure
        fa, fb = a.final_configuration, b.final_configuration
        assert math.sqrt((fa[0] - fb[0]) ** 2 + (fa[1] - fb[1]) ** 2
                         + L2 * (fa[2] - fb[2]) ** 2) < tol.goal / 10
    assert checked >= 3


def test_simulate_json_shape_and_counts(capsys, tmp_path):
    png = tmp_path / "rollouts.png"
    code, out, err = run(capsys, "simulate", COMPLIANT, "--rollouts", 12, "--format", "json",
                         "--plot", png)
    d = json.loads(out)
    assert d["rollouts"] == 12
    assert d["succeeded"] + len(d["failures"]) == 12
    assert d["path_class"] == "compliant" and d["feasible"] is True
    assert d["succeeded"] == 12 and d["defects"] == [] and code == 0 == d["exit_code"]
    sc = d["step_check"]
    assert sc["checked"] == 10 and sc["agree"] == sc["checked"]
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_a_task_that_certainly_jams_fails_in_simulation(capsys, tmp_path):
    f = tmp_path / "jam.toml"
    f.write_text(BOX_ON_FLOOR.format(mu="1.5", y0="0.001"))
    code, out, err = run(capsys, "simulate", f, "--rollouts", 5, "--format", "json",
                         "--step-check", 2)
    d = json.loads(out)
    assert code == 1 == d["exit_code"]
    assert d["succeeded"] == 0 and len(d["failures"]) == 5
    assert {x["failure"] for x in d["failures"]} == {"jam"}
    assert d["path_class"] in ("ambiguous", "colliding")  # not certified: not a defect
    assert d["defects"] == []
    assert d["step_check"]["agree"] == d["step_check"]["checked"] == 5
    # the failure's seed and index reproduce the same realization
    fail = d["failures"][3]
    code, out, _ = run(capsys, "simulate", f, "--seed", fail["seed"], "--index",
                       fail["index"], "--format", "json", "--no-verify")
    again = json.loads(out)
    assert again["rollouts"] == 1
    assert again["failures"][0]["realization"] == fail["realization"]


def test_a_task_that_starts_inside_an_obstacle_fails(capsys, tmp_path):
    f = tmp_path / "inside.toml"
    f.write_text(BOX_ON_FLOOR.format(mu="0.3", y0="-1"))
    code, out, _ = run(capsys, "simulate", f, "--rollouts", 3, "--format", "json",
                       "--step-check", 0)
    d = json.loads(out)
    assert code == 1 and {x["failure"] for x in d["failures"]} == {"penetration"}


def test_defects_follow_the_certified_promise():
    task = _box("1.5")
    r = rollout(task, Realization.nominal(task))
    assert r.failure == "jam"
    assert is_defect("compliant", r) and is_defect("free", r)
    assert not is_defect("guarded", r) and not is_defect("ambiguous", r)


def test_library_simulate_counts():
    rep = simulate(load_task(GUARDED), 6, seed=2, step_check=1)
    assert rep.rollouts == 6 and rep.path_class == "guarded"
    assert rep.succeeded + len(rep.failures) == 6


@pytest.mark.parametrize("argv, needle", [
    (["--rollouts", "0"], "--rollouts"),
    (["--rollouts", "x"], "--rollouts"),
    (["--dt", "-1"], "--dt"),
    (["--dt", "nan"], "--dt"),
    (["--plot", "out.txt"], "--plot"),
])
def test_bad_input_is_one_line_and_exit_2(capsys, argv, needle):
    code, out, err = run(capsys, "simulate", COMPLIANT, *argv)
    assert code == 2 and out == ""
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("pathval: error: ") and needle in lines[0]


def test_missing_task_file_is_exit_2(capsys, tmp_path):
    code, out, err = run(capsys, "simulate", tmp_path / "nope.toml")
    assert code == 2 and "Traceback" not in err and err.startswith("pathval: error: ")


def test_numbers_beyond_the_float_engines_are_bad_input(capsys, tmp_path):
    f = tmp_path / "huge.toml"
    f.write_text(BOX_ON_FLOOR.format(mu="0.3", y0="0").replace("[-50, -5]", '["-1e50", -5]'))
    code, out, err = run(capsys, "simulate", f)
    assert code == 2 and "computes in floats" in err and "Traceback" not in err


# ------------------------------------------------------------ step convergence

CHAMFER = EXAMPLES / "peg_chamfer_insertion.toml"


def _scaled_outcomes(monkeypatch, outcome_at):
    """Make every rollout of :func:`simulate` end as ``outcome_at(k)`` (None: success) at
    the step ``dt / 2**k`` (the engine still runs; only the outcome is replaced)."""
    from dataclasses import replace

    from pathval.simulation import montecarlo

    real_rollout = montecarlo.rollout

    def fake(task, realization, *, tolerances):
        r = real_rollout(task, realization, tolerances=tolerances)
        base = tolerances.base_dt or tolerances.dt
        k = round(math.log2(base / tolerances.dt))
        kind = outcome_at(k)
        return replace(r, succeeded=kind is None, failure=kind,
                       reason=None if kind is None else f"{kind}: forced at dt/2**{k}")
    monkeypatch.setattr(montecarlo, "rollout", fake)


def test_a_failure_that_a_smaller_step_removes_is_a_converged_success():
    """Rollout 3 (seed 0) of the chamfer insertion misses the goal at the default step and
    succeeds at dt/2, dt/4 (and finer): it is reported as a success and listed as an
    artefact of the step, with the steps tried. Fails if a failure at dt is reported
    without a halved-step confirmation, or if the artefact is not counted."""
    task = load_task(CHAMFER)
    tol = default_tolerances(task)
    real = sample_realization(task, realization_rng(0, 3), seed=0, index=3)
    assert rollout(task, real, tolerances=tol).failure == "goal missed"  # the case holds
    rep = simulate(task, seed=0, index=3, verify=False, step_check=0)
    assert rep.rollouts == rep.succeeded == 1 and rep.failures == [] and rep.exit_code == 0
    assert rep.not_converged == [] and [a["index"] for a in rep.artefacts] == [3]
    a = rep.artefacts[0]
    assert a["at_dt"] == "goal missed" and a["converged_dt"] == tol.dt / 2
    assert [o for _, o in a["steps"]] == ["goal missed", "success", "success"]
    d = rep.as_dict()
    assert d["failed"] == 0 and d["artefacts_removed"] == 1
    assert d["convergence"]["steps_used"] == [{"dt": tol.dt / 4, "rollouts": 1}]


def test_a_certain_jam_stays_a_failure_at_every_step():
    """The box pressed into the floor with µ = 1.5 jams whatever the step: at dt, dt/2
    (which confirms it: a converged failure) and at dt/4 … dt/16 too. Fails if a
    genuine failure is explained away by the convergence, or if its confirmation is not
    recorded."""
    task = _box("1.5")
    rep = simulate(task, 2, seed=0, verify=False, step_check=0)
    assert rep.succeeded == 0 and len(rep.failures) == 2 and rep.exit_code == 1
    assert rep.artefacts == [] and rep.not_converged == [] and rep.kinds == {"jam": 2}
    dt = rep.tolerances.dt
    assert rep.failures[0]["steps"] == [(dt, "jam"), (dt / 2, "jam")]
    assert rep.failures[0]["dt"] == dt
    real = sample_realization(task, realization_rng(0, 0), seed=0, index=0)
    tol = rep.tolerances
    for _ in range(4):
        tol = tol.halved()
        assert rollout(task, real, tolerances=tol).failure == "jam"


def test_an_outcome_that_never_settles_is_not_converged(monkeypatch):
    """Forced: every rollout fails at dt/2**k for even k and succeeds for odd k, so no two
    consecutive steps agree. With the bound of 3 halvings each rollout is run at dt … dt/8
    and reported "not converged": not a failure, not a success, not a defect (the path
    is certified compliant), exit code 1. Fails if the bound is not kept (more runs), or
    if such a rollout is counted as a failure, a success or a defect."""
    _scaled_outcomes(monkeypatch, lambda k: "goal missed" if k % 2 == 0 else None)
    rep = simulate(load_task(COMPLIANT), 3, seed=0, step_check=0, max_halvings=3)
    assert rep.path_class == "compliant"
    assert rep.succeeded == 0 and rep.failures == [] and rep.defects == []
    assert len(rep.not_converged) == 3 and rep.exit_code == 1
    dt = rep.tolerances.dt
    assert [d for d, _ in rep.not_converged[0]["steps"]] == [dt, dt / 2, dt / 4, dt / 8]
    d = rep.as_dict()
    assert d["not_converged"] == 3 and d["failed"] == 0 and d["rollouts"] == 3
    assert "not converged 3" in rep.summary()


def test_an_artefact_on_a_certified_path_is_no_defect(monkeypatch):
    """Forced: every rollout of the compliant peg misses the goal at dt only. Each is
    re-run, succeeds at dt/2 and dt/4, and counts as a success: no failure, no DEFECT,
    exit code 0. Fails if a defect is declared on an unconfirmed failure."""
    _scaled_outcomes(monkeypatch, lambda k: "goal missed" if k == 0 else None)
    rep = simulate(load_task(COMPLIANT), 4, seed=0, step_check=0)
    assert rep.path_class == "compliant" and rep.defects == [] and rep.exit_code == 0
    assert rep.succeeded == 4 and len(rep.artefacts) == 4 and rep.failures == []


@pytest.mark.parametrize("later, want", [("jam", "jam"), ("once", "success")])
def test_a_sampled_success_that_changes_at_half_the_step_is_converged(monkeypatch, later,
                                                                      want):
    """Forced: rollouts succeed at dt and fail (jam) at dt/2, then jam at every finer step
    (``jam``) or succeed again (``once``). The step-check sample (2 rollouts) is converged:
    a confirmed jam is a failure (and a defect on the compliant path), a jam only at dt/2
    stays a success. Fails if the quasi-static check's disagreement is not followed up."""
    _scaled_outcomes(monkeypatch, lambda k: None if k == 0 else
                     "jam" if later == "jam" or k == 1 else None)
    rep = simulate(load_task(COMPLIANT), 3, seed=0, step_check=2)
    sc = rep.step_check
    assert sc["checked"] == 2 and sc["agree"] == 0
    assert {d["converged"] for d in sc["disagreements"]} == {want}
    if want == "jam":
        assert rep.succeeded == 1 and len(rep.failures) == 2 and len(rep.defects) == 2
        assert rep.exit_code == 3
    else:
        assert rep.succeeded == 3 and rep.failures == [] and rep.exit_code == 0
    assert rep.succeeded + len(rep.failures) + len(rep.not_converged) == 3


@pytest.mark.slow
def test_the_same_seed_gives_the_same_report():
    """Two runs of 12 chamfer rollouts (rollout 3 among them: an artefact) with seed 0
    give the same JSON but for the times. Fails if the convergence draws anything anew
    or depends on the order of the work."""
    task = load_task(CHAMFER)

    def once():
        d = simulate(task, 12, seed=0, step_check=3).as_dict()
        d.pop("time")
        return json.dumps(d, sort_keys=True, default=str)
    assert once() == once()


def test_max_halvings_is_checked(capsys):
    code, out, err = run(capsys, "simulate", COMPLIANT, "--max-halvings", 0)
    assert code == 2 and "--max-halvings" in err
    code, out, err = run(capsys, "simulate", COMPLIANT, "--max-halvings", 11)
    assert code == 2 and "--max-halvings" in err and "Traceback" not in err


@pytest.mark.slow
def test_the_chamfer_insertion_reports_no_artefact_as_a_failure(capsys):
    """The issue's case: 100 rollouts of the chamfer insertion at the default step; 3 miss
    the goal at dt and none once the step is halved. Fails if any of them is reported
    as a failed rollout."""
    code, out, err = run(capsys, "simulate", CHAMFER, "--rollouts", 100, "--format", "json")
    d = json.loads(out)
    assert d["failed"] == 0 and d["failures"] == [] and d["not_converged"] == 0
    assert d["artefacts_removed"] == 3 and d["succeeded"] == 100 and code == 0
