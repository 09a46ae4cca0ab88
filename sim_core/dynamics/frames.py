"""Frames and attitude transforms.

Conventions (stated once, used everywhere):

* local NED axes (north, east, down); altitude = -down;
* body axes x forward, y right, z down, origin at the CG;
* Euler angles (phi, theta, psi) in 3-2-1 (yaw, pitch, roll) order;
* quaternions scalar first, ``q = (q0, q1, q2, q3)`` rotating NED-frame axes into body axes, so that
  :func:`dcm_body_from_quat` and :func:`dcm_body_from_ned` give the same matrix for one attitude.

``v_body = dcm_body_from_ned(phi, theta, psi) @ v_ned``.  References: Stevens, Lewis & Johnson,
*Aircraft Control and Simulation*, 3rd ed., 2016, sec. 1.3 (eq. 1.3-20 for the DCM) and sec. 1.8
(quaternions); Zipfel, *Modeling and Simulation of Aerospace Vehicle Dynamics*, 2nd ed., ch. 4.
"""

from __future__ import annotations

import math

import numpy as np

from sim_core.dynamics.jit import kernel


def dcm_body_from_ned(phi: float, theta: float, psi: float) -> np.ndarray:
    """Direction-cosine matrix taking NED components to body components (3-2-1 Euler).

    (Python, for set-up and tests; the kernel computes the same entries in :mod:`sim_core.dynamics.eom`.)"""
    cf, sf = math.cos(phi), math.sin(phi)
    ct, st = math.cos(theta), math.sin(theta)
    cp, sp = math.cos(psi), math.sin(psi)
    c = np.empty((3, 3))
    c[0, 0], c[0, 1], c[0, 2] = ct * cp, ct * sp, -st
    c[1, 0], c[1, 1], c[1, 2] = sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct
    c[2, 0], c[2, 1], c[2, 2] = cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct
    return c


def dcm_body_from_quat(q0: float, q1: float, q2: float, q3: float) -> np.ndarray:
    """Direction-cosine matrix taking NED components to body components, from a unit quaternion."""
    c = np.empty((3, 3))
    c[0, 0] = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    c[0, 1] = 2.0 * (q1 * q2 + q0 * q3)
    c[0, 2] = 2.0 * (q1 * q3 - q0 * q2)
    c[1, 0] = 2.0 * (q1 * q2 - q0 * q3)
    c[1, 1] = q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3
    c[1, 2] = 2.0 * (q2 * q3 + q0 * q1)
    c[2, 0] = 2.0 * (q1 * q3 + q0 * q2)
    c[2, 1] = 2.0 * (q2 * q3 - q0 * q1)
    c[2, 2] = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    return c


@kernel
def quat_from_euler(phi: float, theta: float, psi: float) -> tuple[float, float, float, float]:
    """Unit quaternion (scalar first) of a 3-2-1 Euler attitude."""
    cf, sf = math.cos(0.5 * phi), math.sin(0.5 * phi)
    ct, st = math.cos(0.5 * theta), math.sin(0.5 * theta)
    cp, sp = math.cos(0.5 * psi), math.sin(0.5 * psi)
    return (
        cf * ct * cp + sf * st * sp,
        sf * ct * cp - cf * st * sp,
        cf * st * cp + sf * ct * sp,
        cf * ct * sp - sf * st * cp,
    )


@kernel
def euler_from_dcm(c: np.ndarray) -> tuple[float, float, float]:
    """3-2-1 Euler angles ``(phi, theta, psi)`` of a body-from-NED DCM; psi in (-pi, pi].

    At theta = +/-90 deg (gimbal lock) phi and psi are not separable; phi is then reported as 0 and
    the whole heading-roll combination is put in psi.
    """
    s = -c[0, 2]
    s = min(1.0, max(-1.0, s))
    theta = math.asin(s)
    if abs(s) > 1.0 - 1e-12:
        return 0.0, theta, math.atan2(-c[1, 0], c[1, 1])
    return math.atan2(c[1, 2], c[2, 2]), theta, math.atan2(c[0, 1], c[0, 0])


@kernel
def euler_from_quat(q0: float, q1: float, q2: float, q3: float) -> tuple[float, float, float]:
    """3-2-1 Euler angles of a unit quaternion (the entries of :func:`dcm_body_from_quat` that
    :func:`euler_from_dcm` reads, without building the matrix)."""
    c01 = 2.0 * (q1 * q2 + q0 * q3)
    c00 = q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3
    s = min(1.0, max(-1.0, -2.0 * (q1 * q3 - q0 * q2)))
    theta = math.asin(s)
    if abs(s) > 1.0 - 1e-12:
        return 0.0, theta, math.atan2(-2.0 * (q1 * q2 - q0 * q3), q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3)
    c12 = 2.0 * (q2 * q3 + q0 * q1)
    c22 = q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3
    return math.atan2(c12, c22), theta, math.atan2(c01, c00)
