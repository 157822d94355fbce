#!/usr/bin/env bash
# GPy's sparse GPLVM (VarDTC) against mfgp's vfe on the same problem: time per objective +
# gradient evaluation at N and M, one thread each (OPENBLAS/OMP threads = 1).
#   bench/gpy_compare.sh GPY_SRC PARAMZ_SRC [N...]    GPY_SRC/PARAMZ_SRC: source checkouts of GPy and
#   paramz (GPy is not a Debian package; its Cython parts are optional and not built here).
set -euo pipefail
cd "$(dirname "$0")/.."
gpy=$1 paramz=$2; shift 2
sizes=("${@:-1000 5000 20000}")
missing=()
# libopenblas0-pthread: numpy otherwise runs on whatever libblas.so.3 the alternatives give (ATLAS here, slower).
for p in python3-numpy python3-scipy python3-six python3-decorator libopenblas0-pthread; do dpkg -s "$p" >/dev/null 2>&1 || missing+=("$p"); done
if [ ${#missing[@]} -gt 0 ]; then apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq "${missing[@]}" >/dev/null; fi
cmake --build build -j2 --target mfgp-bench >/dev/null
# GPy's own configuration: no plotting library (matplotlib is not needed to time an evaluation).
export HOME=$(mktemp -d)
mkdir -p "$HOME/.config/GPy" && printf '[plotting]\nlibrary = none\n' > "$HOME/.config/GPy/user.cfg"
export OMP_NUM_THREADS=1 OPENBLAS_NUM_THREADS=1 MKL_NUM_THREADS=1
echo "| N | M | GPy ms/eval | mfgp ms/eval | GPy / mfgp |"
echo "| ---: | ---: | ---: | ---: | ---: |"
for n in ${sizes[*]}; do
  for m in 100 200; do
    g=$(PYTHONPATH="$gpy:$paramz" /usr/bin/python3 bench/gpy_sparse_eval.py "$n" "$m" 3 2>/dev/null | tail -1)
    ours=$(build/bench/mfgp-bench --only sparse --sparse-sizes "$n" --inducing "$m" --sparse-models cdm-style --repeats 3 --json)
    node -e 'const g = JSON.parse(process.argv[1]), o = JSON.parse(process.argv[2]).find((r) => r.benchmark === "sparse");
             console.log(`| ${g.N} | ${g.M} | ${g.ms_per_eval.toFixed(1)} | ${o.ms_per_eval.toFixed(1)} | ${(g.ms_per_eval / o.ms_per_eval).toFixed(2)} |`);' "$g" "$ours"
  done
done
