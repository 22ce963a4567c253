"""Two decimations in two Python threads against one, through the Python API.

One line a case: the fastest of RUNS (3) runs of one decimation, of two in
sequence and of two in two threads, and the ratio of the threaded pair to one.
Under a GIL held through the call the pair would take twice one; released,
what one decimation leaves of the cores is used by the other.

    PYTHONPATH=build/python /usr/bin/python3 bench/python_threads.py [DETAIL=0.3] [FRACTION=0.01]
"""
import os
import sys
import tempfile
import threading
import time

import panoprep


def fastest(fn, runs):
    best = float("inf")
    for _ in range(runs):
        t = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t)
    return best


def main():
    detail = float(sys.argv[1]) if len(sys.argv) > 1 else 0.3
    fraction = float(sys.argv[2]) if len(sys.argv) > 2 else 0.01
    runs = int(os.environ.get("RUNS", "3"))
    d = tempfile.mkdtemp()
    dense_path, _, layout_path, _ = panoprep.write_sample(d, detail=detail, reference_width=0)
    dense = panoprep.load(dense_path)
    layout = panoprep.Layout.load(layout_path)
    faces = max(4, int(fraction * dense.face_count))

    def one():
        panoprep.decimate(dense, faces=faces, layout=layout)

    def two_threads():
        ts = [threading.Thread(target=one) for _ in range(2)]
        for t in ts:
            t.start()
        for t in ts:
            t.join()

    t1 = fastest(one, runs)
    t_seq = fastest(lambda: (one(), one()), runs)
    t_par = fastest(two_threads, runs)
    print(f"decimate {dense.face_count} -> {faces} faces: one {t1:.3f} s, two in sequence {t_seq:.3f} s, "
          f"two in two threads {t_par:.3f} s = {t_par / t1:.2f}x one ({os.cpu_count()} cores)")


if __name__ == "__main__":
    main()
