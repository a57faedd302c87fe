"""A fuzzing campaign over the file formats (issue 19): counts per exit code, the slowest
inputs, and every crasher kept as a regression file.

Run: ``nice -n 19 python benchmarks/fuzz.py [--minutes 10] [--seed 0] [--formats .gmap
.rules …] [--keep /tmp/fuzz-keep]``; ``python benchmarks/fuzz.py --replay TXT …``.

It draws random cases the way ``tests/fuzz`` does (a seed file of the format and one to
four mutations of :mod:`tests.fuzz.harness`: byte flips, truncation, duplicated /
deleted / swapped lines, huge numbers, Unicode digits, deep nesting, non-finite values,
binary garbage, long lines), runs the command line in-process on each (``info`` for
objects, ``check`` for rule files — "read" —, or ``apply`` / ``draw``, drawn per case by
``--commands``) under a 10 s CPU-time alarm (and a 120 s wall-clock one, for a case that
blocks), and prints one table: per format, the number of cases and how many ended with
exit 0 (read, valid), 1 (read, a condition violated), 2 (refused, with a located
message), 3 (internal error), hang (> 10 s of CPU), ill-typed values accepted, and
how many took more than 10 s of wall time (waiting for a loaded CPU, not a property);
then the slowest cases by CPU time, with their wall time.  Every case that breaks a property
(exit 3, a hang, an ill-typed value accepted, exit ≥ 4) is written to ``--keep``
(``<format>-<hash><ext>``, with a ``.txt`` saying how it was made and what happened),
where ``tests/fuzz/test_fuzz.py`` replays it; a case above 50 kB is kept as its ``.txt``
only (its recipe: ``--replay TXT …`` makes it again and runs it).  The exit status is 1
when any such case was found.
"""

from __future__ import annotations

import argparse
import hashlib
import os
import random
import resource
import sys
import tempfile
import time
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

from tests.fuzz.harness import (  # noqa: E402
    COMMANDS,
    HANG_SECONDS,
    MUTATORS,
    from_recipe,
    mutate,
    recipe_text,
    run_case,
    seeds,
)

#: crashers larger than this are kept as their recipe only (the ``.txt``)
KEEP_BYTES = 50_000


def replay(paths: list[Path]) -> int:
    """Make each recipe (the first line of a crasher's ``.txt``) again and run it; print
    one line per recipe (size, exit code, time, what broke)."""
    bad = 0
    with tempfile.TemporaryDirectory() as tmp:
        for p in paths:
            ext, case, command = from_recipe(p.read_text(encoding="utf-8").split("\n")[0])
            out = run_case(ext, case, Path(tmp), command=command)
            bad += out.bad is not None
            print(
                f"{p.name}: {len(case)} bytes, {command or 'read'}, exit {out.code}, "
                f"{out.cpu:.2f} s CPU ({out.seconds:.2f} s wall), load {os.getloadavg()[0]:.1f}: "
                f"{out.bad or 'fine'} "
                f"({out.message[:160]})",
                flush=True,
            )
            del case
    return 1 if bad else 0


def campaign(minutes: float, seed: int, formats: list[str], keep: Path, commands: list[str]) -> int:
    rnd = random.Random(seed)
    names = sorted(MUTATORS)
    counts: dict[str, Counter] = {ext: Counter() for ext in formats}
    slow: list[tuple[float, float, str, str, int, str]] = []
    found = 0
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        # the first draw / apply / check imports matplotlib, z3 …: not a case's time
        for ext in formats:
            for command in {c for c in commands if c != "read"} | {None}:
                run_case(ext, seeds()[ext][0][1], folder, command=command)
        t_start = time.monotonic()
        deadline = t_start + 60 * minutes
        next_report = t_start + 120
        k = 0
        while time.monotonic() < deadline:
            ext = formats[k % len(formats)]
            k += 1
            name, data = rnd.choice(seeds()[ext])
            ops = [(rnd.choice(names), rnd.randrange(2**32)) for _ in range(rnd.randint(1, 4))]
            try:
                case = mutate(data, ops)
            except MemoryError:  # a mutation too large to make under the memory cap
                case = None
            command = rnd.choice(commands)
            keep.mkdir(parents=True, exist_ok=True)
            # the case being run, so that a run killed from outside still says which one
            (keep / "last-case.txt").write_text(recipe_text(name, ops, command) + "\n")
            if case is None:
                counts[ext]["unmade"] += 1
                continue
            out = run_case(ext, case, folder, command=None if command == "read" else command)
            c = counts[ext]
            c["cases"] += 1
            c["hang" if out.code == -1 else f"exit {out.code}"] += 1
            if out.ill_typed:
                c["ill-typed"] += 1
            c[command] += 1
            if out.seconds > HANG_SECONDS:
                c["wall > 10 s"] += 1
            slow.append(
                (out.cpu, out.seconds, ext, name, out.code, recipe_text(name, ops, command))
            )
            slow = sorted(slow, reverse=True)[:8]
            if out.bad:
                found += 1
                h = hashlib.sha1(case).hexdigest()[:12]
                keep.mkdir(parents=True, exist_ok=True)
                note = f"{recipe_text(name, ops, command)}\n{out.bad}\n"
                if len(case) <= KEEP_BYTES:
                    (keep / f"{ext[1:]}-{h}{ext}").write_bytes(case)
                else:  # only the recipe: --replay makes the case again
                    note += (
                        f"({len(case)} bytes, not kept: benchmarks/fuzz.py --replay this file)\n"
                    )
                (keep / f"{ext[1:]}-{h}.txt").write_text(note, encoding="utf-8")
                print(f"  crasher {ext[1:]}-{h}{ext}: {out.bad}", file=sys.stderr, flush=True)
            if time.monotonic() > next_report:
                report(counts, slow, found, keep, t_start, seed, formats, final=False)
                next_report += 120
    report(counts, slow, found, keep, t_start, seed, formats, final=True)
    return 1 if found else 0


def report(counts, slow, found, keep, t_start, seed, formats, *, final: bool) -> None:
    """Print the table (every two minutes while running, so a killed run still says
    what it found, and at the end)."""
    elapsed = time.monotonic() - t_start
    load = os.getloadavg()[0]
    cols = ["cases", "read", "apply", "draw", "exit 0", "exit 1", "exit 2", "exit 3", "hang"]
    cols += ["ill-typed", "wall > 10 s", "unmade"]
    print(
        f"fuzz campaign{'' if final else ' (running)'}: {elapsed / 60:.1f} min, seed {seed}, "
        f"load average {load:.1f} on {os.cpu_count()} cores"
    )
    print()
    print("| format | " + " | ".join(cols) + " |")
    print("|---|" + "---:|" * len(cols))
    total: Counter = Counter()
    for ext in formats:
        total.update(counts[ext])
        print(f"| {ext} | " + " | ".join(str(counts[ext][c]) for c in cols) + " |")
    print("| all | " + " | ".join(str(total[c]) for c in cols) + " |")
    print()
    print(
        "slowest cases (CPU time, wall): "
        + ", ".join(
            f"{ext} from {n} {s:.2f} s ({w:.2f} s) (exit {c})" for s, w, ext, n, c, _ in slow
        )
    )
    if final:
        print("recipes of the three slowest (benchmarks/fuzz.py --replay a file holding one):")
        for *_, recipe in slow[:3]:
            print(f"  {recipe}")
    print(f"crashers kept: {found} (in {keep})", flush=True)


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--minutes", type=float, default=10.0)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--formats", nargs="+", default=sorted(COMMANDS), choices=sorted(COMMANDS))
    ap.add_argument(
        "--keep",
        type=Path,
        default=Path(tempfile.gettempdir()) / "fuzz-keep",
        help="where crashers go (default: the temporary directory's fuzz-keep; copy the "
        "fixed small ones into tests/fuzz/regressions)",
    )
    ap.add_argument(
        "--commands",
        nargs="+",
        default=["read", "read", "apply", "draw"],
        choices=["read", "apply", "draw"],
        help="commands drawn per case ('read' = info / check; repeat one to weight it)",
    )
    ap.add_argument(
        "--replay",
        nargs="+",
        type=Path,
        metavar="TXT",
        help="make the cases of these recipes (crashers' .txt files) again and run them",
    )
    ap.add_argument(
        "--memory-gb",
        type=float,
        default=8.0,
        help="address-space cap of the campaign (RLIMIT_AS): a case exhausting it is an "
        "'out of memory' refusal, kept as a crasher, instead of the machine's OOM killer",
    )
    args = ap.parse_args(argv)
    cap = int(args.memory_gb * 2**30)
    resource.setrlimit(resource.RLIMIT_AS, (cap, cap))
    if args.replay:
        return replay(args.replay)
    return campaign(args.minutes, args.seed, args.formats, args.keep, args.commands)


if __name__ == "__main__":
    sys.exit(main())
