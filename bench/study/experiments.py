"""The dam-break experiments the validation studies compare with: (T, Z) pairs of the surge front Z = x_max / a
against T = t sqrt(2 g / a) (Martin & Moyce 1952, Koshizuka & Oka 1996), read by study.validation, study.wcsph and
plots/validation.py; and Buchner's (2002) wall pressures, data/buchner-2002/ (its README names the source)."""
import csv
import os

BUCHNER_DIR = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "data", "buchner-2002")


def buchner_points():
    """Buchner's sensors P1 and P2: two lists of (t sqrt(g/H), p / (rho g H)), in time order."""
    out = []
    for name in ("P1", "P2"):
        with open(os.path.join(BUCHNER_DIR, name + ".csv"), newline="") as f:
            out.append(sorted((float(r["time"]), float(r[name])) for r in csv.DictReader(f)))
    return out


MARTIN_MOYCE = [(0.832, 1.217), (1.219, 1.474), (1.997, 2.292), (2.547, 2.995), (3.345, 4.134),
                (4.034, 4.944), (4.418, 5.881), (5.091, 6.980), (5.685, 7.945), (6.306, 8.966)]
KOSHIZUKA_OKA = [(0, 1.000), (0.381, 1.111), (0.769, 1.252), (1.153, 1.505), (1.537, 1.892),
                 (1.935, 2.241), (2.323, 2.615), (2.719, 3.003), (3.096, 3.624)]
