"""Golden verdicts of the example tasks (examples/*.toml and the bundled example).

Each test reads a real run of evaluate_path: the session's report of the example with
those options (tests/conftest.py, ``example_report``), computed once and shared with the
other files that read it. The golden verdicts were found by running the
evaluation and reading the per-configuration reasons (see each file's top comment); a
change in the method that changes a verdict makes these tests fail, and the example's
comment must then be revisited.
"""

from __future__ import annotations

import re
from importlib import resources
from pathlib import Path

import pytest

from exactgeo import Truth

from pathval import load_task
from pathval.report.path_report import evaluate_path
from tests.shared_reports import SLOW_EXACT, params

EXAMPLES = Path(__file__).resolve().parents[3] / "examples"

GOLDEN = {
    "peg_in_hole_compliant.toml": "compliant",
    "peg_in_hole_ambiguous.toml": "ambiguous",
    "guarded_wedge_on_floor.toml": "guarded",
    "free_cluttered.toml": "free",
    "peg_along_wall.toml": "compliant",
    "peg_along_wall_tilted.toml": "guarded",
    "peg_chamfer_insertion.toml": "ambiguous",
    "peg_in_hole_jam.toml": "guarded",
    "peg_in_hole_slide.toml": "compliant",
    "wall_slide_certified.toml": "ambiguous",
    "press_tilted_floor.toml": "ambiguous",
}

@pytest.fixture
def _report(example_task, example_report):
    """``_report(name)``: the example's task and its (default) report, shared."""
    return lambda name: (example_task(name), example_report(name))


def test_every_example_has_a_golden_verdict():
    """Fails when an example is added without a golden verdict (or one is removed)."""
    assert sorted(p.name for p in EXAMPLES.glob("*.toml")) == sorted(GOLDEN)


@pytest.mark.parametrize("name", sorted(GOLDEN))
def test_top_comment_states_the_verdict(name):
    """The file's top comment says what it shows and the verdict it gets; fails when the
    comment and the golden verdict disagree."""
    text = (EXAMPLES / name).read_text()
    head = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        head.append(line)
    assert head, f"{name} has no top comment"
    assert head[0].startswith(f"# {GOLDEN[name].upper()}:")
    m = re.search(r"Verdict: path class (\w+)", " ".join(head))
    assert m and m.group(1).lower() == GOLDEN[name]


@pytest.mark.parametrize("name", params(sorted(GOLDEN)))
def test_golden_verdict(name, _report):
    """A real evaluation gives the golden path class, and feasibility agrees with it."""
    task, rep = _report(name)
    assert rep.path_class == GOLDEN[name], rep.summary()
    assert rep.feasible == (GOLDEN[name] != "ambiguous")
    assert len(rep.configurations) == rep.total_samples  # nothing skipped


def test_compliant_example_details(_report):
    """Compliant: some samples are compliant (a contact is possible on the chamfer and is
    error-corrective), none guarded or ambiguous; every compliant sample's contacts agree
    on one region and are certified error-corrective."""
    task, rep = _report("peg_in_hole_compliant.toml")
    c = rep.counts
    assert c["compliant"] >= 1 and c["guarded"] == c["ambiguous"] == c["colliding"] == 0
    for r in rep.configurations:
        if r.cls == "compliant":
            active = [cr for cr in r.contacts if cr.region.label != 0]
            assert active and len({cr.region.label for cr in active}) == 1
            assert all(cr.corrective.as_json() is True for cr in active)
            assert all(cr.contact.obstacle == "left" for cr in active)  # the left chamfer


def test_ambiguous_example_details(_report):
    """Ambiguous: the blocking samples are at the hole entrance and inside it (the peg's
    bottom near or below the wall tops at y = -3), with several contacts (not
    distinguishable) whose motions are not the same certain region (different regions,
    or an undetermined one)."""
    task, rep = _report("peg_in_hole_ambiguous.toml")
    assert rep.ambiguous and not rep.guarded and not rep.colliding
    for r in rep.blocking:
        assert float(r.configuration[1]) < -2.5
        assert not r.distinguishable and len(r.contacts) >= 2 and r.reasons
        labels = {cr.region.label for cr in r.contacts if cr.region.label != 0}
        assert -1 in labels or len(labels) > 1
    # before the hole, the approach on the chamfer is compliant as in the compliant example
    assert rep.counts["compliant"] >= 1


def test_ambiguous_example_is_the_compliant_one_with_more_uncertainty():
    """The two insertion examples differ only in the name and the gripper's x bound
    (fails if the files drift apart, which would make the comparison meaningless)."""
    a = load_task(EXAMPLES / "peg_in_hole_compliant.toml")
    b = load_task(EXAMPLES / "peg_in_hole_ambiguous.toml")
    assert b.uncertainty.gripper.x > a.uncertainty.gripper.x
    same = b.replace(name=a.name, uncertainty=a.uncertainty)
    assert same == a


def test_guarded_example_details(_report, example_report):
    """Guarded: the blocking samples are the last ones, each with exactly one compatible
    contact (the tip on the floor), sticking (region 5 or 6); the last one is certainly
    not error-corrective."""
    task, rep = _report("guarded_wedge_on_floor.toml")
    n = rep.total_samples
    g = rep.guarded
    assert g and g == tuple(range(n - len(g), n))
    for i in g:
        r = rep.configurations[i]
        assert r.distinguishable and len(r.contacts) == 1
        cr = r.contacts[0]
        assert cr.contact.obstacle == "floor" and cr.contact.kind == "vertex-edge"
        assert cr.region.label in (5, 6)
    # the paper's test proves the last one not error-corrective; the constrained test
    # (the default) cannot prove it either way (E' = 0 at c_A = c_P, a rotation error)
    assert rep.configurations[-1].contacts[0].corrective.as_json() is None
    paper = example_report("guarded_wedge_on_floor.toml", corrective="paper")
    assert paper.counts == rep.counts
    assert paper.configurations[-1].contacts[0].corrective.as_json() is False


def _sliding(rep, lo, hi):
    return [rep.configurations[i] for i in range(lo, hi)]


@pytest.mark.slow
def test_flush_wall_slide_is_compliant_and_the_paper_cannot_say_so(_report, example_report):
    """The square peg pushed up a wall while pressing into it, its left face flush: every
    sample and piece compliant under the constrained test, with the peg's left corners
    (vertices 0 and 3) sliding up (region 3) together: the joint motion of the flush face
    does not turn and neither corner can act alone (pathval.evaluation.partners); the
    paper's test certifies none (it fails by construction when the nominal path presses
    into the surface)."""
    task, rep = _report("peg_along_wall.toml")
    assert rep.counts["compliant"] == rep.total_samples
    assert {p.cls for p in rep.segments} == {"compliant"}
    for r in rep.configurations:
        active = [cr for cr in r.contacts if cr.region.label != 0]
        assert {cr.contact.object_feature for cr in active} == {0, 3}
        assert {cr.region.label for cr in active} == {3}
    paper = example_report("peg_along_wall.toml", corrective="paper", continuous=False)
    assert paper.counts["compliant"] == 0


def test_single_corner_slides_turn_and_are_not_certified(_report, example_report):
    """The tilted peg (one corner on the wall) and the chamfer-following insertion (one
    corner on the chamfer): the single corner's reaction turns the peg, so realizations
    that reach the surface at different times turn apart and the deviation from the
    constrained motion can grow (proofs/constrained_corrective.py, claim 8): the test of
    constrained motion certifies nothing the paper's test does not, and the counts are the
    paper's (tilted: guarded at every sample; chamfer: 90 free, 6 compliant, 56 guarded,
    13 ambiguous, the issue's 91/6/56/12 before the joint sets of issue 11). Fails if a
    turning single contact were certified by E' (the rotation gate removed)."""
    task, rep = _report("peg_along_wall_tilted.toml")
    assert rep.counts["guarded"] == rep.total_samples
    for r in rep.configurations:
        active = [cr for cr in r.contacts if cr.region.label != 0]
        assert {cr.contact.object_feature for cr in active} == {3}
        assert {cr.region.label for cr in active} == {3}
    task, rep = _report("peg_chamfer_insertion.toml")
    want = {"free": 90, "compliant": 6, "guarded": 56, "ambiguous": 13, "colliding": 0}
    assert rep.counts == want
    for r in _sliding(rep, 37, 93):
        assert r.cls == "guarded"
        assert {(cr.contact.object_feature, cr.contact.obstacle_feature, cr.region.label)
                for cr in r.contacts if cr.region.label != 0} == {(0, 2, 1)}
    assert all(93 <= i <= 105 for i in rep.ambiguous)
    paper = example_report("peg_chamfer_insertion.toml", corrective="paper", continuous=False)
    assert paper.counts == want


def test_free_example_details(_report):
    """Free: no sample has a compatible contact."""
    task, rep = _report("free_cluttered.toml")
    assert all(not r.contacts and r.collision == "free" for r in rep.configurations)
    assert len(task.obstacles) >= 4  # a cluttered scene


def test_two_point_contact_examples(_report):
    """Two-point contact of a peg in a hole (issue 11): the last sample has the two contacts
    acting together; with friction 0.1 their certain joint motion slides (both contacts
    sliding, the peg moves) and is error-corrective; with friction 0.5 it is certainly
    jammed (both stick, v = 0), so that sample is not compliant although the per-contact
    answers are the same in both files; the sensed force identifies the jam (e = 0), so
    it is guarded. The two files differ only in the friction."""
    ts, slide = _report("peg_in_hole_slide.toml")
    tj, jam = _report("peg_in_hole_jam.toml")
    assert tj.replace(name=ts.name, control=ts.control) == ts
    assert ts.control.mu_hi < tj.control.mu_lo
    rs, rj = slide.configurations[-1], jam.configurations[-1]
    assert [c.region.label for c in rs.contacts] == [c.region.label for c in rj.contacts]
    (js,), (jj,) = [j for j in rs.joint if j.occurs], [j for j in rj.joint if j.occurs]
    assert js.modes is not None and all(m.startswith("slide") for m in js.modes)
    assert js.jammed is False and js.corrective is Truth.TRUE
    assert rs.cls == "compliant"
    assert jj.modes == ("stick", "stick") and jj.jammed is True and jj.velocity == (0, 0, 0)
    assert rj.cls == "guarded" and any("jam" in why for why in rj.reasons)
    assert rj.identified is True and not rj.distinguishable
    assert rs.identified is None or rs.cls == "compliant"


def test_bundled_example(_report):
    """The bundled example loads through importlib.resources (as after a plain install),
    is the compliant peg-in-hole example and gets its verdict."""
    ref = resources.files("pathval.data").joinpath("peg_in_hole.toml")
    with resources.as_file(ref) as path:
        task = load_task(path)
    assert task == load_task(EXAMPLES / "peg_in_hole_compliant.toml")
    _, rep = _report("peg_in_hole_compliant.toml")
    rep2 = evaluate_path(task)
    assert rep2.path_class == "compliant" and rep2.counts == rep.counts


@pytest.mark.parametrize("name", params(sorted(GOLDEN), slow=SLOW_EXACT))
def test_fast_path_and_exact_path_agree_on_every_sample(name, _report, example_report):
    """The default (vectorised, certified) evaluation and the exact-only evaluation give
    every sample the same class and the same contacts (fails if the fast path decided
    anything the exact path does not, or missed a contact)."""
    task, fast = _report(name)
    exact = example_report(name, mode="exact", continuous=False)
    assert [r.cls for r in fast.configurations] == [r.cls for r in exact.configurations]
    assert [tuple(c.contact for c in r.contacts) for r in fast.configurations] == \
        [tuple(c.contact for c in r.contacts) for r in exact.configurations]
