"""One refinement driver: the level-by-level bisection of every certified answer.

The motion region (:mod:`pathval.motion.regions`), the error-corrective test
(:mod:`pathval.motion.corrective`) and the joint motion of several contacts with its
error-corrective test (:mod:`pathval.motion.joint`) all refine a box of parameters the same
way (:func:`refine`): evaluate every node of an item's current level (batched over the
items), let the caller *settle* each node (decided, discarded, or still pending), stop an
item as soon as the caller says its answer is known, and otherwise split every pending node
at once, but only when the whole next level fits the budget; when it does not, or a node
cannot be split, the pending nodes stay the item's ``undecided`` leaves. A level is refined
only when all of it fits, so the answers do not depend on the order of the boxes.

An item is any object with the attributes ``level`` (the nodes to evaluate next; the root
``[1]`` to start), ``evaluated`` (nodes evaluated so far), ``undecided`` and ``leaves``
(written by the driver); its tree (a :class:`pathval.contacts.scene.BisectionTree`) comes
from the caller's ``tree_of``.

**The budget rule** (:func:`level_fits`): a level of ``n`` pending nodes is split when
``evaluated + 2 n <= budget``. The joint motion of a set of contacts keeps its own, stricter
rule (:func:`joint_level_fits`, ``evaluated + 4 n − 2 <= budget``): written as a loop
that counted the halves already made against the budget a second time, it refines one level
less than the others at some budgets; making it the common rule would refine more and could
turn an undetermined joint motion into a certain one, i.e. change verdicts, which this
refactoring must not do. It is the driver's one parameter that differs between callers.

May use: :mod:`pathval.contacts.scene`.
"""

from __future__ import annotations

__all__ = ["LevelData", "level_fits", "joint_level_fits", "next_level", "level_batch",
           "refine"]


class LevelData:
    """The data of one batched evaluation (enclosures, forms, ...), kept for the
    escalation test of the boxes left undecided; ``cache`` holds what that test derives."""

    __slots__ = ("data", "cache")

    def __init__(self, data):
        self.data = data
        self.cache: dict = {}


def level_fits(evaluated: int, pending: int, budget: int) -> bool:
    """The budget rule: may ``pending`` nodes be split, ``evaluated`` nodes having been
    evaluated? (Each split adds two nodes to evaluate.)"""
    return evaluated + 2 * pending <= budget


def joint_level_fits(evaluated: int, pending: int, budget: int) -> bool:
    """The joint motion's rule (module docstring): ``evaluated + 4·pending − 2 <= budget``."""
    return evaluated + 4 * pending - 2 <= budget


def next_level(tree, evaluated, pending, budget, fits=level_fits):
    """The halves of every pending node, or None when a node cannot be split or the next
    level does not fit the budget."""
    kids = [tree.children(nd) for nd in pending]
    if any(k is None for k in kids) or not fits(evaluated, len(pending), budget):
        return None
    return [h for pair in kids for h in pair]


def _reachable(tree, it, budget, fits):
    """Every node the driver could visit from the item's current level if no node were
    decided (the budget rule of :func:`next_level`)."""
    out = list(it.level)
    level, evaluated = list(it.level), it.evaluated
    while True:
        evaluated += len(level)
        nxt = next_level(tree, evaluated, level, budget, fits)
        if nxt is None:
            return out
        level = nxt
        out.extend(level)


def level_batch(active, memo, budget, evaluate, tree_of, speculate, fits=level_fits):
    """Evaluate what the current levels of ``active`` items need and store it in
    ``memo[(id(item), node)]`` (``evaluate(items, nodes)`` returns one record per pair).

    With ``speculate`` (a float arithmetic), once past the roots, the nodes an item could
    still reach within its budget are evaluated too, in the same batch: the decisions then
    read ``memo`` and are exactly those of one batch per level, with fewer batched calls.
    Otherwise (the exact arithmetic) only what is needed is evaluated."""
    flat, nodes = [], []
    for it in active:
        todo = [nd for nd in it.level if (id(it), nd) not in memo]
        if not todo:
            continue
        if speculate and it.level != [1]:
            todo = _reachable(tree_of(it), it, budget, fits)
            todo = [nd for nd in todo if (id(it), nd) not in memo]
        flat.extend([it] * len(todo))
        nodes.extend(todo)
    if flat:
        for it, nd, rec in zip(flat, nodes, evaluate(flat, nodes)):
            memo[(id(it), nd)] = rec


def refine(items, budget, evaluate, settle, *, tree_of, stop=None, speculate=False,
           fits=level_fits, exhausted=None) -> None:
    """Refine every item level by level (module docstring).

    ``evaluate(items, nodes)``: one record per (item, node), batched; a record ends with
    ``(batch, index)`` (kept in ``leaves`` for the escalation test). ``settle(item, node,
    record)``: records what a node decided and returns True when the node is still
    pending. ``stop(item)``: the item's answer is known (nothing more to refine).
    ``exhausted(item, pending)``: called with the ``(node, record)`` pairs the budget left
    undecided, after ``item.undecided`` and ``item.leaves`` are set."""
    memo: dict = {}
    active = list(items)
    while active:
        level_batch(active, memo, budget, evaluate, tree_of, speculate, fits)
        nxt = []
        for it in active:
            pending = []
            for nd in it.level:
                it.evaluated += 1
                rec = memo[(id(it), nd)]
                if settle(it, nd, rec):
                    pending.append((nd, rec))
            it.level = []
            if not pending or (stop is not None and stop(it)):
                continue
            lv = next_level(tree_of(it), it.evaluated, [nd for nd, _ in pending], budget, fits)
            if lv is None:
                it.undecided = [nd for nd, _ in pending]
                it.leaves = [rec[-2:] for _, rec in pending]
                if exhausted is not None:
                    exhausted(it, pending)
                continue
            it.level = lv
            nxt.append(it)
        active = nxt
