"""Son & Nomoto (1981) S175 container ship, 4-DoF manoeuvring coefficients.

Non-dimensional (primes implied), as tabulated in Fossen (1994), App. E.1.3, and in
``shared/data/s175_son_nomoto.md``. Masses/inertias are normalised by 1/2 rho L^3 (L^5),
forces by 1/2 rho L^2 U^2, moments by 1/2 rho L^3 U^2.
"""

from __future__ import annotations

__all__ = ["HULL", "K_COEF", "MASS", "N_COEF", "RUDDER_PROP", "X_COEF", "Y_COEF"]

# Main particulars (Table 2.1) and constants
HULL = {
    "L": 175.0, "B": 25.40, "d": 8.50, "nabla": 21222.0, "GM": 0.3, "KM": 10.39,
    "KB": 4.6154, "A_R": 33.0376, "Lambda": 1.8219, "D": 6.533, "rho": 1025.0, "g": 9.81,
    "tt": 0.175,
}

# Mass and inertia (2.1)-(2.4)
MASS = {
    "m": 0.00792, "m_x": 0.000238, "m_y": 0.007049, "I_x": 0.0000176, "J_x": 0.0000034,
    "I_z": 0.000456, "J_z": 0.000419, "alpha_y": 0.05, "l_x": 0.0313, "l_y": 0.0313,
    "x_G": 0.0,
}

# Surge (2.5)
X_COEF = {"uu": -0.0004226, "vr": -0.00311, "vv": -0.00386, "rr": 0.00020, "phiphi": -0.00020}

# Sway, roll, yaw (2.6)-(2.8): keys name the monomial
_TERMS = ("v", "r", "p", "phi", "vvv", "rrr", "vvr", "vrr", "vvphi", "vphiphi", "rrphi",
          "rphiphi")
Y_COEF = dict(zip(_TERMS, (-0.0116, 0.00242, 0.0, -0.000063, -0.109, 0.00177, 0.0214,
                           -0.0405, 0.04605, 0.00304, 0.009325, -0.001368), strict=True))
K_COEF = dict(zip(_TERMS, (0.0003026, -0.000063, -0.0000075, -0.000021, 0.002843,
                           -0.0000462, -0.000588, 0.0010565, -0.0012012, -0.0000793,
                           -0.000243, 0.00003569), strict=True))
N_COEF = dict(zip(_TERMS, (-0.0038545, -0.00222, 0.000213, -0.0001424, 0.001492, -0.00229,
                           -0.0424, 0.00156, -0.019058, -0.0053766, -0.0038592, 0.0024195),
                  strict=True))

# Rudder, propeller and hull-rudder interaction (2.9)-(2.16)
RUDDER_PROP = {
    "k": 0.631, "epsilon": 0.921, "x_R": -0.5, "w_p": 0.184, "tau": 1.09, "x_p": -0.526,
    "c_pv": 0.0, "c_pr": 0.0, "gamma": 0.088, "c_Rr": -0.156, "c_Rrrr": -0.275,
    "c_Rrrv": 1.96, "c_RX": 0.71, "a_H": 0.237, "z_R": 0.033, "x_H": -0.48,
}
