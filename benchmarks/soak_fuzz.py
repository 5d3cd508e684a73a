"""The long soak of tests/test_fuzz.py: tens of thousands of generated inputs, counted per category and outcome.

The same generators and the same property as the test (it imports
``tests/test_fuzz.py``), driven by ``random.Random(seed)`` instead of
hypothesis, at a size no test suite can afford:

* ``--docs`` mutated grasp documents through ``load_grasp`` + ``analyze`` (in-process);
* ``--files`` of them through ``python -m graspstab analyze`` (``cli.main`` in-process, text and ``--json``);
* ``--commands`` argument sets of ``example``, ``critical``, ``map``, ``table1`` and ``figures``;
* every exercise checker with every answer of ``ANSWERS``, ``--answer-rounds`` times
  (plus random numbers and sets).

It prints a table: for each category, how many inputs, and what they gave
(rejected in one line, or the kind of verdict); and every failure (an input
on which the property does not hold), with its seed and index so that it can
be re-made.  Exit status 1 when there is any failure.

    python benchmarks/soak_fuzz.py [--docs 20000] [--files 1000] [--commands 300] [--seed 1]
"""

from __future__ import annotations

import argparse
import collections
import importlib.util
import random
import sys
import tempfile
import time
import traceback
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def _fuzz_module():
    spec = importlib.util.spec_from_file_location("test_fuzz", ROOT / "tests" / "test_fuzz.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    return module


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--docs", type=int, default=20000, help="grasp documents in-process (default 20000)")
    ap.add_argument("--files", type=int, default=1000, help="grasp files through the command line (default 1000)")
    ap.add_argument("--commands", type=int, default=300, help="argument sets of the other commands (default 300)")
    ap.add_argument("--answer-rounds", type=int, default=3, help="rounds over exercises x answers (default 3)")
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args(argv)

    fz = _fuzz_module()
    counts = collections.defaultdict(collections.Counter)  # (part, category) -> outcome -> n
    failures = []
    start = time.perf_counter()

    def record(part, category, index, fn, *a):
        try:
            outcome = fn(*a)
        except Exception as exc:  # noqa: BLE001 - a failure of the property, kept with its reproducer
            outcome = "FAILED"
            failures.append((part, category, index, f"{type(exc).__name__}: {str(exc)[:300]}",
                             traceback.format_exc(limit=-3)))
        counts[(part, category)][outcome] += 1

    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        rnd = random.Random(args.seed)
        for i in range(args.docs):
            category, payload = fz.generate(rnd)
            record("load_grasp + analyze", category, i, fz.check_outcome, payload, folder)
        rnd = random.Random(args.seed + 1)
        for i in range(args.files):
            category, payload = fz.generate(rnd)
            if not isinstance(payload, bytes):
                payload = fz._text(payload).encode() if not fz._deep(payload) else b"[" * 3000 + b"]" * 3000
            record("command line: analyze", category, i, fz.analyze_file_on_the_command_line, payload, folder,
                   i % 2 == 1)
        rnd = random.Random(args.seed + 2)
        for i in range(args.commands):
            argv_ = fz.other_command(rnd, figures=True)
            record("command line: other commands", argv_[0], i, fz.check_other_command, argv_, folder)
        rnd = random.Random(args.seed + 3)
        for r in range(args.answer_rounds):
            answers = list(fz.ANSWERS) + [rnd.uniform(-1e3, 1e3), 10.0 ** rnd.uniform(-300, 300),
                                          {rnd.randint(-3, 9) for _ in range(rnd.randint(0, 7))},
                                          [rnd.uniform(-1, 1) for _ in range(rnd.randint(0, 3))]]
            for eid in fz.EXERCISES:
                for k, answer in enumerate(answers):
                    record("exercises.check", eid, (r, k), fz.check_answer, eid, answer)
    elapsed = time.perf_counter() - start

    total = sum(sum(c.values()) for c in counts.values())
    print(f"soak: {total} inputs in {elapsed:.0f} s (seed {args.seed}); {len(failures)} failures")
    part = None
    for (p, category), outcomes in sorted(counts.items()):
        if p != part:
            part = p
            n = sum(sum(c.values()) for (q, _), c in counts.items() if q == p)
            print(f"\n{p}: {n}")
        gave = ", ".join(f"{k} {v}" for k, v in sorted(outcomes.items(), key=lambda kv: -kv[1]))
        print(f"  {category:24s} {sum(outcomes.values()):6d}: {gave}")
    for p, category, index, what, where in failures[:20]:
        print(f"\nFAILED {p} / {category} #{index}: {what}\n{where}")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
