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
- entry: 2
  date: '2026-12-24'
  commit: b5091246959ee8402f3666741eb24aa8b4f6af40
  from:
  - key v1
  - unkeyed
  to: 95727e862d0f88de
  libraries:
    numpy: 2.4.6
    scipy: 1.17.1
    numba: 0.68.1
    llvmlite: 0.50.0
  moved: 399
  rejammed:
  - packing: polydisperse_extrapolate/n~5000_gamma~0.05_seed~3_dbd68fab013e.nc
    studies:
    - polydisperse
    stratum:
    - polydisperse
    - polydisperse_extrapolate
    - polydisperse
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 37.7
    roundoff: []
    phi_j: 0.6435406402310062
    content: e5a1e4cde814b323
  - packing: polydisperse_extrapolate/n~5000_mono~0.0_seed~1_90f249720169.nc
    studies:
    - polydisperse
    stratum:
    - polydisperse
    - polydisperse_extrapolate
    - mono
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 36.8
    roundoff: []
    phi_j: 0.6433309317662274
    content: 31ed8628c8ed78f4
  - packing: extrapolate/n~5000_Rr~0.95_Xs~0.02_seed~9_69187c4e84db.nc
    studies:
    - robustness
    stratum:
    - robustness
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 12.7
    roundoff:
    - q6
    phi_j: 0.6420838882099303
    content: 1ae0a4162f60e4e7
  - packing: extrapolate/n~5000_Rr~0.95_Xs~0.02_seed~4_0cf689841ee6.nc
    studies:
    - grid
    - robustness
    stratum:
    - grid
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 15.5
    roundoff:
    - q6
    phi_j: 0.6421891720279371
    content: 1cc422d1a6bc96ed
  - packing: extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~7_1afb3e05eff1.nc
    studies:
    - robustness
    - finite_size
    stratum:
    - finite_size
    - extrapolate
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 16.8
    roundoff:
    - q6
    phi_j: 0.6430115259172965
    content: efb16bcd2bbacdb0
  - packing: extrapolate/n~5000_Rr~0.9_Xs~0.1_seed~7_b5f470c0ce9e.nc
    studies:
    - robustness
    - finite_size
    stratum:
    - finite_size
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 17.9
    roundoff:
    - q6
    phi_j: 0.6432333782275059
    content: 36eecbd066771656
  - packing: extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~5_cc8bf32444d1.nc
    studies:
    - grid
    stratum:
    - grid
    - extrapolate
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 20.2
    roundoff:
    - q6
    phi_j: 0.6422380440822193
    content: ffc8992b16d69043
  - packing: accuracy_bisect/n~500_Rr~1.0_Xs~0.0_seed~1_100d094abc85.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_bisect
    - mono
    n_particles: 500
    result: bit for bit
    cpu_seconds: 25.4
    roundoff: []
    phi_j: 0.6294765625000001
    content: 89d7526f6f6a7b86
  - packing: accuracy_bisect/n~500_Rr~0.9_Xs~0.1_seed~4_bd9ec0854de0.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_bisect
    - binary
    n_particles: 500
    result: bit for bit
    cpu_seconds: 24.8
    roundoff: []
    phi_j: 0.6319921875000003
    content: f7e3c40b39855bc4
  - packing: accuracy_extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~1_b35b93ddce16.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_extrapolate
    - mono
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 91.9
    roundoff: []
    phi_j: 0.6435945772521903
    content: bfbc05f5ec345bc2
  - packing: accuracy_extrapolate/n~5000_Rr~0.9_Xs~0.1_seed~1_d71f94633fe4.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_extrapolate
    - binary
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 95.7
    roundoff: []
    phi_j: 0.6433055081604786
    content: f65bf5460340d174
  - packing: paper_z6/n~5000_Rr~0.9_Xs~0.1_seed~2_2a20773925d8.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_z6
    - binary
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 234.0
    roundoff: []
    phi_j: 0.6375675227690287
    content: 164a495fad6add8a
  - packing: paper_z6/n~5000_Rr~1.0_Xs~0.0_seed~6_383b1fda741d.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_z6
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 304.6
    roundoff:
    - q6
    phi_j: 0.6373976296586139
    content: 7f149bb882ee054f
  - packing: paper_md_z6/n~5000_Rr~0.85_Xs~0.05_seed~1_ee5af81e33bd.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_md_z6+paper_md_knee
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 436.1
    roundoff:
    - q6
    phi_j: 0.6361784566210815
    content: c964cc1b9ce1553b
  - packing: paper_md_z6/n~5000_Rr~1.0_Xs~0.0_seed~5_f7040d8a1654.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_md_z6+paper_md_knee
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 414.9
    roundoff:
    - q6
    phi_j: 0.635143490392993
    content: 0638f44d2cec59dd
  manifest: ledger/0002.tsv
  manifest_sha256: d5d317813d322eaa
  previous: 5ee6289f343b4d52
  digest: 8ebbba06328f541c
- entry: 3
  date: '2026-12-24'
  commit: 674e173a1737cfd3d976f57a1014d06eb02ebfd6
  from:
  - 95727e862d0f88de
  to: 7c3136be8874a597
  libraries:
    numpy: 2.4.6
    scipy: 1.17.1
    numba: 0.68.1
    llvmlite: 0.50.0
  moved: 535
  rejammed:
  - packing: polydisperse_extrapolate/n~5000_gamma~0.05_seed~3_444f63dec8f3.nc
    studies:
    - polydisperse
    stratum:
    - polydisperse
    - polydisperse_extrapolate
    - polydisperse
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 50.4
    roundoff: []
    phi_j: 0.6435406402310062
    content: e5a1e4cde814b323
  - packing: polydisperse_extrapolate/n~5000_mono~0.0_seed~1_82768d0182e8.nc
    studies:
    - polydisperse
    stratum:
    - polydisperse
    - polydisperse_extrapolate
    - mono
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 51.0
    roundoff: []
    phi_j: 0.6433309317662274
    content: 31ed8628c8ed78f4
  - packing: extrapolate/n~5000_Rr~0.95_Xs~0.02_seed~9_a1bcdb16a445.nc
    studies:
    - robustness
    stratum:
    - robustness
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 16.6
    roundoff:
    - q6
    phi_j: 0.6420838882099303
    content: 1ae0a4162f60e4e7
  - packing: extrapolate/n~5000_Rr~0.95_Xs~0.02_seed~4_56cbdc0966ac.nc
    studies:
    - grid
    - robustness
    stratum:
    - grid
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 20.6
    roundoff:
    - q6
    phi_j: 0.6421891720279371
    content: 1cc422d1a6bc96ed
  - packing: extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~7_184d14076fd4.nc
    studies:
    - robustness
    - finite_size
    stratum:
    - robustness
    - extrapolate
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 23.6
    roundoff:
    - q6
    phi_j: 0.6430115259172965
    content: efb16bcd2bbacdb0
  - packing: extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~5_5addec51c33f.nc
    studies:
    - grid
    stratum:
    - grid
    - extrapolate
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 28.5
    roundoff:
    - q6
    phi_j: 0.6422380440822193
    content: ffc8992b16d69043
  - packing: accuracy_bisect/n~500_Rr~1.0_Xs~0.0_seed~1_f78a5786e964.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_bisect
    - mono
    n_particles: 500
    result: bit for bit
    cpu_seconds: 36.4
    roundoff: []
    phi_j: 0.6294765625000001
    content: 89d7526f6f6a7b86
  - packing: accuracy_bisect/n~500_Rr~0.9_Xs~0.1_seed~4_863f2219bdbe.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_bisect
    - binary
    n_particles: 500
    result: bit for bit
    cpu_seconds: 33.1
    roundoff: []
    phi_j: 0.6319921875000003
    content: f7e3c40b39855bc4
  - packing: accuracy_extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~1_c33e22f7d7f8.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_extrapolate
    - mono
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 129.7
    roundoff: []
    phi_j: 0.6435945772521903
    content: bfbc05f5ec345bc2
  - packing: accuracy_extrapolate/n~5000_Rr~0.9_Xs~0.1_seed~1_06abac2dbb33.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_extrapolate
    - binary
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 129.9
    roundoff: []
    phi_j: 0.6433055081604786
    content: f65bf5460340d174
  - packing: extrapolate/n~20000_Rr~1.0_Xs~0.0_seed~1_7148c880bae0.nc
    studies:
    - finite_size
    stratum:
    - finite_size
    - extrapolate
    - mono
    n_particles: 20000
    result: round-off
    cpu_seconds: 280.4
    roundoff:
    - realised_polydispersity
    - realised_skewness
    phi_j: 0.6431733640402274
    content: f6ac1495568594ea
  - packing: extrapolate/n~20000_Rr~0.9_Xs~0.1_seed~2_77e5e5ed2da4.nc
    studies:
    - finite_size
    stratum:
    - finite_size
    - extrapolate
    - binary
    n_particles: 20000
    result: round-off
    cpu_seconds: 284.0
    roundoff:
    - realised_polydispersity
    - realised_skewness
    phi_j: 0.6438558540799503
    content: dc11eb3bb098a415
  - packing: paper_z6/n~5000_Rr~0.9_Xs~0.1_seed~2_188561c916d0.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_z6
    - binary
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 348.7
    roundoff: []
    phi_j: 0.6375675227690287
    content: 164a495fad6add8a
  - packing: paper_z6/n~5000_Rr~1.0_Xs~0.0_seed~6_c4c1fbb772c4.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_z6
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 474.4
    roundoff:
    - q6
    phi_j: 0.6373976296586139
    content: 7f149bb882ee054f
  - packing: paper_md_z6/n~5000_Rr~0.85_Xs~0.05_seed~1_cc670fed3bac.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_md_z6+paper_md_knee
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 683.3
    roundoff:
    - q6
    phi_j: 0.6361784566210815
    content: c964cc1b9ce1553b
  - packing: paper_md_z6/n~5000_Rr~1.0_Xs~0.0_seed~5_50b8af3169ca.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_md_z6+paper_md_knee
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 681.7
    roundoff:
    - q6
    phi_j: 0.635143490392993
    content: 0638f44d2cec59dd
  manifest: ledger/0003.tsv
  manifest_sha256: 5902d289edd6ca58
  previous: 8ebbba06328f541c
  digest: 6310833e6848b38b
- entry: 4
  date: '2026-12-24'
  commit: b4864528f25f6668cea6db445b63152e351db85f+dirty
  from:
  - 7c3136be8874a597
  to: 1e3f16bd374380d2
  libraries:
    numpy: 2.4.6
    scipy: 1.17.1
    numba: 0.68.1
    llvmlite: 0.50.0
  moved: 546
  rejammed:
  - packing: polydisperse_extrapolate/n~5000_gamma~0.05_seed~3_75b40efd79f9.nc
    studies:
    - polydisperse
    stratum:
    - polydisperse
    - polydisperse_extrapolate
    - polydisperse
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 51.8
    roundoff: []
    phi_j: 0.6435406402310062
    content: e5a1e4cde814b323
  - packing: polydisperse_extrapolate/n~5000_mono~0.0_seed~1_1d6819ec9b55.nc
    studies:
    - polydisperse
    stratum:
    - polydisperse
    - polydisperse_extrapolate
    - mono
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 53.4
    roundoff: []
    phi_j: 0.6433309317662274
    content: 31ed8628c8ed78f4
  - packing: extrapolate/n~5000_Rr~0.95_Xs~0.02_seed~9_2700d2aa5f30.nc
    studies:
    - robustness
    stratum:
    - robustness
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 17.2
    roundoff:
    - q6
    phi_j: 0.6420838882099303
    content: 1ae0a4162f60e4e7
  - packing: extrapolate/n~5000_Rr~0.95_Xs~0.02_seed~4_52809aaa56cf.nc
    studies:
    - grid
    - robustness
    stratum:
    - grid
    - extrapolate
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 21.7
    roundoff:
    - q6
    phi_j: 0.6421891720279371
    content: 1cc422d1a6bc96ed
  - packing: extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~7_12aa697c5fe5.nc
    studies:
    - robustness
    - finite_size
    stratum:
    - robustness
    - extrapolate
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 24.0
    roundoff:
    - q6
    phi_j: 0.6430115259172965
    content: efb16bcd2bbacdb0
  - packing: extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~5_536fc0f96d4b.nc
    studies:
    - grid
    stratum:
    - grid
    - extrapolate
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 28.6
    roundoff:
    - q6
    phi_j: 0.6422380440822193
    content: ffc8992b16d69043
  - packing: accuracy_bisect/n~500_Rr~1.0_Xs~0.0_seed~1_08afb0ceaddc.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_bisect
    - mono
    n_particles: 500
    result: bit for bit
    cpu_seconds: 35.7
    roundoff: []
    phi_j: 0.6294765625000001
    content: 89d7526f6f6a7b86
  - packing: accuracy_bisect/n~500_Rr~0.9_Xs~0.1_seed~4_de3643b5ce35.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_bisect
    - binary
    n_particles: 500
    result: bit for bit
    cpu_seconds: 35.1
    roundoff: []
    phi_j: 0.6319921875000003
    content: f7e3c40b39855bc4
  - packing: accuracy_extrapolate/n~5000_Rr~1.0_Xs~0.0_seed~1_6826a024dc02.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_extrapolate
    - mono
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 103.4
    roundoff: []
    phi_j: 0.6435945772521903
    content: bfbc05f5ec345bc2
  - packing: accuracy_extrapolate/n~5000_Rr~0.9_Xs~0.1_seed~1_f760e56ef530.nc
    studies:
    - accuracy
    stratum:
    - accuracy
    - accuracy_extrapolate
    - binary
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 102.8
    roundoff: []
    phi_j: 0.6433055081604786
    content: f65bf5460340d174
  - packing: friction/n~5000_Rr~1.0_Xs~0.0_mu~0.2_seed~2_d269806b66b5.nc
    studies:
    - friction
    stratum:
    - friction
    - friction
    - mono
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 103.6
    roundoff: []
    phi_j: 0.5879629461983045
    content: b51702b838062498
  - packing: extrapolate/n~20000_Rr~1.0_Xs~0.0_seed~1_6a23ee874b96.nc
    studies:
    - finite_size
    stratum:
    - finite_size
    - extrapolate
    - mono
    n_particles: 20000
    result: round-off
    cpu_seconds: 188.1
    roundoff:
    - realised_polydispersity
    - realised_skewness
    phi_j: 0.6431733640402274
    content: f6ac1495568594ea
  - packing: extrapolate/n~20000_Rr~0.9_Xs~0.1_seed~2_c24ce0fa0f01.nc
    studies:
    - finite_size
    stratum:
    - finite_size
    - extrapolate
    - binary
    n_particles: 20000
    result: round-off
    cpu_seconds: 199.5
    roundoff:
    - realised_polydispersity
    - realised_skewness
    phi_j: 0.6438558540799503
    content: dc11eb3bb098a415
  - packing: paper_z6/n~5000_Rr~0.9_Xs~0.1_seed~2_63da19c2f135.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_z6
    - binary
    n_particles: 5000
    result: bit for bit
    cpu_seconds: 268.0
    roundoff: []
    phi_j: 0.6375675227690287
    content: 164a495fad6add8a
  - packing: paper_z6/n~5000_Rr~1.0_Xs~0.0_seed~6_d7689e1574f2.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_z6
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 421.2
    roundoff:
    - q6
    phi_j: 0.6373976296586139
    content: 7f149bb882ee054f
  - packing: paper_md_z6/n~5000_Rr~0.85_Xs~0.05_seed~1_eafc9ec70103.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_md_z6+paper_md_knee
    - binary
    n_particles: 5000
    result: round-off
    cpu_seconds: 629.0
    roundoff:
    - q6
    phi_j: 0.6361784566210815
    content: c964cc1b9ce1553b
  - packing: paper_md_z6/n~5000_Rr~1.0_Xs~0.0_seed~5_a1baabd3aaf9.nc
    studies:
    - robustness
    stratum:
    - robustness
    - paper_md_z6+paper_md_knee
    - mono
    n_particles: 5000
    result: round-off
    cpu_seconds: 640.2
    roundoff:
    - q6
    phi_j: 0.635143490392993
    content: 0638f44d2cec59dd
  manifest: ledger/0004.tsv
  manifest_sha256: 407fa1bdcfafec28
  previous: 6310833e6848b38b
  digest: 7b205c132c1aa1a0
