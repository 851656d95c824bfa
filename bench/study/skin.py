"""The neighbour-list skin study (`make bench-skin`): one sph_bench JSON per skin value, each timing the list
rungs at one size, turned into a CSV and the skin table (marker skin-table) in the --readme pages.

    python3 -m study.skin results/skin_0.1.json results/skin_0.3.json ... --csv results/skin.csv --readme PAGE ...

A larger skin lists more pairs (longer lists, more gathers per step) and rebuilds less often; the table gives
the time per particle-step, the phases that move, list length and rebuild frequency for every skin.
"""
from study import cli, csvfiles, gbench
from study.pages import add_pages_argument, splice


def main():
    ap = cli.parser(__doc__)
    ap.add_argument("json", nargs="+")
    ap.add_argument("--csv", required=True)
    ap.add_argument("--name", default="skin", help="the table's marker name (default skin; make bench-skin-wcsph: "
                                                    "wcsph-skin)")
    add_pages_argument(ap)
    args = ap.parse_args()
    rows, ctx = [], {}
    for path in args.json:
        data = gbench.read(path, "skin")
        ctx = data.get("context", {})
        skin = float(ctx.get("skin", "nan"))
        for b in data.get("benchmarks", []):
            m = gbench.POINT.match(b["name"])  # one thread; the median, or the one repetition of a run without
            if not m or m["threads"] != "1" or m["stat"] not in (None, "median") or b.get("error_occurred"):
                continue
            rows.append({"rung": m["rung"], "skin": skin, "n": int(b["n"]),
                         "ns_per_particle_step": 1e9 / b["particle_steps_per_s"],
                         "lists_ms": 1e3 * b.get("s_per_step_lists", 0) + 1e3 * b.get("s_per_step_bin", 0),
                         "pairs_ms": 1e3 * (b.get("s_per_step_density", 0) + b.get("s_per_step_force", 0)),
                         "listed_per_particle": b.get("listed_per_particle", 0),
                         "rebuilds_per_step": b.get("rebuilds_per_step", 0),
                         "git_commit": ctx.get("git_commit", ""), "cpu": ctx.get("cpu_model", ""),
                         "one_thread_core": ctx.get("one_thread_core", ""), "date": ctx.get("date", "")})
    if not rows:
        raise SystemExit("no results in " + ", ".join(args.json))
    rows.sort(key=lambda r: (r["rung"], r["skin"]))
    csvfiles.write(args.csv, rows)
    print(f"wrote {args.csv}")
    lines = ["| rung | skin (x h) | ns per particle-step | sort + list build, ms/step | pair passes, ms/step | "
             "listed per particle | rebuilds per step |", "|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| `{r['rung']}` | {r['skin']:g} | {r['ns_per_particle_step']:.1f} | {r['lists_ms']:.3f} | "
                     f"{r['pairs_ms']:.3f} | {r['listed_per_particle']:.2f} | {r['rebuilds_per_step']:.3f} |")
    best = {}
    for r in rows:
        if r["rung"] not in best or r["ns_per_particle_step"] < best[r["rung"]]["ns_per_particle_step"]:
            best[r["rung"]] = r
    lines.append("")
    lines.append("Fastest skin in this run: " + ", ".join(f"`{k}` {v['skin']:g}" for k, v in best.items())
                 + f". n = {rows[0]['n']:,}, one thread on core {rows[0]['one_thread_core']}, medians; commit "
                 f"`{rows[0]['git_commit']}`, {rows[0]['date']}.")
    if args.readme:
        splice(args.readme, args.name, "\n".join(lines), "Neighbour-list skin (make bench-skin)", "study.skin")


if __name__ == "__main__":
    main()
