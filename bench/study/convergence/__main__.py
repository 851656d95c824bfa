"""The convergence study's command line: check the arguments (refused with one line and exit 2 before anything
runs), run the references, every rung along h, the dt study and still water, write the CSV and the tables.
`python3 -m study.convergence --help` prints what the study measures."""
import argparse
import tempfile

import study.convergence
from study import cli, csvfiles, registry, runner
from study.convergence.ensembles import ensemble
from study.convergence.measures import FIELDS, FRAME_DT, MEASURES
from study.convergence.metrics import DamErrors, StillErrors, study_errors
from study.convergence.tables import budget_table, errors_table, load, orders_table, write_tables
from study.pages import add_pages_argument
from study.provenance import commit_and_date, machine as provenance

log = cli.logger("convergence")
refuse = cli.failer("convergence", 2)


class Refuse(argparse.ArgumentParser):
    """argparse that refuses bad arguments with one line and exit 2."""

    def error(self, message):
        refuse(message)



def numbers(text, what, least=1):
    try:
        out = [float(s) for s in text.split(",") if s.strip()]
    except ValueError:
        refuse(f"{what} takes comma-separated numbers, got '{text}'")
    if len(out) < least:
        refuse(f"{what} needs at least {least} values (an order is fitted to three or more), got '{text}'")
    if len(set(out)) != len(out) or any(not (0 < v <= 1) for v in out):
        refuse(f"{what} needs distinct values in (0, 1], got '{text}'")
    return sorted(out, reverse=True)


def parse_rung(spec, rungs):
    """'nostate' -> (nostate, float), 'nostate-f64' -> (nostate, double); refuses unknown ones."""
    ident, precision = (spec[:-4], "double") if spec.endswith("-f64") else (spec, "float")
    known = {r["ident"]: r for r in rungs}
    if ident not in known:
        refuse(f"unknown rung '{spec}'; see sph-naive --list (append -f64 for a double build)")
    if precision not in known[ident]["precisions"]:
        refuse(f"rung '{ident}' has no {precision} build (its precisions: {','.join(known[ident]['precisions'])})")
    return {"ident": ident, "precision": precision, "exe": spec, "parallel": known[ident]["kind"] == "parallel",
            "label": ident + (" (double)" if precision == "double" else "")}


def main():
    ap = cli.parser(study.convergence.__doc__, Refuse)
    ap.add_argument("build", nargs="?", help="the build folder (its bin/ holds sph-<rung>)")
    ap.add_argument("--hs", default="0.02,0.014,0.01,0.007,0.005", help="dam-mm h values (three or more)")
    ap.add_argument("--ref-h", type=float, default=0.0025, help="the reference's h (finer than every --hs)")
    ap.add_argument("--rungs", default="simd,simdpar,nostate,nostate-f64",
                    help="rungs of the work-precision diagram; IDENT-f64 for a double build")
    ap.add_argument("--ref-rung", default="simdpar", help="the rung of the references and of the dt study")
    ap.add_argument("--threads", type=int, default=2, help="threads for parallel rungs")
    ap.add_argument("--members", type=int, default=6, help="ensemble size at each point (2 or more)")
    ap.add_argument("--ref-members", type=int, default=8, help="ensemble size of the dam-mm reference")
    ap.add_argument("--t-end", type=float, default=0.3, help="dam-mm simulated seconds (0.3: T = 2.66)")
    ap.add_argument("--dt-per-h", type=float, default=0.005, help="dt = this x h (0.005: c0 dt / h = 0.16)")
    ap.add_argument("--dt-h", type=float, default=0.01, help="h of the dt study")
    ap.add_argument("--dts", default="1e-4,5e-5,2.5e-5,1.25e-5", help="dt values of the dt study (three or more)")
    ap.add_argument("--ref-dt", type=float, default=3.125e-6, help="the dt study's reference step")
    ap.add_argument("--still-hs", default="0.02,0.014,0.01,0.007", help="still h values (three or more)")
    ap.add_argument("--still-ref-h", type=float, default=0.005, help="the still reference's h")
    ap.add_argument("--still-seconds", type=float, default=2.0, help="still simulated seconds")
    ap.add_argument("--still-rungs", default="simdpar,nostate-f64", help="rungs of the still-water study")
    ap.add_argument("--still-members", type=int, default=3, help="still ensemble size at each point")
    ap.add_argument("--still-ref-members", type=int, default=3, help="still reference ensemble size")
    ap.add_argument("--max-run-seconds", type=float, default=30.0,
                    help="a rung stops at the h where one run took, or is predicted to take, longer")
    ap.add_argument("--bootstrap", type=int, default=200, help="bootstrap replicates for the uncertainties")
    ap.add_argument("--csv", default="build/results/convergence.csv")
    add_pages_argument(ap)
    registry.add_argument(ap)
    ap.add_argument("--from-csv", help="write the tables again from an earlier --csv, running nothing")
    args = ap.parse_args()
    if args.from_csv:
        rows = load(args.from_csv)
        if args.readme:
            write_tables(args.readme, rows)
        else:
            stamp = f"commit `{rows[0]['commit']}`, {rows[0]['date']}"
            print(budget_table(rows, stamp), errors_table(rows, stamp), orders_table(rows, stamp), sep="\n\n")
        return
    if not args.build:
        refuse("BUILD is required (the build folder), or --from-csv")
    hs = numbers(args.hs, "--hs", 3)
    dts = numbers(args.dts, "--dts", 3)
    still_hs = numbers(args.still_hs, "--still-hs", 3)
    for what, v in (("--members", args.members), ("--ref-members", args.ref_members),
                    ("--still-members", args.still_members), ("--still-ref-members", args.still_ref_members)):
        if v < 2:
            refuse(f"{what} must be 2 or more (the noise floor is the members' spread), got {v}")
    if not 0 < args.ref_h < min(hs):
        refuse(f"--ref-h must be finer than every --hs (got {args.ref_h:g}, finest h {min(hs):g})")
    if not 0 < args.still_ref_h < min(still_hs):
        refuse(f"--still-ref-h must be finer than every --still-hs (got {args.still_ref_h:g})")
    if not 0 < args.ref_dt < min(dts):
        refuse(f"--ref-dt must be smaller than every --dts (got {args.ref_dt:g})")
    if args.t_end <= 0 or args.still_seconds <= 0 or args.dt_per_h <= 0 or not 0 < args.dt_h <= 1:
        refuse("--t-end, --still-seconds, --dt-per-h must be > 0 and --dt-h in (0, 1]")
    if args.threads < 1 or args.bootstrap < 2 or args.max_run_seconds <= 0:
        refuse("--threads must be >= 1, --bootstrap >= 2, --max-run-seconds > 0")
    if runner.missing(args.build, ["sph-naive"]):
        refuse(f"{args.build}/bin/sph-naive not found: build first (make)")
    reg = registry.read(args.registry, build=args.build)
    rungs = []
    for spec in args.rungs.split(","):
        if spec.strip():
            rungs.append(parse_rung(spec.strip(), reg))
    still_rungs = [parse_rung(spec.strip(), reg) for spec in args.still_rungs.split(",") if spec.strip()]
    if not rungs or not still_rungs:
        refuse("--rungs and --still-rungs need a rung each at least")
    ref_rung = parse_rung(args.ref_rung, reg)
    for r in rungs + still_rungs + [ref_rung]:
        if runner.missing(args.build, [f"sph-{r['exe']}"]):
            refuse(f"{args.build}/bin/sph-{r['exe']} not found: build first (make)")

    prov = provenance()
    commit, date = commit_and_date()
    base = {"ref_rung": args.ref_rung, "ref_h": args.ref_h, "ref_members": args.ref_members, "spacing_ratio": 1.3,
            "commit": commit or "unknown", "dirty": prov["git_dirty"], "date": date, "cpu": prov["cpu"],
            "cores": prov["cores"], "compiler": prov["compiler"], "host": prov["host"]}
    rows = []
    # dam-mm's common times: every FRAME_DT to t_end
    grid = [k * FRAME_DT for k in range(int(args.t_end / FRAME_DT + 1e-9) + 1)]
    dam = DamErrors(grid)
    still = StillErrors()
    dam_measures = [(o, t) for o, t, _ in MEASURES if not o.startswith("still")]
    still_measures = [(o, t) for o, t, _ in MEASURES if o.startswith("still")]
    with tempfile.TemporaryDirectory(prefix="sph-convergence-") as tmp:
        def point(rung, scene, h, dt, seconds, members, study):
            e = ensemble(args.build, rung, scene, h, dt, seconds, members, args.threads, tmp, study,
                         FRAME_DT if scene == "dam-mm" else 0.01)
            for r in e["rows"]:
                r.update({**base, "members": members})
                rows.append(r)
            if e["status"] == "ok":
                (dam if scene == "dam-mm" else still).prepare(e)
            return e

        def reference(scene, h, dt, seconds, members, failure):
            e = point(ref_rung, scene, h, dt, seconds, members, "reference")
            if e["status"] != "ok":
                refuse(f"the {scene} reference ({args.ref_rung}, h = {h:g}, dt = {dt:g}) failed: {e['status']}; "
                       f"{failure}")
            return e

        def along_h(scene, rungs_, hs_, seconds, members, ref, calc, measures):
            for rung in rungs_:
                series, stop = [], None
                for k, h in enumerate(hs_):
                    if stop:
                        rows.append({**base, "kind": "run", "study": "h", "scene": scene, "rung": rung["ident"],
                                     "precision": rung["precision"], "h": h, "dt": args.dt_per_h * h,
                                     "t_end": seconds, "members": members, "status": stop})
                        continue
                    e = point(rung, scene, h, args.dt_per_h * h, seconds, members, "h")
                    series.append(e)
                    if e["status"] != "ok":
                        stop = f"skipped: the run at h = {h:g} failed"
                    elif k + 1 < len(hs_):
                        predicted = e["wall_s"] * (h / hs_[k + 1]) ** 3
                        if max(e["wall_s"], predicted) > args.max_run_seconds:
                            stop = (f"skipped: a run at h = {h:g} took {e['wall_s']:.3g} s, predicted "
                                    f"{predicted:.3g} s at h = {hs_[k + 1]:g}, over --max-run-seconds "
                                    f"{args.max_run_seconds:g}")
                            log(f"{rung['label']} on {scene}: {stop}")
                log(f"{scene} {rung['label']}: errors and orders ({args.bootstrap} bootstrap replicates)")
                rows.extend(study_errors(calc, measures, series, ref, "h", args.bootstrap,
                                         {**base, "study": "h", "ref_h": ref["h"], "ref_members": len(ref["members"])}))

        # dam-mm: the reference, every rung along h, then the dt study
        dam_ref = reference("dam-mm", args.ref_h, args.dt_per_h * args.ref_h, args.t_end, args.ref_members,
                            "choose a coarser --ref-h")
        along_h("dam-mm", rungs, hs, args.t_end, args.members, dam_ref, dam, dam_measures)
        dt_ref = reference("dam-mm", args.dt_h, args.ref_dt, args.t_end, args.members, "choose another --ref-dt")
        series = [point(ref_rung, "dam-mm", args.dt_h, dt, args.t_end, args.members, "dt") for dt in dts]
        log(f"dt study: errors and orders ({args.bootstrap} bootstrap replicates)")
        rows.extend(study_errors(dam, dam_measures, series, dt_ref, "dt", args.bootstrap,
                                 {**base, "study": "dt", "ref_h": args.dt_h, "ref_dt": args.ref_dt,
                                  "ref_members": args.members}))
        for r in rows:
            if r.get("study") == "reference" and r.get("h") == args.dt_h and r.get("dt") == args.ref_dt:
                r["study"] = "dt-reference"
        # still water: the reference and every rung along h
        still_ref = reference("still", args.still_ref_h, args.dt_per_h * args.still_ref_h, args.still_seconds,
                              args.still_ref_members, "choose a coarser --still-ref-h")
        along_h("still", still_rungs, still_hs, args.still_seconds, args.still_members, still_ref, still,
                still_measures)

    for r in rows:
        if r.get("study") == "reference":
            r["ref_members"] = args.ref_members if r["scene"] == "dam-mm" else args.still_ref_members
    csvfiles.write(args.csv, rows, FIELDS, extrasaction="ignore")
    log(f"wrote {args.csv} ({len(rows)} rows)")
    if args.readme:
        write_tables(args.readme, load(args.csv))


if __name__ == "__main__":
    main()
