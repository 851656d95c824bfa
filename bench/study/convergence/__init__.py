"""Speed against error in observables that chaos does not drown, over resolution; convergence in h and dt:
`make convergence`.

    python3 -m study.convergence BUILD [--hs 0.02,0.014,0.01,0.007,0.005] [--ref-h 0.0025]
                         [--rungs simd,simdpar,nostate,nostate-f64] [--ref-rung simdpar] [--threads 2]
                         [--members 6] [--ref-members 8] [--t-end 0.3] [--dt-per-h 0.005]
                         [--dt-h 0.01] [--dts 1e-4,5e-5,2.5e-5,1.25e-5] [--ref-dt 3.125e-6]
                         [--still-hs 0.02,0.014,0.01,0.007] [--still-ref-h 0.005] [--still-seconds 2]
                         [--still-rungs simdpar,nostate-f64] [--still-members 3] [--still-ref-members 3]
                         [--max-run-seconds 30] [--bootstrap 200]
                         [--csv build/results/convergence.csv] [--readme PAGE ...] [--registry TSV]
    python3 -m study.convergence --from-csv results/convergence.csv --readme PAGE ...   # the tables again, no runs

A single particle's path diverges between any two runs (docs/accuracy.md); what a user of the dam break
wants is aggregate: where the front is, where the water's centre of mass is, how its energy splits. This
study measures those, on two scenes, at the starter's spacing ratio (h / spacing = 1.3) with
dt = --dt-per-h x h (c0 dt / h = 0.16 at the default):

- dam-mm (Martin & Moyce's 0.25 x 0.5 column), from each run's --observables file over t = 0 .. --t-end:
  the front Z = x_max / a, the centre of mass (com_x, com_y), the kinetic and the potential energy;
- still (water 0.4 deep at rest), from each run's --final-state after --still-seconds: the fitted pressure
  slope over rho0 g, and the pressure profile in ten layers (study.validation's still_profile).

Every point is an ensemble: the unperturbed run and members - 1 runs with their start perturbed by 1e-6 of
the spacing (--perturb 1e-6 --seed k), the error being that of the ensemble mean. Each is compared with
two targets:

- experiment: the front against Martin & Moyce and Koshizuka & Oka (study.validation's
  front_against_experiments: the largest |Z/Z_exp - 1| over T = 0.8-2.6, the worse of the two tables);
  still water against hydrostatics (|slope - 1|, and validation's mean |p - rho0 g (H - y)| / (rho0 g H));
- reference: the --ref-rung ensemble of --ref-members runs at --ref-h (the finest h the fastest rung affords
  in a few minutes): the front's largest |Z/Z_ref - 1| over T = 0.8-2.6; for com_x, com_y and the two
  energies the RMS over the frames of |X - X_ref| over the reference's excursion (max - min over the run);
  still: |slope - slope_ref| / slope_ref and the layers' mean |p - p_ref| / (rho0 g H_ref).

The noise floor of a point is the error that finite ensembles leave by chaos alone: each member's deviation
from its own ensemble mean (same measure; for the front against experiment, over the whole T window), s =
their RMS (M - 1 degrees of freedom), floor = s / sqrt(M), combined in quadrature with the reference's for
the errors against the reference. The uncertainty of an error (error_lo, error_hi) is the 16-84%
range of a bootstrap over the members of both ensembles. The cost is wall seconds per simulated second of
one run (the driver's --json wall_s over the simulated time, the fastest of the members: the one least
slowed by other work on the machine, whose load average each run row records; 2 threads for parallel
rungs); an ensemble costs members times that.

Convergence: the observed order p of each error in h (vs the reference, and vs experiment) for each rung, a
least-squares fit of log(error) against log(h) over the --hs, with its standard error and the 16-84% range
of p over the same bootstrap replicates; in dt likewise at --dt-h over --dts against an ensemble at
--ref-dt (--ref-rung). A rung whose run took, or is predicted (h^-3) to take, over --max-run-seconds stops
there (rows say skipped); the reference always runs.

Writes --csv (one row per run, per error and per fitted order, each with its provenance) and the tables
(markers convergence-table, convergence-errors-table, convergence-orders-table) into the --readme pages.
plots/convergence.py draws the figures from the CSV.

The package, by concern: measures (what is measured, the CSV's columns), ensembles (the runs), metrics (errors,
noise floors, their bootstrap), fits (orders in h and dt), tables and findings (the page), __main__ (the command
line).
"""
