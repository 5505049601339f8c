"""``pathval explain TASK --at X,Y,THETA --velocity VX,VY,OMEGA``: its parser and handler.

For one configuration and command: the compatible contacts, distinguishability, and per
contact the motion region and the error-corrective answer with the reasons (text), or the
JSON of the configuration. Exit code 0 when the configuration is feasible (free, compliant
or guarded), 1 when not.
"""

from __future__ import annotations

import json

from exactgeo.numbers import format_number

from ..evaluation.evaluate import evaluate_configuration
from ..report.path_report import (FEASIBLE_CONFIGURATION_CLASSES, configuration_as_dict,
                                  format_tuple)
from ..report.contact_plot import plot_explain
from ..task.loader import CORRECTIVE_CHOICES, load_task
from .exits import UsageError, feasibility_code
from .files import check_plot_target, write_plot
from .options import int_option, parse_triple

__all__ = ["add_parser", "run", "explain_text"]


def add_parser(sub) -> None:
    """Add ``explain`` to the sub-parsers ``sub``."""
    e = sub.add_parser(
        "explain",
        help="explain the evaluation of one configuration and command",
        description="For configuration X,Y,THETA and command VX,VY,OMEGA (exact numbers: "
                    "'0.1' is 1/10, '1/3' works; negative values may be written "
                    "--at=-2,-1.1,0 or --at -2,-1.1,0): the compatible contacts, "
                    "distinguishability, and per contact the motion region and the "
                    "error-corrective answer with the reasons for any -1. Exit code 0 when "
                    "the configuration is feasible (free, compliant or guarded), 1 when not "
                    "(ambiguous or colliding), 2 on bad input, 3 on an internal failure.",
    )
    e.add_argument("task", metavar="TASK", help="task file")
    e.add_argument("--at", required=True, metavar="X,Y,THETA", help="configuration")
    e.add_argument("--velocity", required=True, metavar="VX,VY,OMEGA",
                   help="commanded velocity (displacement per unit time)")
    e.add_argument("--format", choices=("text", "json"), default="text")
    e.add_argument("--plot", metavar="FILE.png",
                   help="draw the chosen contact (world view and dual plane) to this file")
    e.add_argument("--corrective", choices=CORRECTIVE_CHOICES, help="the error-corrective test")
    e.add_argument("--contact", type=int_option("--contact", 0), default=0, metavar="N",
                   help="index of the contact to draw with --plot (default 0)")


def explain_text(task, r, plot_note) -> str:
    """The text of `pathval explain`: the configuration, its class, every compatible
    contact with its region and error-corrective answer, the joint motions, the notes."""
    lines = [f"task: {task.name}" + (f" ({task.source})" if task.source else ""),
             f"configuration (x, y, theta) = {format_tuple(r.configuration)}",
             f"command (vx, vy, omega) = {format_tuple(r.velocity)}",
             f"class: {r.cls}; collision status: {r.collision}; "
             f"distinguishable: {'yes' if r.distinguishable else 'no'}"
             + ("" if r.identified is None else
                f"; contact state identified by the sensed force: {'yes' if r.identified else 'no'}")]
    if not r.contacts:
        lines.append("compatible basic contacts: none")
    else:
        lines.append(f"compatible basic contacts: {len(r.contacts)}")
        for i, cr in enumerate(r.contacts):
            m = cr.region
            lines.append(f"  [{i}] {cr.contact.describe()} ({cr.contact.kind})")
            lines.append(f"      motion region: {m.label} ({m.name})")
            if m.label == -1 and m.reason:
                lines.append(f"      why -1: {m.reason}")
            if m.witness:
                occ = m.occurs
                for j, (params, k) in enumerate(m.witness):
                    desc = ", ".join(f"{key} {val}" for key, val in params.as_dict().items())
                    lines.append(f"      witness: {desc} gives region {k}")
                    if occ is not None:
                        lines.append(f"        {occ[j]}")
                lines.append("      witness proven: the contact occurs in both parts (the "
                             "ambiguity is real)" if occ is not None else
                             "      witness not proven: the contact is not excluded in the two "
                             "parts, but no realization with it was found in both")
            if cr.corrective is None:
                lines.append("      error-corrective: not evaluated (the command is not in a "
                             "motion region)")
            else:
                ec = cr.corrective.as_json()
                word = {True: "yes", False: "no", None: "undetermined"}[ec]
                lines.append(f"      error-corrective: {word}")
                if ec is not True and cr.corrective.reason:
                    lines.append(f"      why: {cr.corrective.reason}")
    for j in (x for x in r.joint if x.occurs):
        names = ", ".join(f"[{_index_of(r, c)}]" for c in j.contacts)
        lines.append(f"joint motion of the contacts acting together {names}:")
        if j.modes is None:
            lines.append(f"      undetermined: {j.reason}")
        else:
            lines.append(f"      modes: {', '.join(j.modes)}")
            jam = {True: "yes (v = 0 although the command is not zero)", False: "no (it moves)",
                   None: "undetermined"}[j.jammed]
            lines.append(f"      jammed: {jam}")
            if j.velocity is not None:
                lines.append(f"      twist (vx, vy, omega) = {format_tuple(j.velocity)}")
    for why in r.reasons:
        lines.append(f"note: {why}")
    if plot_note:
        lines.append(plot_note)
    return "\n".join(lines)


def _index_of(r, contact) -> str:
    return next((str(i) for i, cr in enumerate(r.contacts) if cr.contact == contact), "?")



def run(args, out, err, ctx) -> int:
    """Handle ``pathval explain``."""
    c = parse_triple(args.at, "--at", "X,Y,THETA")
    v = parse_triple(args.velocity, "--velocity", "VX,VY,OMEGA")
    check_plot_target(args.plot, args.task)
    task = load_task(args.task)
    task = task.replace(corrective=args.corrective or task.corrective)
    ctx.update(task=task.source, configuration=c, velocity=v)
    r = evaluate_configuration(task, c, v)
    plot_note = _plot(args, task, r, c, v) if args.plot else None
    if args.format == "json":
        d = configuration_as_dict(r)
        d["task"] = task.name
        d["source"] = task.source
        d["plot"] = args.plot
        json.dump(d, out, indent=1)
        out.write("\n")
    else:
        out.write(explain_text(task, r, plot_note) + "\n")
    return feasibility_code(r.cls in FEASIBLE_CONFIGURATION_CLASSES)


def _plot(args, task, r, c, v) -> str:
    """Draw the chosen contact (and the joint motion of the largest set acting together);
    the line that says so."""
    if r.contacts:
        if not 0 <= args.contact < len(r.contacts):
            raise UsageError(f"--contact: expected an index in 0..{len(r.contacts) - 1}, "
                             f"got {args.contact}")
        contact = r.contacts[args.contact].contact
    else:
        contact = None
    title = f"{task.name}: {r.cls} at ({', '.join(format_number(x) for x in c)})"
    joint = [j for j in r.joint if j.occurs]
    panel = None
    if joint:  # the joint motion of the largest set acting together: title and panel
        j = max(joint, key=lambda x: len(x.contacts))
        note = "joint motion: " + (", ".join(j.modes) + {True: " (jammed)",
                                   False: " (moves)", None: ""}[j.jammed]
                                   if j.modes else "undetermined")
        title += "\n" + note
        panel = (j.contacts, note)
    write_plot(plot_explain, args.plot, task, c, contact, v, args.plot, title=title,
               joint=panel)
    return (f"plot of contact [{args.contact}] written to {args.plot}" if contact
            else f"plot written to {args.plot} (no compatible contact)")
