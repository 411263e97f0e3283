"""Benchmark (not a test): saving one edit into a large CRLF models file grows linearly with the
file (issue 23 §2: the line-ending diff was quadratic, 4× the models took 7× the time).

    python benchmarks/bench_save.py [--repeat 5] [--models 500,2000]

Each file holds N small general systems (``A``, ``B``, two poles; about 65 bytes a model, CRLF
endings, 2,000 models ≈ 130 KB); one model's poles are edited and
:func:`thesis1.model.store.save_edits` saves it (the pipeline: lock, read, merge, endings,
check, atomic write), then the edit is undone by the next save. The sizes are interleaved
(A B A B …) so that they share the machine's noise; the figure is the ratio of the medians to
the ratio of the sizes (1 is linear; the old code gave about 1.75 at 4×). Also: the line-ending
alignment alone (:func:`thesis1.io.keep_line_endings`), the step that was quadratic.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

from _common import median

from thesis1.io import keep_line_endings
from thesis1.model import load_models
from thesis1.model.read import decode_models
from thesis1.model.store import Edit, save_edits


def big_file(folder: Path, n: int) -> Path:
    path = folder / f"m{n}.toml"
    path.write_bytes("".join(f'[[model]]\r\nname = "m{i:04d}"\r\nA = [[0, 1], [0, 0]]\r\n'
                             f'B = [[0], [1]]\r\npoles = [-1, -2]\r\n\r\n'
                             for i in range(n)).encode())
    return path


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=5)
    ap.add_argument("--models", default="500,2000")
    args = ap.parse_args()
    sizes = [int(x) for x in args.models.split(",")]
    with tempfile.TemporaryDirectory() as tmp:
        cases = {}
        for n in sizes:
            path = big_file(Path(tmp), n)
            models = load_models(path)
            m = models[n // 2]
            edited = m.with_values(poles=[-3, -4])
            cases[n] = (path, Edit(m, edited), Edit(edited, m))
        saves = {n: [] for n in sizes}
        endings = {n: [] for n in sizes}
        for _ in range(args.repeat):
            for n in sizes:
                path, forth, back = cases[n]
                t0 = time.perf_counter()
                save_edits(path, [forth])
                saves[n].append(time.perf_counter() - t0)
                save_edits(path, [back])
                raw = path.read_bytes().decode()
                text = decode_models(path.read_bytes())
                out = text.replace('poles = [-1, -2]', 'poles = [-3, -4]', 1)
                t0 = time.perf_counter()
                keep_line_endings(raw, out)
                endings[n].append(time.perf_counter() - t0)
    small, large = sizes[0], sizes[-1]
    print("| models | save (s) | line endings (s) |")
    print("| ---: | ---: | ---: |")
    for n in sizes:
        print(f"| {n} | {median(saves[n]):.3f} | {median(endings[n]):.4f} |")
    grow = large / small
    print(f"\n{grow:g}× the models: the save took {median(saves[large]) / median(saves[small]):.2f}×"
          f" the time ({median(saves[large]) / median(saves[small]) / grow:.2f} of linear), "
          f"the line endings {median(endings[large]) / median(endings[small]):.2f}×")


if __name__ == "__main__":
    main()
