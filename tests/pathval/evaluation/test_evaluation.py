"""Configuration-Evaluation: the order-independent reading of docs/model.md, the table of
§3.1, and path discretisation.

The synthetic cases build identification results and per-contact answers directly and
check the class for every permutation of S (the literal pseudo-code would depend on the
order; ours must not)."""

import itertools

import pytest

from exactgeo import Q, Truth
from pathval.contacts.enclosures import BasicContact
from pathval.motion.corrective import CorrectiveResult
from pathval.evaluation.evaluate import (
    AMBIGUOUS,
    COLLIDING,
    COMPLIANT,
    FREE,
    GUARDED,
    ContactResult,
    classify_configuration,
    discretize_path,
    path_class_of,
)
from pathval.contacts.identification import ContactIdentification
from pathval.motion.regions import MotionRegion
from pathval.task.loader import parse_task

C = (0, 0, 0)
V = (0, -1, 0)


def contact(i):
    return BasicContact("vertex-edge", i, "o", 0)


def res(i, region, corrective=None):
    e = None if corrective is None else CorrectiveResult(Truth.of(corrective) if isinstance(corrective, bool) else corrective)
    return ContactResult(contact(i), MotionRegion(region, "r" if region < 0 else None), e)


def ident(n, collision="free"):
    cs = tuple(contact(i) for i in range(n))
    return ContactIdentification(C, cs, n <= 1, collision, cs)


CASES = [
    # (regions with corrective answers, expected class)
    ([], FREE),
    ([(0, None)], FREE),  # k = 1, broken: FREE (literal text)
    ([(0, None), (0, None)], FREE),  # every compatible contact broken
    ([(2, True)], COMPLIANT),
    ([(5, True)], COMPLIANT),  # one contact may stick
    ([(2, False)], GUARDED),  # one contact: d TRUE
    ([(2, Truth.UNDETERMINED)], GUARDED),  # undetermined counts as not corrective
    ([(-1, None)], GUARDED),
    ([(0, None), (3, True)], COMPLIANT),  # the broken contact imposes nothing
    ([(0, None), (3, True), (3, True)], COMPLIANT),
    ([(3, True), (4, True)], AMBIGUOUS),  # different motions, d FALSE
    ([(5, True), (5, True)], AMBIGUOUS),  # sticking at several contacts is not accepted
    ([(0, None), (5, True)], COMPLIANT),  # ... but one sticking contact among broken ones is
    ([(1, True), (1, False)], AMBIGUOUS),
    ([(1, True), (-1, None)], AMBIGUOUS),
]


@pytest.mark.parametrize("spec,expected", CASES)
def test_classification_is_order_independent(spec, expected):
    results = [res(i, r, e) for i, (r, e) in enumerate(spec)]
    idn = ident(len(spec))
    seen = set()
    for perm in itertools.permutations(results):
        seen.add(classify_configuration(C, V, idn, list(perm)).cls)
    assert seen == {expected}


def test_collision_status_overrides():
    assert classify_configuration(C, V, ident(0, "colliding"), []).cls == COLLIDING
    assert classify_configuration(C, V, ident(0, "possible"), []).cls == AMBIGUOUS
    assert classify_configuration(C, V, ident(1, "possible"), [res(0, 2, True)]).cls == AMBIGUOUS


PATH_TABLE = [
    ([FREE, FREE], FREE),
    ([FREE, COMPLIANT], COMPLIANT),
    ([COMPLIANT, GUARDED, FREE], GUARDED),
    ([GUARDED, AMBIGUOUS], AMBIGUOUS),
    ([FREE, COLLIDING], AMBIGUOUS),
    ([COMPLIANT], COMPLIANT),
]


@pytest.mark.parametrize("classes,expected", PATH_TABLE)
def test_path_table(classes, expected):
    assert path_class_of(classes) == expected
    assert path_class_of(list(reversed(classes))) == expected


def test_discretisation_is_exact_and_respects_the_step():
    t = parse_task({
        "object": {"vertices": [[0, 0], [1, 0], [0, 1]]},
        "control": {"damping": {"b": "1", "b_theta": "4"}, "friction": "0"},
        "path": {"configurations": [[0, 0, 0], [3, 4, 0], [3, 4, "1/2"]], "step": "1"},
    })
    s = discretize_path(t)
    # segment 1 has length 5 -> 5 parts; segment 2 has length L*1/2 = 2*1/2 = 1 -> 1 part
    assert len(s) == 5 + 1 + 1
    assert s[0][0] == (0, 0, 0) and s[-1][0] == (3, 4, Q("1/2"))
    assert s[1][0] == (Q("3/5"), Q("4/5"), 0) and s[1][1] == (Q("3/5"), Q("4/5"), 0)
    L2 = 4
    for (c, v) in s[:-1]:
        assert v[0] ** 2 + v[1] ** 2 + L2 * v[2] ** 2 <= 1
    # consecutive samples differ by the velocity of the earlier one
    for (c0, v0), (c1, _) in zip(s, s[1:]):
        assert tuple(a + b for a, b in zip(c0, v0)) == c1
