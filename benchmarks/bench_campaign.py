"""Benchmark of the campaign runner (gmaprewrite.smt.campaign) on a local Dask cluster.

Three measurements, each best of R (``--repeat``), with ``os.getloadavg()`` printed
before each (the machine is usually shared: a parallel speed-up needs free cores):

1. **Parallel efficiency** — 100 real jobs (census jobs, :mod:`proofs.census`: the
   checker and the bounded solver on every rule of one family and L, run without
   shortcuts or reduction) serially, then on a 2-worker ``LocalCluster`` (started before
   the clock: its start-up is printed apart), the two alternating R times.  Target: the
   cluster's time within 1.3× of the ideal serial / 2.  On a loaded machine the workers
   get less than two cores, so the Dask run is also compared with a perfect packing of
   its *own* job times on two workers (what the runner loses, the load's share removed).
2. **Dask overhead per job** — 200 empty ``call`` jobs on the same cluster: wall time
   per job, beside a bare Dask task (``submit`` + ``gather`` of ``i + 1``): the
   difference is the runner's own share.  Target ≤ 50 ms.
3. **Resume redundancy** — the 100 jobs with a results store in a child process on a
   2-worker cluster, killed once half the rows are in, then rerun to the end: the
   redundant work is the seconds of jobs started in the killed run *and* again in the
   rerun, over the serial seconds of all jobs.  Target ≤ 5 %.

Verdicts (census counts) of the serial and the Dask runs are compared: they must be
identical.  Every target gets a PASS/FAIL line, the load average is printed beside
each measurement, and the last line sums the verdicts up.

    python benchmarks/bench_campaign.py            # about 2–4 minutes on 2 cores
    python benchmarks/bench_campaign.py --repeat 3
"""

from __future__ import annotations

import argparse
import os
import signal
import sqlite3
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if str(ROOT) not in sys.path:
    sys.path.insert(0, str(ROOT))


def empty(i: int = 0) -> dict:
    """An empty campaign job (the overhead measurement)."""
    return {"verdict": "proved", "detail": "", "payload": None}


def census_work(n: int = 100) -> list:
    from proofs.census import census_jobs

    # jobs of real size (every R of one L through the checker and the solver: 1–3 s
    # each), not the never-applicable ones that take milliseconds
    fams = [(2, 0, 0), (1, 1, 1)]
    return census_jobs(2, 8, fams=fams, shortcut=False, mirror=False, reduce=False)[:n]


def load() -> str:
    a, b, c = os.getloadavg()
    return f"load average {a:.2f} {b:.2f} {c:.2f} on {os.cpu_count()} cores"


def _rows_in(db: Path) -> int:
    try:
        with sqlite3.connect(db) as c:
            return c.execute("SELECT count(*) FROM rows").fetchone()[0]
    except sqlite3.OperationalError:
        return 0


def child(store: str) -> None:
    from gmaprewrite.smt.campaign import run_campaign

    run_campaign(census_work(), workers=2, store=store)


def resume(repeat: int) -> tuple[float, int, int]:
    from gmaprewrite.smt.store import ResultStore

    best = (float("inf"), 0, 0)
    for _ in range(repeat):
        with tempfile.TemporaryDirectory() as d:
            db = Path(d) / "c.sqlite"
            cmd = [sys.executable, __file__, "--child", str(db)]
            p = subprocess.Popen(cmd, cwd=ROOT, stderr=subprocess.DEVNULL, start_new_session=True)
            total = len(census_work())
            while _rows_in(db) < total // 2 and p.poll() is None:
                time.sleep(0.05)
            os.killpg(p.pid, signal.SIGKILL)  # the campaign, its cluster and workers
            p.wait()
            subprocess.run(cmd, cwd=ROOT, check=True, stderr=subprocess.DEVNULL)
            with ResultStore(db) as st:
                rows = {r.key: r for r in st.rows()}
                runs = [r[0] for r in st.runs()]
                starts: dict[str, set[int]] = {}
                for key, _w, run, _t in st.attempts():
                    starts.setdefault(key, set()).add(run)
            twice = [k for k, rs in starts.items() if len(rs) > 1]
            redundant = sum(rows[k].seconds for k in twice if k in rows)
            work = sum(r.seconds for r in rows.values())
            frac = redundant / work if work else 0.0
            assert len(rows) == total and len(runs) == 2, "a row was lost"
            if frac < best[0]:
                best = (frac, len(twice), total)
    return best


def inc(i: int) -> int:
    """A bare Dask task (the floor of the overhead measurement)."""
    return i + 1


def verdict(ok: bool) -> str:
    return "PASS" if ok else "FAIL"


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=(__doc__ or "").splitlines()[0])
    ap.add_argument("--repeat", type=int, default=2, help="best of R (default 2)")
    ap.add_argument("--child", default=None, help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        child(args.child)
        return 0
    import distributed

    from gmaprewrite.smt.campaign import Job, run_campaign

    jobs = census_work()
    print(f"# campaign benchmark: {len(jobs)} census jobs; best of {args.repeat}")
    print(load())
    t = time.perf_counter()
    cluster = distributed.LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None, silence_logs=50
    )
    client = distributed.Client(cluster)
    client.run(lambda: __import__("proofs.census"))  # warm imports, like the serial run
    client.run(lambda: sys.path.insert(0, str(Path(__file__).parent)))
    print(f"cluster start-up (not counted): {time.perf_counter() - t:.2f} s")
    ok = True
    verdicts: list[str] = []
    try:
        serial = par = packed = par4 = float("inf")
        srows = drows = None
        for r in range(args.repeat):  # serial and Dask alternate: the same load for both
            print(f"  round {r + 1}: {load()}")
            t = time.perf_counter()
            srows = run_campaign(jobs, scheduler="serial")
            serial = min(serial, time.perf_counter() - t)
            t = time.perf_counter()
            drows = run_campaign(jobs, scheduler=client)
            wall = time.perf_counter() - t
            par = min(par, wall)
            # the same run against a perfect packing of its own job times on 2 workers:
            # what the runner loses, whatever the load did to the jobs themselves
            packed = min(packed, wall / (sum(x.seconds for x in drows) / 2))
            t = time.perf_counter()
            brows = run_campaign(jobs, scheduler=client, batch=4)
            par4 = min(par4, time.perf_counter() - t)
            ok &= [x.outcome() for x in brows] == [x.outcome() for x in srows]
        same = [x.outcome() for x in drows or []] == [x.outcome() for x in srows or []]
        ok &= same
        ratio = par / (serial / 2)
        print(
            f"serial: {serial:.2f} s (ideal on 2 workers: {serial / 2:.2f} s); "
            f"2 workers: {par:.2f} s = {ratio:.2f} × ideal (target ≤ 1.3: {verdict(ratio <= 1.3)})"
        )
        print(
            f"  against its own job times packed on 2 workers: {packed:.2f} × "
            f"({verdict(packed <= 1.3)}; the load's share removed)"
        )
        r4 = par4 / (serial / 2)
        print(
            f"  4 jobs per Dask task (batch=4): {par4:.2f} s = {r4:.2f} × ideal "
            f"({verdict(r4 <= 1.3)})"
        )
        print(f"  verdicts identical to serial: {verdict(same)}")
        verdicts += [
            f"speed-up {verdict(ratio <= 1.3)} (batch=4: {verdict(r4 <= 1.3)})",
            f"identical {verdict(same)}",
        ]
        print(load())
        n = 200
        empties = [Job("py:bench_campaign:empty", "call", 0, 10.0, (("i", i),)) for i in range(n)]
        over = raw = float("inf")
        for r in range(args.repeat):
            t = time.perf_counter()
            client.gather([client.submit(inc, i, pure=False) for i in range(n)])
            raw = min(raw, (time.perf_counter() - t) / n)
            t = time.perf_counter()
            erows = run_campaign(
                [Job(j.ref, j.check, r + 1, j.timeout, j.options) for j in empties],
                scheduler=client,
            )
            over = min(over, (time.perf_counter() - t) / n)
            ok &= all(x.verdict == "proved" for x in erows)
        print(
            f"dask overhead: {1000 * over:.1f} ms per job (target ≤ 50: {verdict(over <= 0.05)}); "
            f"a bare Dask task (submit + gather) {1000 * raw:.1f} ms, so the runner's own share "
            f"{1000 * max(over - raw, 0.0):.1f} ms"
        )
        verdicts.append(f"overhead {verdict(over <= 0.05)}")
    finally:
        client.close()
        cluster.close()
    print(load())
    frac, twice, total = resume(args.repeat)
    print(
        f"resume after a kill at half-way: {twice}/{total} jobs started twice, "
        f"{100 * frac:.1f} % redundant work (target ≤ 5 %: {verdict(frac <= 0.05)})"
    )
    verdicts.append(f"resume {verdict(frac <= 0.05)}")
    print(load())
    print("verdicts: " + ", ".join(verdicts))
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
