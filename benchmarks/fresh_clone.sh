#!/usr/bin/env bash
# What a fresh clone costs (issue #15, item 2): clone, install, and measure that
#   - `snakemake -n` schedules no jam job (every packing comes from the archive),
#   - `snakemake --cores 2` rebuilds datasets and figures (wall seconds), and every
#     tracked dataset it rewrites is data-identical (xarray `equals`: values, dims and
#     coordinates; provenance attributes such as git_commit may differ) and every
#     tracked PNG pixel-identical to the committed one,
#   - one more grid value schedules only the packings it adds.
# Usage: benchmarks/fresh_clone.sh [REPO] [WORKDIR]   (defaults: this repo, a temp dir)
# Prints name=value lines; the committed run is benchmarks/fresh_clone.log.
set -euo pipefail
repo="$(cd "${1:-$(dirname "$0")/..}" && pwd)"
work="${2:-$(mktemp -d)}"
clone="$work/clone"
rm -rf "$clone"
git clone -q "$repo" "$clone"
cd "$clone"
echo "commit=$(git rev-parse --short HEAD)"
start=$(date +%s)
python3 -m venv .venv && . .venv/bin/activate
pip install -q -r requirements.lock >/dev/null 2>&1 && pip install -q --no-deps -e . >/dev/null 2>&1
echo "install_wall_s=$(( $(date +%s) - start ))"
export NUMBA_CACHE_DIR="$clone/.numba_cache"

jobs_of() {  # the job count of one rule in a dry run's summary table (0 if absent;
  # Snakemake prints the table twice: the first one counts)
  awk -v rule="$1" '$1 == rule && $2 ~ /^[0-9]+$/ {print $2; found=1; exit} END {if (!found) print 0}'
}
snakemake -n --quiet rules > "$work/dry.txt" 2>&1 || { cat "$work/dry.txt"; exit 1; }
echo "dry_run_jam_jobs=$(jobs_of jam < "$work/dry.txt")"

start=$(date +%s)
snakemake --cores 2 > "$work/run.log" 2>&1 || { tail -30 "$work/run.log"; exit 1; }
echo "rebuild_wall_s=$(( $(date +%s) - start ))"
echo "rebuild_jam_jobs=$(grep -c '^rule jam:' "$work/run.log" || true)"

python - "$repo" <<'EOF'
import subprocess, sys, tempfile
from pathlib import Path
import numpy as np
import xarray as xr
from matplotlib.image import imread

changed = subprocess.run(["git", "ls-files", "-m"], capture_output=True, text=True,
                         check=True).stdout.split()
tracked = subprocess.run(["git", "ls-files", "results", "figures"], capture_output=True,
                         text=True, check=True).stdout.split()
rewritten = [p for p in tracked if Path(p).suffix in (".nc", ".png")]
bad = []
with tempfile.TemporaryDirectory() as tmp:
    for path in rewritten:
        if path.startswith("results/packings/"):
            continue  # packings are the archive itself (the drift guard re-jams them)
        old = Path(tmp) / Path(path).name
        old.write_bytes(subprocess.run(["git", "show", f"HEAD:{path}"], capture_output=True,
                                       check=True).stdout)
        if path.endswith(".nc"):
            with xr.open_dataset(old) as a, xr.open_dataset(path) as b:
                same = a.load().equals(b.load())
        else:
            same = np.array_equal(imread(old), imread(path))
        if not same:
            bad.append(path)
n = len([p for p in rewritten if not p.startswith("results/packings/")])
print(f"compared_files={n} (files with byte changes: {len(changed)})")
print(f"differing_files={len(bad)} {' '.join(bad)}".rstrip())
EOF

# one more X_s value: only its packings are new (mono-equivalent points are shared)
python - <<'EOF'
import re
import yaml
from pathlib import Path
p = Path("config.yaml")
text = p.read_text()
config = yaml.safe_load(text)
values = config["grid"]["x_small"]
new = 0.4 if 0.4 not in values else 0.45
# the grid's list is the first line that starts with "x_small: ["
p.write_text(re.sub(r"^(\s*x_small:\s*)\[[^\]]*\]", lambda m: m[1] + repr(sorted(values + [new])),
                    text, count=1, flags=re.M))
assert new in yaml.safe_load(p.read_text())["grid"]["x_small"], "could not add the value"
print(f"added_x_small={new} size_ratios={len(config['grid']['size_ratio'])} "
      f"seeds={len(config['grid']['seeds'])}")
EOF
snakemake -n --quiet rules > "$work/dry_added.txt" 2>&1 || { cat "$work/dry_added.txt"; exit 1; }
git checkout -q config.yaml
echo "added_point_jam_jobs=$(jobs_of jam < "$work/dry_added.txt")"
