"""What the convergence study measures and what its CSV holds: the observables and their targets as the tables
name them, the dam-mm time window and frame step, the error budgets, the CSV's columns."""
import math

from study import validation

TIME_SCALE = math.sqrt(2 * validation.G / validation.A)  # T = t sqrt(2 g / a)
FRONT_WINDOW = (0.8, 2.6)  # T over which the front is free (validation's window)
FRAME_DT = 0.0025  # seconds between the observables rows of dam-mm
BUDGETS = (0.20, 0.10, 0.05, 0.02, 0.01)

# (observable, target): what is measured, as the tables name it
MEASURES = [
    ("front", "experiment", "dam-mm front vs Martin & Moyce / Koshizuka & Oka"),
    ("front", "reference", "dam-mm front vs the reference"),
    ("com_x", "reference", "dam-mm centre of mass x vs the reference"),
    ("com_y", "reference", "dam-mm centre of mass y vs the reference"),
    ("kinetic_energy", "reference", "dam-mm kinetic energy vs the reference"),
    ("potential_energy", "reference", "dam-mm potential energy vs the reference"),
    ("still_slope", "experiment", "still: pressure slope vs hydrostatics"),
    ("still_slope", "reference", "still: pressure slope vs the reference"),
    ("still_profile", "experiment", "still: pressure profile vs hydrostatics"),
    ("still_profile", "reference", "still: pressure profile vs the reference"),
]
LABEL = {(o, t): text for o, t, text in MEASURES}
DAM_SERIES = ("com_x", "com_y", "kinetic_energy", "potential_energy")
FIELDS = ["kind", "study", "scene", "rung", "precision", "threads", "h", "dt", "seed", "members", "n", "steps",
          "t_end", "wall_s", "output_s", "s_per_sim_s", "load_1min", "status", "front_Z_end", "still_slope",
          "still_mean_abs_error", "observable", "target", "error", "error_lo", "error_hi", "noise_floor",
          "error_single_median", "error_single_max", "order", "order_se", "order_lo", "order_hi", "fit_log_c",
          "order_ref_corrected", "points", "above_floor", "hs", "verdict", "ref_rung", "ref_h", "ref_dt",
          "ref_members", "spacing_ratio", "commit", "dirty", "date", "cpu", "cores", "compiler", "host"]

