"""``pathval margin`` on every bundled example, each answer re-checked by ``pathval verify``.

    python bench/margin_examples.py [--jobs 2] [--precision 0.01]

For each ``examples/*.toml``: runs ``pathval margin TASK --format json --write-scaled
scaled.toml`` (a local Dask cluster of ``--jobs`` workers), then ``pathval verify
scaled.toml`` on the written file (a separate process), and also verifies the task scaled
to the scale above (written with :func:`pathval.margin.write_scaled_task`). Prints s, the
classes at s and above, the first failing sample, the verify verdicts, and whether they
agree; exits 1 on any disagreement.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from exactgeo import Q  # noqa: E402

from pathval.margin import write_scaled_task  # noqa: E402
from pathval.task.loader import load_task  # noqa: E402


def cli(*argv) -> tuple[int, str, str]:
    r = subprocess.run([sys.executable, "-m", "pathval.cli", *map(str, argv)], cwd=ROOT,
                       capture_output=True, text=True)
    return r.returncode, r.stdout, r.stderr


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--jobs", default="2")
    ap.add_argument("--precision", default="0.01")
    args = ap.parse_args()
    ok = True
    rows = []
    with tempfile.TemporaryDirectory(prefix="pathval-margin-") as tmp:
        for path in sorted((ROOT / "examples").glob("*.toml")):
            scaled = Path(tmp) / f"{path.stem}.scaled.toml"
            code, out, err = cli("margin", path, "--format", "json", "--jobs", args.jobs,
                                 "--precision", args.precision, "--write-scaled", scaled)
            if code not in (0, 1):
                print(f"{path.name}: margin exited {code}: {err.strip()}")
                ok = False
                continue
            d = json.loads(out)
            vcode, vout, _ = cli("verify", scaled, "--format", "json")
            v_at = json.loads(vout)["path_class"]
            v_above = None
            if d["scale_above"] is not None and d["status_above"] == "infeasible":
                above = Path(tmp) / f"{path.stem}.above.json"
                write_scaled_task(load_task(path), d["sources"], Q(d["scale_above"]), above)
                acode, aout, _ = cli("verify", above, "--format", "json")
                v_above = json.loads(aout)["path_class"]
                agree_above = v_above == d["class_above"] and acode == 1
            else:
                agree_above = True
            agree = v_at == d["class_at"] and vcode == 0 and agree_above
            ok &= agree
            ff = d["first_failure"]
            rows.append((path.name, d["scale"], d["class_at"], d["scale_above"],
                         d["class_above"] or f"null ({d['limit']})",
                         f"#{ff['index']} {ff['class']}" if ff else "-", v_at,
                         v_above or "-", d["verifications"], d["monotone_in_probes"],
                         "yes" if agree else "NO"))
    head = ("example", "s", "class at s", "above", "class above", "first failure",
            "verify(s)", "verify(above)", "probes", "monotone", "agree")
    widths = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    for r in [head] + rows:
        print("  ".join(f"{str(x):<{w}}" for x, w in zip(r, widths)))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
