"""test_mmread.py - the Matrix Market files written by granflow_fem.h (gf_fem_matrix_write_mm)
read back with scipy.io.mmread equal to the matrix.

tests/test_linalg.c (run before the Python tests by tests/run.sh) writes, for a non-symmetric
and a symmetric (skyline LDL^T storage, both triangles written) FE matrix:
  build/tests/linalg_<kind>.mtx    through the library's Matrix Market writer
  build/tests/linalg_<kind>.dense  n, then the n*n entries row by row (%.17g) read back by
                                   gf_fem_matrix_get, independent of the Matrix Market writer.
Both carry %.17g decimal values, which round-trip doubles exactly, so the comparison is exact
(tolerance 0)."""
import os
import sys

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..")

try:
    import numpy as np
    import scipy.io
except ImportError as e:  # Debian: python3-numpy python3-scipy
    print("skipped: test_mmread (numpy/scipy missing: %s)" % e)
    sys.exit(0)

failed = 0
for kind in ("nonsym", "sym"):
    mtx = os.path.join(ROOT, "build", "tests", "linalg_%s.mtx" % kind)
    dense = os.path.join(ROOT, "build", "tests", "linalg_%s.dense" % kind)
    name = "mmread_%s" % kind
    if not (os.path.exists(mtx) and os.path.exists(dense)):
        print("not ok - %s (%s or %s missing: tests/test_linalg.c writes them)" % (name, mtx, dense))
        failed += 1
        continue
    with open(dense) as f:
        vals = [float(t) for t in f.read().split()]
    n = int(vals[0])
    ref = np.array(vals[1:], dtype=float).reshape(n, n)
    a = scipy.io.mmread(mtx)
    a = a.toarray() if hasattr(a, "toarray") else np.asarray(a)
    problems = []
    if a.shape != (n, n):
        problems.append("shape %s, expected %s" % (a.shape, (n, n)))
    else:
        diff = np.abs(a - ref).max()
        if diff != 0.0:
            problems.append("max |mmread - dense| = %.3g (expected exact)" % diff)
        if kind == "sym" and np.abs(a - a.T).max() != 0.0:
            problems.append("symmetric matrix read back non-symmetric")
        if kind == "nonsym" and np.abs(a - a.T).max() == 0.0:
            problems.append("non-symmetric matrix read back symmetric")
    if problems:
        print("not ok - %s: %s" % (name, "; ".join(problems)))
        failed += 1
    else:
        print("ok - %s (n = %d, nnz = %d)" % (name, n, int(np.count_nonzero(a))))
sys.exit(1 if failed else 0)
