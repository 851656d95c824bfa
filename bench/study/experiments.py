"""The dam-break experiments of SPEC section 9 that `make validation` compares with: (T, Z) pairs, the surge
front Z = x_max / a against T = t sqrt(2 g / a). Read by study.validation and plots/validation.py."""

MARTIN_MOYCE = [(0.832, 1.217), (1.219, 1.474), (1.997, 2.292), (2.547, 2.995), (3.345, 4.134),
                (4.034, 4.944), (4.418, 5.881), (5.091, 6.980), (5.685, 7.945), (6.306, 8.966)]
KOSHIZUKA_OKA = [(0, 1.000), (0.381, 1.111), (0.769, 1.252), (1.153, 1.505), (1.537, 1.892),
                 (1.935, 2.241), (2.323, 2.615), (2.719, 3.003), (3.096, 3.624)]
