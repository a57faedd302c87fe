"""The bounded encoding of Theorem 1's conclusion: "H is an n-G-map".

Given a rule shape (:class:`~gmaprewrite.smt.shape.RuleShape`, match fixed to darts
0..|L|−1) and a :class:`~gmaprewrite.smt.encoding.BoundedGMap` G, the darts of H are
G's darts minus the deleted ones plus the added nodes of R, numbered N, N+1, …  H's
i-neighbour ``β_i`` is G's αi everywhere except at the nodes of R that have an R-arc of
label i (static targets).  When the adjacent-arc counts are right (static, decided by
the shape), H fails to be a G-map exactly when

- **symmetry** fails between two preserved darts (a kept G-arc and an R-arc that do not
  pair up) — the only place it can, since unmatched darts keep all their arcs; or
- an **ijij cycle** fails at a dart of R: an ⟨i j⟩-orbit of H without any dart of R is
  an orbit of G, and in a symmetric H where each dart has one arc per label (β
  involutions) (βi βj)² = id holds at one dart of an orbit iff at all of them.

So the violation formula has O(|R|) terms.  Paths are evaluated partially in Python:
a path that stays on R-arcs is decided without the solver.

Examples
--------
The 2-unsew of a single dart pair (breaks Thm 1) versus of a whole ⟨0⟩-orbit:

>>> import z3
>>> from gmaprewrite.category import Graph
>>> from gmaprewrite.smt.encoding import BoundedGMap
>>> from gmaprewrite.smt.shape import RuleShape
>>> L = Graph.undirected("ab", [("a", "b", 2)])
>>> R = Graph.undirected("ab", [("a", "a", 2), ("b", "b", 2)])
>>> shape = RuleShape.of(L, L.without(arcs=L.arcs), R, 2)
>>> M = BoundedGMap(8, 2)
>>> enc = TopologyEncoding(shape, M)
>>> s = z3.Solver(); s.add(M.axioms() + enc.match_constraints() + [enc.violation()])
>>> s.check()
sat
"""

from __future__ import annotations

from collections.abc import Hashable

import z3

from .encoding import BoundedGMap, _and_raw, _or_raw
from .shape import RuleShape

__all__ = ["Dart", "TopologyEncoding"]

Node = Hashable


class Dart:
    """A dart of H during partial evaluation: a node of R (static) or a bit-vector."""

    __slots__ = ("expr", "node")

    def __init__(self, node: Node | None = None, expr: z3.ExprRef | None = None) -> None:
        self.node = node
        self.expr = expr

    @property
    def static(self) -> bool:
        return self.expr is None


class TopologyEncoding:
    """H's structure for a rule shape on a bounded G (see the module docstring)."""

    def __init__(self, shape: RuleShape, M: BoundedGMap) -> None:
        self.shape = shape
        self.M = M
        self.h: dict[Node, int] = {}
        for x in shape.preserved:
            self.h[x] = shape.index[x]
        for k, x in enumerate(shape.added):
            self.h[x] = M.N + k
        self._static_by_label: dict[int, list[tuple[int, int]]] = {}
        for i in range(shape.n + 1):
            pairs = []
            for x in shape.R.nodes:
                y = shape.beta_static(x, i)
                if y is not None:
                    pairs.append((self.h[x], self.h[y]))
            self._static_by_label[i] = pairs
        self._node_of = {v: x for x, v in self.h.items()}

    # -- match -------------------------------------------------------------------------------
    def match_constraints(self) -> list[z3.BoolRef]:
        """G's arcs at the matched darts: the match is a morphism L → G."""
        s, M = self.shape, self.M
        return [M.E(i, s.index[x], s.index[y]) for (x, i), y in s.L_out.items()]

    # -- H's neighbours ----------------------------------------------------------------------
    def expr(self, d: Dart) -> z3.ExprRef:
        """The bit-vector dart number of d."""
        return self.M.val(self.h[d.node]) if d.static else d.expr  # type: ignore[return-value]

    def beta(self, i: int, d: Dart) -> Dart:
        """βi(d) in H, partially evaluated."""
        s, M = self.shape, self.M
        if d.static:
            y = s.beta_static(d.node, i)
            if y is not None:
                return Dart(node=y)
            return Dart(expr=M.P(i, s.index[d.node]))
        e = d.expr
        k = M.number(e)
        if k is not None:
            x = self._node_of.get(k)
            if x is not None:
                return self.beta(i, Dart(node=x))
            return Dart(expr=M.P(i, k))
        out = M.alpha(i, e)
        for src, dst in reversed(self._static_by_label[i]):
            out = z3.If(e == M.val(src), M.val(dst), out)
        return Dart(expr=out)

    def same(self, a: Dart, b: Dart) -> bool | z3.BoolRef:
        if a.static and b.static:
            return a.node == b.node
        return self.expr(a) == self.expr(b)

    # -- the violation -----------------------------------------------------------------------
    def symmetry_violations(self) -> list[bool | z3.BoolRef]:
        """Pairs of R nodes whose arc counts differ in the two directions."""
        s, M = self.shape, self.M
        out: list[bool | z3.BoolRef] = []
        pres = set(s.preserved)
        pairs: set[tuple[Node, Node, int]] = set()
        for (x, i), ts in s.R_out.items():
            for y in ts:
                if y != x:
                    pairs.add((x, y, i) if repr(x) <= repr(y) else (y, x, i))
        for x, i in s.kept:
            for y in s.preserved:
                if y != x and ((y, i) in s.kept or s.beta_static(y, i) == x):
                    pairs.add((x, y, i) if repr(x) <= repr(y) else (y, x, i))

        def count(x: Node, y: Node, i: int):
            c = sum(1 for t in s.R_out.get((x, i), ()) if t == y)
            if (x, i) in s.kept and y in pres:
                return c + z3.If(M.P(i, s.index[x]) == M.val(s.index[y]), 1, 0)
            return c

        for x, y, i in sorted(pairs, key=repr):
            a, b = count(x, y, i), count(y, x, i)
            if isinstance(a, int) and isinstance(b, int):
                if a != b:
                    out.append(True)
            else:
                out.append(a != b)
        return out

    def cycle_violations(self) -> list[bool | z3.BoolRef]:
        """For each dart of R and 0 ≤ i, i + 2 ≤ j ≤ n: βj βi βj βi ≠ id.

        The path is evaluated as a set of *leaves* with conditions: a leaf is a node of
        R (static) or an α-word of G from a preserved node y, reduced with G's axioms
        (αi αi = id, αi αj = αj αi) to one of αi(y), αj(y), αi αj(y) — so no If chain
        over the N darts is ever built.  A step from a word branches on whether it is
        one of the R darts with a static arc of that label.
        """
        s = self.shape
        out: list[bool | z3.BoolRef] = []
        for i in range(s.n + 1):
            for j in range(i + 2, s.n + 1):
                for x in s.R.nodes:
                    leaves: dict[tuple, object] = {("n", x): True}
                    for lab in (i, j, i, j):
                        leaves = self._step(leaves, lab, i, j)
                    terms = []
                    for leaf, cond in leaves.items():
                        ne = self._differs(leaf, x, i, j)
                        if ne is False:
                            continue
                        terms.append(_and_raw(cond, ne))
                    terms = [t for t in terms if t is not False]
                    if any(t is True for t in terms):
                        out.append(True)
                    elif terms:
                        out.append(z3.Or(terms) if len(terms) > 1 else terms[0])
        return out

    # word helpers: a word is a string over "i", "j" (reduced: "", "i", "j", "ij")
    def _word(self, y: Node, w: str, i: int, j: int) -> tuple | None:
        """The leaf of the G dart α_w(y), statically simplified; ``None`` if impossible."""
        s = self.shape
        labs = {"i": i, "j": j}
        while w:
            # try to consume a static letter (an L-arc of y) in either order for "ij"
            for pos in [0] if len(w) == 1 else [1, 0]:
                k = labs[w[pos]]
                t = s.L_out.get((y, k))
                if t is not None:
                    y, w = t, w[:pos] + w[pos + 1 :]
                    break
            else:
                break
        if not w:
            if y in s.deleted:
                return None
            return ("n", y)
        return ("w", y, w)

    def _word_is(self, y: Node, w: str, z: Node, i: int, j: int) -> z3.BoolRef:
        u, v = self.shape.index[y], self.shape.index[z]
        if w == "ij":
            return self.M.Q(i, j, u) == self.M.val(v)
        return self.M.E(i if w == "i" else j, u, v)

    def _step(self, leaves: dict, lab: int, i: int, j: int) -> dict:
        s = self.shape
        letter = "i" if lab == i else "j"
        out: dict[tuple, object] = {}

        def add(leaf: tuple | None, cond: object) -> None:
            if leaf is None or cond is False:
                return
            old = out.get(leaf, False)
            out[leaf] = _or_raw(old, cond)

        for leaf, cond in leaves.items():
            if leaf[0] == "n":
                x = leaf[1]
                t = s.beta_static(x, lab)
                if t is not None:
                    add(("n", t), cond)
                else:
                    add(self._word(x, letter, i, j), cond)
                continue
            _, y, w = leaf
            rest = cond
            for z in s.preserved:
                t = s.beta_static(z, lab)
                if t is None:
                    continue
                eq = self._word_is(y, w, z, i, j)
                add(("n", t), _and_raw(cond, eq))
                rest = _and_raw(rest, z3.Not(eq))
            add(self._word(y, _reduce(w, letter), i, j), rest)
        return out

    def _differs(self, leaf: tuple, x: Node, i: int, j: int) -> bool | z3.BoolRef:
        if leaf[0] == "n":
            return leaf[1] != x
        _, y, w = leaf
        if x not in self.shape.index or x in self.shape.deleted:
            return True  # an added dart is never a dart of G
        return z3.Not(self._word_is(y, w, x, i, j))

    def violation(self) -> z3.BoolRef:
        """H is not an n-G-map (given that a derivation exists)."""
        if self.shape.static:
            return z3.BoolVal(True)
        parts = self.symmetry_violations() + self.cycle_violations()
        if any(p is True for p in parts):
            return z3.BoolVal(True)
        parts = [p for p in parts if p is not False]
        return z3.Or(parts) if parts else z3.BoolVal(False)


def _reduce(w: str, letter: str) -> str:
    """Apply αletter on the left of the reduced word w (αi αj = αj αi, involutions)."""
    if w == "":
        return letter
    if w == "ij":
        return "j" if letter == "i" else "i"
    if w == letter:
        return ""
    return "ij"
