"""The speed aims in one run: every benchmark with an aim, one after another, and the table of their aims.

``python bench/aims.py [--out DIR] [--only NAME,...] [--from-json] [--skip-panda] [--quick] [--write FILE]``

Runs ``bench/env_speed.py``, ``bench/whole_build.py``, ``bench/train_speed.py`` and ``bench/policy_build.py``
in turn (never two at once: each measures its own baseline in the same run, and a second job on the cores
would move both), with the arguments the Benchmarks page gives, each writing its report to ``DIR/<name>.txt``
and its figures and aims to ``DIR/<name>.json`` (``--json``). Then it prints the aims as a Markdown table:
workload, command, measured, aim, met. ``--from-json`` makes the table of the JSON files already in DIR
without running anything. ``--write FILE`` puts the table into FILE between the two marker lines
``<!-- aims table: bench/aims.py -->`` and ``<!-- end of the aims table -->``, which is how
``docs/speed.md``'s table is regenerated (``python bench/aims.py --write docs/speed.md``, about 6 minutes).
``--quick`` runs each script on tiny sizes, to check the pipeline: its figures are not measurements, and
it cannot be combined with ``--write``.
"""

from __future__ import annotations

import argparse
import json
import re
import subprocess
import sys
import time
from pathlib import Path

from common import REPO_ROOT, machine_info

BENCH = Path(__file__).resolve().parent
# name: (the page's arguments, tiny arguments for --quick)
SCRIPTS: dict[str, tuple[list[str], list[str]]] = {
    "env_speed": (["--steps", "600", "--repeat", "3"],
                  ["--steps", "20", "--repeat", "1", "--resets", "1", "--tower-steps", "20"]),
    "whole_build": (["--builds", "3"], ["--builds", "1", "--panda-steps", "20"]),
    "train_speed": (["--steps", "600", "--repeat", "3"], ["--steps", "5", "--repeat", "1"]),
    "policy_build": (["--builds", "2"], ["--builds", "1"]),
}
NO_PANDA = {"policy_build"}  # its baseline is the expert, not panda-gym
BEGIN, END = "<!-- aims table: bench/aims.py -->", "<!-- end of the aims table -->"


def run(name: str, out: Path, quick: bool, skip_panda: bool) -> Path:
    """Run one benchmark script. :return: its JSON file"""
    full, tiny = SCRIPTS[name]
    report, result = out / f"{name}.txt", out / f"{name}.json"
    command = [sys.executable, str(BENCH / f"{name}.py"), *(tiny if quick else full), "--json", str(result)]
    if skip_panda and name not in NO_PANDA:
        command.append("--skip-panda")
    result.unlink(missing_ok=True)  # a failed run must not leave an old file to be read as its result
    start = time.perf_counter()
    with report.open("w") as log:
        done = subprocess.run(command, stdout=log, stderr=subprocess.STDOUT, cwd=REPO_ROOT)
    if done.returncode != 0 or not result.is_file():
        raise SystemExit(f"bench/{name}.py failed (exit {done.returncode}); its report: {report}")
    print(f"  {name}: {time.perf_counter() - start:.0f} s, report {report}", flush=True)
    return result


def _typeset(text: str) -> str:
    """The scripts' ASCII (``>=``, ``1.2x``) as the page writes it (``≥``, ``1.2×``)."""
    return re.sub(r"(\d)x\b", "\\1×", text.replace(">=", "≥").replace("<=", "≤"))


def table(results: list[dict]) -> str:
    """The Markdown table of every aim in ``results`` (the JSON files' contents, in order)."""
    lines = ["| workload | command | measured | aim | |", "|---|---|---|---|---|"]
    for result in results:
        for row in result["aims"]:
            met = {True: "met", False: "not met", None: "- (no baseline)"}[row["met"]]
            lines.append(f"| {row['workload']} | `{result['command']}` | {_typeset(row['measured'])} | "
                         f"{_typeset(row['aim'])} | {met} |")
    dates = sorted({result["date"] for result in results})
    lines += ["", f"Measured {', '.join(dates)} by `python bench/aims.py`; machine: {results[0]['machine']}."]
    return "\n".join(lines)


def write_into(path: Path, text: str) -> None:
    """Replace what stands between the two marker lines of ``path`` by ``text``."""
    page = path.read_text()
    if page.count(BEGIN) != 1 or page.count(END) != 1 or page.index(BEGIN) > page.index(END):
        raise SystemExit(f"{path} needs the marker lines {BEGIN!r} and then {END!r}, once each")
    head, rest = page.split(BEGIN)
    _, tail = rest.split(END)
    path.write_text(f"{head}{BEGIN}\n{text}\n{END}{tail}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(prog="python bench/aims.py", description=__doc__.splitlines()[0])
    parser.add_argument("--out", type=Path, default=REPO_ROOT / "out" / "bench",
                        help="folder of the reports and JSON files (default out/bench)")
    parser.add_argument("--only", default=",".join(SCRIPTS), help=f"comma-separated subset of {', '.join(SCRIPTS)}")
    parser.add_argument("--from-json", action="store_true", help="run nothing: the table of the JSON files in --out")
    parser.add_argument("--skip-panda", action="store_true", help="pass --skip-panda on (its aims then read '-')")
    parser.add_argument("--quick", action="store_true", help="tiny sizes: checks the pipeline, measures nothing")
    parser.add_argument("--write", type=Path, default=None, help="put the table into this file between the markers")
    args = parser.parse_args(argv)
    names = [name.strip() for name in args.only.split(",") if name.strip()]
    unknown = [name for name in names if name not in SCRIPTS]
    if unknown or not names:
        parser.error(f"--only must name some of {', '.join(SCRIPTS)}, got {args.only!r}")
    if args.quick and args.write:
        parser.error("--quick runs measure nothing: they cannot --write a page")
    if args.write is not None and not args.write.is_file():
        parser.error(f"--write {str(args.write)!r} is not a file")
    args.out.mkdir(parents=True, exist_ok=True)
    if args.from_json:
        paths = [args.out / f"{name}.json" for name in names]
        missing = [str(path) for path in paths if not path.is_file()]
        if missing:
            parser.error(f"--from-json: no results at {', '.join(missing)}")
    else:
        print(machine_info(), flush=True)
        print(f"running {len(names)} benchmarks one after another{' (quick sizes)' if args.quick else ''}:",
              flush=True)
        paths = [run(name, args.out, args.quick, args.skip_panda) for name in names]
    text = table([json.loads(path.read_text()) for path in paths])
    print()
    print(text)
    if args.write is not None:
        write_into(args.write, text)
        print(f"\nwritten into {args.write}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
