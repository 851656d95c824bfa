"""The convergence study's runs: one simulator run (its observables, and for still water its final profile), an
ensemble of them at one point, and the dam-mm series on the common times."""
import math
import os

from study import cli, csvfiles, runner, validation
from study.convergence.measures import DAM_SERIES

log = cli.logger("convergence")


def run_member(build, rung, scene, h, dt, seconds, seed, threads, tmp, frame_dt):
    """One run; (member, None) or (None, why). member: the observables rows as floats, the final state (still),
    the --json summary."""
    steps_per_frame = max(1, round(frame_dt / dt))
    frames = math.ceil(seconds / (steps_per_frame * dt) - 1e-9) + 1
    obs = os.path.join(tmp, "obs.csv")
    final = os.path.join(tmp, "final.csv")
    args = ["--scene", scene, "-s", repr(h), "-t", repr(dt), "-f", str(steps_per_frame), "-F", str(frames),
            "--observables", obs, "--json"]
    if scene == "still":
        args += ["--final-state", final]
    if seed:
        args += ["--perturb", "1e-6", "--seed", str(seed)]
    if rung["parallel"]:
        args += ["--threads", str(threads)]
    try:
        stdout = runner.simulate(build, rung["exe"], args)
    except runner.RunFailed as e:  # the simulator's state check failed: a finding, not an error of the study
        return None, e.first_line(300)
    summary = runner.summary(stdout)
    rows = csvfiles.read(obs)
    series = {k: [float(r[k]) for r in rows] for k in ("t", "x_max") + DAM_SERIES}
    member = {"series": series, "rows": rows, "summary": summary, "seconds": float(rows[-1]["t"])}
    if scene == "still":
        member["still"] = validation.still_profile(h, rows, csvfiles.read(final))
    return member, None


def on_grid(member, grid):
    """The dam-mm series at the common times (linear between frames): front as Z = x_max / a."""
    ts = member["series"]["t"]
    out = {"front": [validation.interpolate(ts, member["series"]["x_max"], t) / validation.A for t in grid]}
    for k in DAM_SERIES:
        out[k] = [validation.interpolate(ts, member["series"][k], t) for t in grid]
    return out


def ensemble(build, rung, scene, h, dt, seconds, members, threads, tmp, study, frame_dt):
    """members runs at one point: {'members': [...], 'rows': [run rows], 'status': ok|failed: ...}."""
    got, rows = [], []
    for seed in range(members):
        log(f"{study}: {scene} {rung['label']} h = {h:g}, dt = {dt:.4g}, {seconds:g} s, member {seed + 1} of "
            f"{members}")
        load = os.getloadavg()[0]  # the machine's load as the run starts: a busy machine slows every figure
        member, why = run_member(build, rung, scene, h, dt, seconds, seed, threads, tmp, frame_dt)
        row = {"kind": "run", "load_1min": round(load, 2), "study": study, "scene": scene, "rung": rung["ident"],
               "precision": rung["precision"],
               "threads": threads if rung["parallel"] else 1, "h": h, "dt": dt, "seed": seed, "t_end": seconds,
               "status": "ok" if member else "failed: " + why}
        if member:
            s = member["summary"]
            row.update({"n": s["n"], "steps": s["steps"], "wall_s": round(s["wall_s"], 4),
                        "output_s": round(s["phases_s"]["output"], 4),
                        "s_per_sim_s": round(s["wall_s"] / member["seconds"], 5)})
            if scene == "still":
                row.update({"still_slope": round(member["still"]["slope_ratio"], 4),
                            "still_mean_abs_error": round(member["still"]["mean_abs_error"], 4)})
            else:
                row["front_Z_end"] = round(member["series"]["x_max"][-1] / validation.A, 5)
            got.append(member)
        rows.append(row)
        if not member:
            log(f"{study}: {rung['label']} h = {h:g} member {seed + 1} failed: {why}")
            break
    status = "ok" if len(got) == members else rows[-1]["status"]
    return {"members": got, "rows": rows, "status": status, "h": h, "dt": dt, "rung": rung, "scene": scene,
            # the cost: the fastest member, the one least slowed by whatever else the machine was running
            "s_per_sim_s": min(r["s_per_sim_s"] for r in rows if "s_per_sim_s" in r) if got else None,
            "wall_s": min(r["wall_s"] for r in rows if "wall_s" in r) if got else None,
            "n": got[0]["summary"]["n"] if got else None}
