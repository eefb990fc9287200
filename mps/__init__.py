"""MPS near field (2D vertical plane) of flume-nest: see mps/model.py for the step, mps/kernels/ for the numba
kernels and their equations.

The kernels run on numba's OpenMP threads.  OpenMP threads spin while they wait by default, and on a machine whose
cores are shared (two runs at once, a sweep, a CI box) spinning threads starve each other: measured on the
3 200-particle dam break, 131 ms/step with spinning threads against 33 ms/step with ``OMP_WAIT_POLICY=PASSIVE``
(idle box: 5.9 against 7.8 ms/step on a small tank).  We therefore default to PASSIVE; set the variable yourself
before importing to choose otherwise.

On a dedicated (idle) machine, let the threads spin a little between the many short parallel regions of a step
(the AMG V-cycle has about ten per iteration): ``GOMP_SPINCOUNT=20000`` (libgomp honours it also under PASSIVE).
Measured 2026-12-12, 1 m x 2 m dam break at d0 = 0.01 m, first 0.06 s: 81.9 ms/step PASSIVE, 45.5 ms/step with
GOMP_SPINCOUNT=20000, 44.8 ms/step ACTIVE (82.9 on one thread); Koshizuka-Oka dam break, idle: 36.4 against
15.3 ms/step, but with another job on the box 19.3 (PASSIVE) against 59.2 ms/step (spinning).  The benchmarks
set GOMP_SPINCOUNT=20000 (they are meant for an idle box); the library does not.

Memory allocation is not worth tuning: glibc's malloc kept from returning large blocks to the system
(``MALLOC_MMAP_THRESHOLD_=33554432 MALLOC_TRIM_THRESHOLD_=4294967296 MALLOC_TOP_PAD_=67108864``) took the minor page
faults of 200 steps of the 0.01 m dam break from 77 000 to 71 000 (~30 per step, a fraction of a millisecond) and
the run's time not beyond its noise (20.2 / 21.2 against 22.3 / 20.1 s, alternating, idle, 2026-12-22).
"""

import os as _os

_os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
