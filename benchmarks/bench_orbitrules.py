"""Orbit-variable rules (issue 9) beside jerboapy's shipped rules, on the same inputs.

Run: ``python benchmarks/bench_orbitrules.py [--quick] [--no-peer] [--repeat R] [--clock cpu|wall]``.

Times are CPU time of the timing process (``time.process_time``, on jerboapy's side too)
unless ``--clock wall`` (``time.perf_counter``, the old clock): the machine is shared, and
CPU time does not count the time other processes hold the cores.  Every table is followed
by the machine load (``os.getloadavg()``) when it was measured and its best-of-R.

Workloads (3-G-maps; the same darts, links and positions on both sides):

- **Menger** — jerboapy's shipped ``Menger3D`` and ``gmaprewrite``'s ``menger`` rule
  (``orbitrules/library/menger.orules``): one application on the whole component of a
  unit cube, then again on the result (levels 1, 2, 3: 960, 19 200, 384 000 darts);
- **Doo–Sabin** — shipped ``DooSabin3D`` and ``doo_sabin_3d`` on the cube, levels 1–3
  (4 in full runs);
- **sewing** — K unit cubes in a row: SewA3 of the K − 1 shared faces (hooks given),
  then UnSewA3 of them; ours one application per pair (a single application on a small
  orbit runs its shape plan on the engine, :mod:`gmaprewrite.orbitrules.plans`) and one
  batch (:func:`gmaprewrite.orbitrules.apply_batch`); one by one with the engine's
  compiled tier (:mod:`gmaprewrite.engine.jit`, numba: compiled in the warm-up, its
  compile time per plan printed) and with its Python tier.  A second table gives the
  cost of one application (µs) of the one-by-one rows, side by side.  These rows take the
  best of ``max(R, 3)`` rounds on both sides (they last milliseconds: load noise), a
  round being ours one by one, ours as batches and jerboapy's run, so that a burst of
  load spoils one round, not all; each of these timings follows its own untimed warm-up:
  the same sewings and unsewings once on a throwaway row, the same way (one by one, as a
  batch, and in jerboapy's subprocess before its timed loop), so no side is timed cold
  after the other's run;
- **single applications** (ours only) — triangulate, cone, insert a vertex on every
  face of a grid one after another; extrude, cone, triangulate, insert a vertex on one
  face of each cube of a row: µs per application, best of ``max(R, 3)`` runs, with the
  engine's compiled tier and with its Python tier.

Columns: jerboapy seconds (from Python), ours with numpy expression evaluation
(``vectorise="auto"``, the default), ours evaluating each orbit's expression in Python
(``vectorise=False``: the same work as jerboapy's Python callbacks), and the ratios
jerboapy / ours.

jerboapy is installed in its own virtual environment (``benchmarks/peers/_venv.py``:
``python -m venv`` + ``pip install jerboapy numpy``) and runs in a subprocess; it is never
imported by the library.  Its shipped extension package (jerboapy_ext 0.5.396) does not
run as shipped against its own binary, so the peer script applies the smallest shims
that let the shipped rules run, and prints them: stub modules for its viewer imports
(pyvista, tqdm); ``Orbit(...)(gmap, dart)`` returns a set where ``collect…`` index it
(a sorted list is returned); ``Point3.middle`` is called with two points where it takes
a list, and ``Point3.sum`` is missing; the expression context of *created* nodes has an
invalid ``leftdart`` (the callbacks receive a context whose ``leftdart`` is the row's hook
dart, ``leftpattern[0]``).  A Python exception in a jerboapy callback aborts its process,
so each workload runs in its own subprocess.  If jerboapy cannot be installed or run,
the reason is printed and only our columns are shown.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from gmaprewrite.engine import jit_after  # noqa: E402
from gmaprewrite.gmap.build import cube  # noqa: E402
from gmaprewrite.orbitrules import apply, apply_batch, load_orbit_library  # noqa: E402
from tests.orbitrules._kit import cubes_row, sewing_pairs  # noqa: E402

LIB = load_orbit_library()
CLOCK = time.process_time
"""The clock of our side (``--clock``); the peer script is given the same one."""
CLOCK_NAME = "cpu"

PEER_SCRIPT = r"""
import json, sys, time, types
for _m in ("pyvista", "tqdm"):
    sys.modules.setdefault(_m, types.ModuleType(_m))
sys.modules["tqdm"].tqdm = lambda x, **k: x
import jerboapy as jb
import jerboapy_ext.rules as jr
import jerboapy_ext.utils as ju
from jerboapy_ext import Color4, Point3

# -- shims (see the benchmark's docstring) --------------------------------------------
_Orbit = jb.Orbit
ju.Orbit = lambda tab: (lambda g, d: sorted(_Orbit(tab)(g, d.id if hasattr(d, "id") else d)))
_middle = Point3.middle
Point3.middle = staticmethod(lambda *p: _middle(list(p)) if len(p) > 1 else _middle(p[0]))
if not hasattr(Point3, "sum"):
    def _psum(points):
        out = Point3(0, 0, 0)
        for p in points:
            out = out + p
        return out
    Point3.sum = staticmethod(_psum)

class Ctx:
    __slots__ = ("_c", "gmap", "leftdart")
    def __init__(self, c):
        self._c = c
        self.gmap = c.gmap
        self.leftdart = c.leftpattern[0]
    def __getattr__(self, k):
        return getattr(self._c, k)

for _k in [x for x in dir(jb) if x.startswith("Expr3DEbd")]:
    def _mk(cls=getattr(jb, _k)):
        return lambda name, fun: cls(name, lambda c, fun=fun: fun(Ctx(c)))
    setattr(jr, _k, _mk())

task, args = sys.argv[1], json.loads(sys.argv[2])
clock = time.perf_counter if args.get("clock") == "wall" else time.process_time
data = json.load(open(args["cube"]))
mod = jb.Modeler3D()

def cubes(g, k):
    n = len(data["pos"])
    darts = g.make_darts(n * k)
    for c in range(k):
        off = n * c
        for i, row in enumerate(data["alpha"]):
            for d, e in enumerate(row):
                if d <= e:
                    g.linkAlpha(i, darts[off + d], darts[off + e])
        for d in range(n):
            p = data["pos"][d]
            x = darts[off + d]
            x.ebd123["pos"] = Point3(p[0] + c, p[1], p[2])
            x.ebd01["normal"] = Point3(0, 0, 1)
            x.ebd01["color"] = Color4.GRAY
            x.ebd["orient"] = data["orient"][d]
    return darts

out = {}
if task in ("menger", "doosabin"):
    rule = jr.rule_subdivision_Menger3D() if task == "menger" else jr.rule_subdivision_DooSabin3D()
    g = mod.make_gmap()
    cubes(g, 1)
    times = []
    for _ in range(args["levels"]):
        t = clock()
        g.apply(rule, [0])
        times.append(clock() - t)
    out = {"seconds": times, "darts": g.size()}
elif task == "sew":
    sew, unsew = jr.rule_sew_SewA3(), jr.rule_sew_UnSewA3()
    # warm-up as on our side: the same sewings and unsewings once, untimed, on a throwaway row
    w = mod.make_gmap()
    cubes(w, args["k"])
    for a, b in args["pairs"]:
        w.apply(sew, [a, b])
    for a, _b in args["pairs"]:
        w.apply(unsew, [a])
    g = mod.make_gmap()
    cubes(g, args["k"])
    t = clock()
    for a, b in args["pairs"]:
        g.apply(sew, [a, b])
    t1 = clock() - t
    t = clock()
    for a, _b in args["pairs"]:
        g.apply(unsew, [a])
    t2 = clock() - t
    out = {"sew": t1, "unsew": t2, "darts": g.size()}
print(json.dumps(out))
"""


def cube_file() -> Path:
    M = cube(dim=3)
    data = {
        "alpha": M.alphas().tolist(),
        "pos": [[float(c) for c in M.label(d, "pos").coords] for d in range(len(M))],
        "orient": [bool(x) for x in M.orientation()],
    }
    p = Path(tempfile.gettempdir()) / "gmaprewrite_bench_cube.json"
    p.write_text(json.dumps(data))
    return p


class Peer:
    """jerboapy in its own venv, one subprocess per workload."""

    def __init__(self, enabled: bool):
        self.py = None
        self.reason = ""
        if not enabled:
            self.reason = "disabled (--no-peer)"
            return
        try:
            sys.path.insert(0, str(ROOT / "benchmarks" / "peers"))
            import _venv  # the project's peer venvs

            self.py = _venv.ensure("jerboapy", log=lambda m: print(m, flush=True))
        except Exception as exc:  # no network, no wheel, no venv module…
            self.reason = f"jerboapy could not be installed: {exc}"
            return
        self.script = Path(tempfile.gettempdir()) / "gmaprewrite_bench_jerboapy.py"
        self.script.write_text(PEER_SCRIPT)
        self.cube = str(cube_file())

    def run(self, task: str, timeout: float = 900, **args):
        if self.py is None:
            return None, self.reason
        args["cube"] = self.cube
        args["clock"] = CLOCK_NAME
        try:
            r = subprocess.run(
                [str(self.py), str(self.script), task, json.dumps(args)],
                capture_output=True,
                text=True,
                timeout=timeout,
            )
        except subprocess.TimeoutExpired:
            return None, f"timed out after {timeout:.0f} s"
        lines = [x for x in r.stdout.splitlines() if x.startswith("{")]
        if r.returncode or not lines:
            tail = " | ".join((r.stderr or r.stdout).strip().splitlines()[-2:])
            return None, f"jerboapy exited with {r.returncode}: {tail}"
        return json.loads(lines[-1]), ""


def load() -> str:
    """The machine load now (1, 5, 15 minutes), for the table headers."""
    a, b, c = os.getloadavg()
    return f"[load {a:.1f} / {b:.1f} / {c:.1f}]"


def best(f, repeat: int) -> float:
    out = []
    for _ in range(repeat):
        out.append(f())
    return min(out)


def ours_levels(rule_name: str, levels: int, vectorise, repeat: int) -> tuple[list[float], int]:
    times: list[list[float]] = []
    size = 0
    for _ in range(repeat):
        M = cube(dim=3)
        ts = []
        for _lvl in range(levels):
            t = CLOCK()
            apply(LIB[rule_name], M, 0, vectorise=vectorise)
            ts.append(CLOCK() - t)
        times.append(ts)
        size = len(M)
    return [min(t[k] for t in times) for k in range(levels)], size


def single_applications(w: int, k: int, reps: int) -> None:
    """Other single applications (ours only), one after another on one map: every face
    of a w × w grid (its bottom edge for insert_vertex), one face of each of k cubes;
    µs per application, the best of *reps* runs (each on a fresh copy, the rule's
    caches warm)."""
    from gmaprewrite.data.paper import Vector
    from gmaprewrite.gmap.build import grid_quads

    grid, row = grid_quads(w, w), cubes_row(k)
    faces, cubes = [8 * f for f in range(w * w)], [48 * c for c in range(k)]
    v2, v3 = {"v": Vector(0.5, 0.5)}, {"v": Vector(0.5, 0.5, 0.25)}
    work = [
        ("triangulate a quad", "triangulate", grid, faces, None),
        ("cone a quad", "cone_face", grid, faces, v2),
        ("insert a vertex (2D edge)", "insert_vertex", grid, faces, None),
        ("extrude a cube face", "extrude_3d", row, cubes, v3),
        ("cone a cube face", "cone_3d", row, cubes, v3),
        ("triangulate a cube face", "triangulate_3d", row, cubes, None),
        ("insert a vertex (3D edge)", "insert_vertex_3d", row, cubes, None),
    ]
    head = (
        f"{'one application (µs), ours':32} {'darts':>8} {'count':>8} {'compiled':>9} {'Python':>9}"
    )
    print(head)
    print("-" * len(head))
    for label, name, base, hooks, params in work:
        row = []
        for mode in (0, None):  # the compiled tier (kernels built here), the Python tier
            with jit_after(mode):
                for _ in range(2):  # warm: plans, shapes and generated code of these matches
                    apply(LIB[name], base.copy(), hooks[0], params)
                    apply(LIB[name], base.copy(), hooks[-1], params)
                best_t = float("inf")
                for _ in range(max(reps, 3)):
                    M = base.copy()
                    M.reserve(4 * len(M))
                    t = CLOCK()
                    for h in hooks:
                        apply(LIB[name], M, h, params)
                    best_t = min(best_t, CLOCK() - t)
            row.append(best_t / len(hooks) * 1e6)
        print(f"{label:32} {len(base):8d} {len(hooks):8d} {row[0]:9.1f} {row[1]:9.1f}")


def fmt(x):
    return "—" if x is None else f"{x:9.4f}"


def ratio(a, b):
    return "—" if a is None or b is None or b == 0 else f"{a / b:8.1f}×"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="smaller sizes")
    ap.add_argument("--no-peer", action="store_true", help="do not install or run jerboapy")
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument(
        "--clock",
        choices=["cpu", "wall"],
        default="cpu",
        help="CPU time (time.process_time, default) or wall-clock time (time.perf_counter)",
    )
    a = ap.parse_args()
    global CLOCK, CLOCK_NAME
    CLOCK_NAME = a.clock
    CLOCK = time.perf_counter if a.clock == "wall" else time.process_time
    clock = "wall-clock time" if a.clock == "wall" else "CPU time"
    peer = Peer(not a.no_peer)
    if peer.reason:
        print(f"jerboapy: {peer.reason}")
    print(
        "jerboapy side: shipped rules of jerboapy_ext 0.5.396 with the shims listed in the docstring"
    )
    print(f"best of {a.repeat} (sewing rows: of {max(a.repeat, 3)}); {clock} (--clock); {load()}")
    print()
    head = f"{'workload':32} {'darts':>8} {'jerboapy s':>10} {'ours s':>9} {'ratio':>9} {'ours, no numpy':>14} {'ratio':>9}"
    print(head)
    print("-" * len(head))
    levels = {"menger": 2 if a.quick else 3, "doosabin": 2 if a.quick else 4}
    for task, name in (("menger", "menger"), ("doosabin", "doo_sabin_3d")):
        n = levels[task]
        apply(LIB[name], cube(dim=3), 0)  # warm-up
        fast, _ = ours_levels(name, n, "auto", a.repeat)
        slow, _ = (
            ours_levels(name, n, False, a.repeat)
            if n <= 3
            else ours_levels(name, 3, False, a.repeat)
        )
        jb, why = peer.run(task, levels=n)
        sizes = []
        M = cube(dim=3)
        for _ in range(n):
            apply(LIB[name], M, 0)
            sizes.append(len(M))
        for lvl in range(n):
            j = jb["seconds"][lvl] if jb else None
            s = slow[lvl] if lvl < len(slow) else None
            print(
                f"{task + ' level ' + str(lvl + 1):32} {sizes[lvl]:8d} {fmt(j)} {fmt(fast[lvl])} {ratio(j, fast[lvl])} {fmt(s):>14} {ratio(j, s)}"
            )
        if why:
            print(f"  jerboapy: {why}")
    print(f"  {load()} best of {a.repeat} (ours; jerboapy: one run per level), {clock}")
    k = 50 if a.quick else 1000
    M = cubes_row(k)
    pairs = sewing_pairs(M, k)
    warm = M.copy()  # first calls import and compile; time the steady state
    with jit_after(None):
        apply(LIB["sew_a3_3d"], warm, list(pairs[0]))
        apply(LIB["unsew_a3_3d"], warm, pairs[0][0])
        apply_batch(LIB["sew_a3_3d"], warm, pairs[1:3])
        apply_batch(LIB["unsew_a3_3d"], warm, [x for x, _ in pairs[1:3]])
    with jit_after(0):  # the compiled tier's kernels (the Python tier without numba)
        warm = M.copy()
        apply(LIB["sew_a3_3d"], warm, list(pairs[0]))
        apply(LIB["unsew_a3_3d"], warm, pairs[0][0])
    tiers = {
        key: [(b.plan.name, b.tier) for b in e._bound.values()]
        for key, e in warm.lowlevel().state.items()
        if isinstance(key, str) and key.startswith("engine")
    }
    compiled = [t for ts in tiers.values() for t in ts if t[1] == "compiled"]
    seconds = {}
    if compiled:
        from gmaprewrite.engine.jit import compile_seconds  # (imports numba)

        seconds = compile_seconds()
    # the sewing rows are short: best of several rounds on both sides (load noise); a
    # round is ours one by one, ours as batches, then jerboapy's run (a subprocess of
    # about a second), so that a burst of load on the shared machine (another process on
    # the same core inflates CPU time too, up to 2x for seconds) spoils one round, not all
    reps = max(a.repeat, 3)
    t_sew = t_unsew = b_sew = b_unsew = p_sew = p_unsew = float("inf")
    js = ju = None
    why = ""
    for _ in range(reps):
        # caches warm again after the previous round's jerboapy subprocess (which warms
        # up the same way in its process): the same applications, untimed, on a throwaway copy
        for mode in (0, None):
            with jit_after(mode):
                w = M.copy()
                for x, y in pairs:
                    apply(LIB["sew_a3_3d"], w, [x, y])
                for x, _y in pairs:
                    apply(LIB["unsew_a3_3d"], w, x)
        with jit_after(0):
            seq = M.copy()
            t = CLOCK()
            for x, y in pairs:
                apply(LIB["sew_a3_3d"], seq, [x, y])
            t_sew = min(t_sew, CLOCK() - t)
            t = CLOCK()
            for x, _y in pairs:
                apply(LIB["unsew_a3_3d"], seq, x)
            t_unsew = min(t_unsew, CLOCK() - t)
        with jit_after(None):
            seq = M.copy()
            t = CLOCK()
            for x, y in pairs:
                apply(LIB["sew_a3_3d"], seq, [x, y])
            p_sew = min(p_sew, CLOCK() - t)
            t = CLOCK()
            for x, _y in pairs:
                apply(LIB["unsew_a3_3d"], seq, x)
            p_unsew = min(p_unsew, CLOCK() - t)
        # the batch path's code and data warm again after the one-by-one rows: the same
        # batches once, untimed, on a throwaway copy (as the one-by-one rows above)
        w = M.copy()
        apply_batch(LIB["sew_a3_3d"], w, pairs)
        apply_batch(LIB["unsew_a3_3d"], w, [x for x, _ in pairs])
        bat = M.copy()
        t = CLOCK()
        apply_batch(LIB["sew_a3_3d"], bat, pairs)
        b_sew = min(b_sew, CLOCK() - t)
        t = CLOCK()
        apply_batch(LIB["unsew_a3_3d"], bat, [x for x, _ in pairs])
        b_unsew = min(b_unsew, CLOCK() - t)
        if why:
            continue
        jb, why = peer.run("sew", k=k, pairs=[list(p) for p in pairs])
        if jb:
            js = jb["sew"] if js is None else min(js, jb["sew"])
            ju = jb["unsew"] if ju is None else min(ju, jb["unsew"])
    print(
        f"{f'SewA3 x{k - 1} (one by one)':32} {len(M):8d} {fmt(js)} {fmt(t_sew)} {ratio(js, t_sew)}"
    )
    print(
        f"{f'SewA3 x{k - 1} (1 by 1, Python)':32} {len(M):8d} {fmt(js)} {fmt(p_sew)} {ratio(js, p_sew)}"
    )
    print(
        f"{f'SewA3 x{k - 1} (ours: one batch)':32} {len(M):8d} {fmt(js)} {fmt(b_sew)} {ratio(js, b_sew)}"
    )
    print(
        f"{f'UnSewA3 x{k - 1} (one by one)':32} {len(M):8d} {fmt(ju)} {fmt(t_unsew)} {ratio(ju, t_unsew)}"
    )
    print(
        f"{f'UnSewA3 x{k - 1} (1 by 1, Python)':32} {len(M):8d} {fmt(ju)} {fmt(p_unsew)} {ratio(ju, p_unsew)}"
    )
    print(
        f"{f'UnSewA3 x{k - 1} (ours: one batch)':32} {len(M):8d} {fmt(ju)} {fmt(b_unsew)} {ratio(ju, b_unsew)}"
    )
    if why:
        print(f"  jerboapy: {why}")
    print(f"  {load()} best of {reps}, {clock}")
    for key, ts in sorted(tiers.items()):
        print(f"  tiers ({key}): " + ", ".join(f"{name}: {tier}" for name, tier in ts))
    if compiled:
        print(
            "  compiled tier: kernel compile time per plan (once per process): "
            + ", ".join(f"{name} {sec:.2f} s" for name, sec in sorted(seconds.items()))
        )
    print()
    n = k - 1
    head2 = f"{'one application (µs)':32} {'darts':>8} {'jerboapy':>10} {'ours':>9} {'ratio':>9}"
    print(head2)
    print("-" * len(head2))
    for label, j, o in (
        ("SewA3", js, t_sew),
        ("SewA3 Python", js, p_sew),
        ("UnSewA3", ju, t_unsew),
        ("UnSewA3 Python", ju, p_unsew),
    ):
        jus = None if j is None else j / n * 1e6
        print(
            f"{label + f' (1 of {n}, 1 by 1)':32} {len(M):8d} "
            f"{'—' if jus is None else f'{jus:10.1f}'} {o / n * 1e6:9.1f} {ratio(jus, o / n * 1e6)}"
        )
    print(f"  {load()} best of {reps}, {clock}")
    print()
    single_applications(8 if a.quick else 16, 20 if a.quick else 60, reps)
    print(f"  {load()} best of {reps}, {clock}")
    print()
    print(f"Targets (issue 13) {load()} best of {reps}, {clock}")
    # one by one, the default engine keeps the faster tier: a promotion reached by counting
    # (JIT_AFTER applications) times both tiers for 2 x TRIAL applications and keeps the
    # one with the smaller median (engine.core._Trial); the verdict takes that tier
    kept = {
        "SewA3": ("compiled", t_sew) if t_sew <= p_sew else ("Python", p_sew),
        "UnSewA3": ("compiled", t_unsew) if t_unsew <= p_unsew else ("Python", p_unsew),
    }
    print(
        "  one by one: the faster tier, which the measured promotion keeps — "
        + ", ".join(f"{r}: {t}" for r, (t, _o) in kept.items())
    )
    for label, j, o in (
        ("SewA3 one by one at least as fast as jerboapy", js, kept["SewA3"][1]),
        ("UnSewA3 one by one at least as fast as jerboapy", ju, kept["UnSewA3"][1]),
        (f"SewA3 batch of {n} at least as fast as jerboapy", js, b_sew),
        (f"UnSewA3 batch of {n} at least as fast as jerboapy", ju, b_unsew),
    ):
        tag = "—" if j is None else ("met" if j >= o else "MISSED")
        print(f"  {label:<56}{ratio(j, o):>10}  {tag}")
    print()
    print("ratio = jerboapy seconds / ours (> 1: ours faster).  jerboapy's DooSabin3D collects")
    print("positions over the whole volume <0 1 2> for each vertex (quadratic); ours reads the")
    print("face and edge collects.")


if __name__ == "__main__":
    main()
