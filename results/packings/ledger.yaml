# The packing archive's ledger (loosejam archive migrate appends, loosejam archive verify checks).
# Do not edit: every entry's digest covers it, and `verify --entry N` re-jams what it records.
entries:
- entry: 1
  date: '2026-12-24'
  commit: 54a98f9fccfaf3248fb17b87cd050a989e9d1980
  from:
  - key v1
  - unkeyed
  to: e1e59ea1a0c42a11
  libraries:
    numpy: 2.4.6
    scipy: 1.17.1
    numba: 0.68.1
    llvmlite: 0.50.0
  moved: 309
  rejammed:
  - packing: extrapolate/n~5000_Rr~0.95_Xs~0.02_seed~9_8a25301a498d.nc
    studies:
    - robustness
    stratum:
    - robustness
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 27.0
    phi_j: 0.6420838882099303
    content: 1ae0a4162f60e4e7
  - packing: extrapolate/n~5000_Rr~0.95_Xs~0.02_seed~4_f369e1c07686.nc
    studies:
    - grid
    - robustness
    stratum:
    - grid
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 30.4
    phi_j: 0.6421891720279371
    content: 1cc422d1a6bc96ed
  - packing: extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~7_d922f4232a0e.nc
    studies:
    - robustness
    stratum:
    - robustness
    - extrapolate
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 16.2
    phi_j: 0.6430115259172965
    content: efb16bcd2bbacdb0
  - packing: extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~5_081cc8326b1c.nc
    studies:
    - grid
    stratum:
    - grid
    - extrapolate
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 19.8
    phi_j: 0.6422380440822193
    content: ffc8992b16d69043
  - packing: paper_z6/n~5000_Rr~0.9_Xs~0.1_seed~2_3f6e049ba9b3.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_z6
    - binary
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 221.1
    phi_j: 0.6375675227690287
    content: 164a495fad6add8a
  - packing: paper_z6/n~5000_Rr~1.0_Xs~0.0_seed~6_f40541dc5abc.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_z6
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 303.3
    phi_j: 0.6373976296586139
    content: 7f149bb882ee054f
  - packing: paper_md_z6/n~5000_Rr~0.85_Xs~0.05_seed~1_337dbbbd3059.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_md_z6+paper_md_knee
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 430.5
    phi_j: 0.6361784566210815
    content: c964cc1b9ce1553b
  - packing: paper_md_z6/n~5000_Rr~1.0_Xs~0.0_seed~5_8ce03faa20ec.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_md_z6+paper_md_knee
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 415.4
    phi_j: 0.635143490392993
    content: 0638f44d2cec59dd
  manifest: ledger/0001.tsv
  manifest_sha256: 3ab3355bd50715f9
  previous: null
  digest: 5ee6289f343b4d52
