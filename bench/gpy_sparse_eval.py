"""Time one objective + gradient evaluation of GPy's sparse GPLVM on the problem mfgp-bench's
`sparse` benchmark times: N frames, D = 89 outputs, M inducing points, the stylistic CDM's
product kernel linear(subject, 3) x linear(gait, 3) x RBF(content, 2) as a GPy Prod kernel over
active dimensions. GPy's SparseGPLVM uses VarDTC (the vfe bound), inducing inputs learned.
Usage: PYTHONPATH=GPy:paramz /usr/bin/python3 bench/gpy_sparse_eval.py N M [repeats]
Prints one JSON line."""
import json
import sys
import time

import numpy as np
import GPy

n, m = int(sys.argv[1]), int(sys.argv[2])
repeats = int(sys.argv[3]) if len(sys.argv) > 3 else 3
rng = np.random.default_rng(7)
d = 89
t = np.arange(n)
clip = t // 50
y = np.sin(0.2 * (t % 50)[:, None] + 0.1 * np.arange(d)[None, :] + clip[:, None]) + 0.1 * rng.standard_normal((n, d))
y = (y - y.mean(0)) / y.std(0)
x = np.hstack([rng.standard_normal((n, 6)), np.c_[np.cos(0.2 * t), np.sin(0.2 * t)]])
kern = (GPy.kern.Linear(3, active_dims=[0, 1, 2]) * GPy.kern.Linear(3, active_dims=[3, 4, 5]) *
        GPy.kern.RBF(2, active_dims=[6, 7]))
model = GPy.models.SparseGPLVM(y, 8, X=x, kernel=kern, num_inducing=m)
p = model.optimizer_array.copy()
model._objective_grads(p)  # warm-up
times = []
for _ in range(repeats):
    t0 = time.perf_counter()
    model._objective_grads(p)
    times.append((time.perf_counter() - t0) * 1e3)
times.sort()
print(json.dumps({"peer": "GPy " + GPy.__version__, "N": n, "M": m, "D": d, "parameters": int(p.size),
                  "ms_per_eval": times[len(times) // 2]}))
