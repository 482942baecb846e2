"""Classical orbital elements to inertial Cartesian state (NumPy), for the checks that recompute relmc's results
independently of its C++ code."""
import numpy as np


def cartesian_from_elements(a, e, i, raan, argp, f, mu):
    """Position [m] and velocity [m/s] in the inertial frame from a [m], e, i, raan, argp, f [rad], mu [m^3/s^2]."""
    p = a * (1.0 - e * e)
    r = p / (1.0 + e * np.cos(f))
    r_pf = np.array([r * np.cos(f), r * np.sin(f), 0.0])
    v_pf = np.sqrt(mu / p) * np.array([-np.sin(f), e + np.cos(f), 0.0])
    cO, sO, ci, si, cw, sw = np.cos(raan), np.sin(raan), np.cos(i), np.sin(i), np.cos(argp), np.sin(argp)
    rot = np.array([[cO * cw - sO * sw * ci, -cO * sw - sO * cw * ci, sO * si],
                    [sO * cw + cO * sw * ci, -sO * sw + cO * cw * ci, -cO * si],
                    [sw * si, cw * si, ci]])
    return rot @ r_pf, rot @ v_pf
