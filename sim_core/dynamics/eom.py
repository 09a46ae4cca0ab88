"""Rigid-body equations of motion over a flat, non-rotating Earth, with the full inertia tensor.

Derived here from Newton's and Euler's laws for a rigid body (Stevens, Lewis & Johnson, *Aircraft
Control and Simulation*, 3rd ed., 2016, sec. 1.7, eqs. 1.7-18 and 1.7-20; Etkin & Reid, *Dynamics
of Flight*, 3rd ed., sec. 4.7), not copied from a printed scalar form.  With body axes (x fwd, y
right, z down) at the CG, ``v = [u v w]`` the CG velocity relative to the Earth and ``omega = [p q
r]`` the body rates:

* translation: ``m (dv/dt + omega x v) = F + m g_b``, with ``g_b = C_bn [0 0 g]^T`` (so the gravity
  terms are ``-g sin(theta)``, ``g sin(phi) cos(theta)``, ``g cos(phi) cos(theta)``);
* rotation: ``J domega/dt + omega x (J omega + h) = M``, ``h`` the engines' rotor angular momentum
  and ``J`` the full tensor about the CG (Ixz, Ixy, Iyz included), solved with its inverse;
* attitude: 3-2-1 Euler-angle rates, or the quaternion ``dq/dt = 1/2 q (x) [0, omega]`` with a
  constraint-stabilising term ``k (1 - |q|^2) q`` (Stevens et al. eq. 1.8-19);
* navigation: ``d[n e d]/dt = C_bn^T v``; ``alt = -d``.

The air-relative velocity is ``v - C_bn wind_ned``, so a steady wind works through alpha, beta and
the airspeed.  Angle-of-attack-rate terms (CL_alphadot, Cm_alphadot) make the force depend on
d(alpha)/dt, which depends on the force; the dependence is linear, so it is solved exactly:
``alphadot = (u_a wdot_a - w_a udot_a) / (u_a^2 + w_a^2)`` with ``udot, wdot`` affine in alphadot.

:func:`derivatives` has no side effects beyond its output arrays (RK4 calls it four times a step).
"""

from __future__ import annotations

import math

import numpy as np

from sim_core.aircraft import aero as aero_mod
from sim_core.aircraft import propulsion
from sim_core.aircraft.mass import M_CG, M_J, M_JINV, M_MASS
from sim_core.aircraft.model import (
    A_ALPHA,
    A_ALPHADOT,
    A_BETA,
    A_FX,
    A_FY,
    A_FZ,
    A_MACH,
    A_PRESSURE,
    A_QBAR,
    A_RHO,
    A_SOUND,
    A_TAS,
    A_TEMP,
    A_WIND_D,
    A_WIND_E,
    A_WIND_N,
    S_AILERON,
    S_ELEVATOR,
    S_FLAP,
    S_RUDDER,
    KernelModel,
    Scratch,
)
from sim_core.dynamics.jit import kernel, kernel_function
from sim_core.dynamics.state import ATT, POS, P, Q, R, U, V, W
from sim_core.environment.atmosphere import standard_atmosphere
from sim_core.environment.vector import (
    E_ASYM_GAIN,
    E_ASYM_POS,
    E_GUST_P,
    E_GUST_Q,
    E_GUST_R,
    E_ISA_DEV,
    E_SURF_BIAS,
    E_SURF_GAIN,
    E_WIND_D,
    E_WIND_E,
    E_WIND_N,
    E_WIND_RATE,
    gravity,
)

V_MIN = 0.03  # m/s; below this airspeed the normalised rates use V_MIN (qbar -> 0 anyway)
QUAT_GAIN = 1.0  # 1/s, quaternion norm-constraint stabilisation gain


@kernel
def body_from_ned(x: np.ndarray, mode: int) -> tuple[float, ...]:
    """The nine entries of C_bn (NED -> body) for the state's attitude, then (sin phi, cos phi,
    cos theta) for the Euler kinematics (zeros in quaternion mode)."""
    if mode == 0:
        cf, sf = math.cos(x[ATT]), math.sin(x[ATT])
        ct, st = math.cos(x[ATT + 1]), math.sin(x[ATT + 1])
        cp, sp = math.cos(x[ATT + 2]), math.sin(x[ATT + 2])
        return (
            ct * cp, ct * sp, -st,
            sf * st * cp - cf * sp, sf * st * sp + cf * cp, sf * ct,
            cf * st * cp + sf * sp, cf * st * sp - sf * cp, cf * ct,
            sf, cf, ct,
        )  # fmt: skip
    q0, q1, q2, q3 = x[ATT], x[ATT + 1], x[ATT + 2], x[ATT + 3]
    n2 = q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3
    s = 1.0 / n2  # normalise on the fly: the DCM of q/|q|
    return (
        (q0 * q0 + q1 * q1 - q2 * q2 - q3 * q3) * s, 2.0 * (q1 * q2 + q0 * q3) * s, 2.0 * (q1 * q3 - q0 * q2) * s,
        2.0 * (q1 * q2 - q0 * q3) * s, (q0 * q0 - q1 * q1 + q2 * q2 - q3 * q3) * s, 2.0 * (q2 * q3 + q0 * q1) * s,
        2.0 * (q1 * q3 + q0 * q2) * s, 2.0 * (q2 * q3 - q0 * q1) * s, (q0 * q0 - q1 * q1 - q2 * q2 + q3 * q3) * s,
        0.0, 0.0, 0.0,
    )  # fmt: skip


def _derivatives(
    x: np.ndarray,
    mode: int,
    surf: np.ndarray,
    power: np.ndarray,
    running: np.ndarray,
    massp: np.ndarray,
    env: np.ndarray,
    model: KernelModel,
    scr: Scratch,
    xdot: np.ndarray,
) -> None:
    """State derivative ``xdot`` of ``x``; also fills ``scr.aux`` and ``scr.thrust``.

    Compiled once (:data:`derivatives`) and called by the Runge-Kutta step, the signals, the
    trim, the linearisation and the adaptive integrator."""
    u, v, w = x[U], x[V], x[W]
    p, q, r = x[P], x[Q], x[R]
    pos = POS + mode
    alt = x[pos + 2]
    c11, c12, c13, c21, c22, c23, c31, c32, c33, sf, cf, ct = body_from_ned(x, mode)

    # --- environment --------------------------------------------------------------------
    temp, pres, rho, sound, _mu = standard_atmosphere(alt, env[E_ISA_DEV])
    g = gravity(env, alt)
    wn, we, wd = env[E_WIND_N], env[E_WIND_E], env[E_WIND_D]
    wbx = c11 * wn + c12 * we + c13 * wd
    wby = c21 * wn + c22 * we + c23 * wd
    wbz = c31 * wn + c32 * we + c33 * wd
    ua, va, wa = u - wbx, v - wby, w - wbz
    vt2 = ua * ua + va * va + wa * wa
    vt = math.sqrt(vt2)
    alpha = math.atan2(wa, ua) if (ua != 0.0 or wa != 0.0) else 0.0
    beta = math.asin(min(1.0, max(-1.0, va / vt))) if vt > 0.0 else 0.0
    mach = vt / sound
    qbar = 0.5 * rho * vt2
    veff = max(vt, V_MIN)

    # --- aerodynamics at the moment reference point ------------------------------------
    am = model.aero
    av = scr.aero_var
    av[aero_mod.ALPHA] = alpha
    av[aero_mod.BETA] = beta
    av[aero_mod.ABS_BETA] = abs(beta)
    av[aero_mod.SIGN_BETA] = -1.0 if beta < 0.0 else 1.0
    av[aero_mod.PHAT] = (p - env[E_GUST_P]) * model.span / (2.0 * veff)
    av[aero_mod.QHAT] = (q - env[E_GUST_Q]) * model.mac / (2.0 * veff)
    av[aero_mod.RHAT] = (r - env[E_GUST_R]) * model.span / (2.0 * veff)
    av[aero_mod.ELEVATOR] = env[E_SURF_GAIN + S_ELEVATOR] * surf[S_ELEVATOR] + env[E_SURF_BIAS + S_ELEVATOR]
    av[aero_mod.AILERON] = env[E_SURF_GAIN + S_AILERON] * surf[S_AILERON] + env[E_SURF_BIAS + S_AILERON]
    av[aero_mod.RUDDER] = env[E_SURF_GAIN + S_RUDDER] * surf[S_RUDDER] + env[E_SURF_BIAS + S_RUDDER]
    av[aero_mod.FLAP] = env[E_SURF_GAIN + S_FLAP] * surf[S_FLAP] + env[E_SURF_BIAS + S_FLAP]
    av[aero_mod.MACH] = mach
    c = scr.coef
    cad = scr.coef_ad
    aero_mod.coefficients(am, av, scr.aero_idx, scr.aero_frac, c, cad)
    qs = qbar * model.wing_area
    ca, sa = math.cos(alpha), math.sin(alpha)
    cb, sb = math.cos(beta), math.sin(beta)
    # per unit alphadot (rad/s): coefficient per unit alphadot_hat times cbar / 2V
    ad_scale = model.mac / (2.0 * veff)
    fx, fy, fz, mx, my, mz = _to_body(am.force_axes, am.moment_axes, c, ca, sa, cb, sb)
    fadx = fady = fadz = madx = mady = madz = 0.0
    if am.has_alphadot:
        fadx, fady, fadz, madx, mady, madz = _to_body(am.force_axes, am.moment_axes, cad, ca, sa, cb, sb)
    fx, fy, fz = qs * fx, qs * fy, qs * fz
    # split (asymmetric) surfaces: sim_core.failures.catalogue derives the rolling-moment gains
    dcl = 0.0
    for ks in range(4):
        dcl += env[E_ASYM_GAIN + ks] * (env[E_ASYM_POS + ks] - surf[ks])
    mx, my, mz = qs * model.span * (mx + dcl), qs * model.mac * my, qs * model.span * mz
    k = qs * ad_scale
    fadx, fady, fadz = k * fadx, k * fady, k * fadz
    madx, mady, madz = k * model.span * madx, k * model.mac * mady, k * model.span * madz

    # --- transfer to the CG: M_cg = M_ref + (r_ref - r_cg) x F ---------------------------
    cgx, cgy, cgz = massp[M_CG], massp[M_CG + 1], massp[M_CG + 2]
    dx = model.moment_reference[0] - cgx
    dy = model.moment_reference[1] - cgy
    dz = model.moment_reference[2] - cgz
    mx += dy * fz - dz * fy
    my += dz * fx - dx * fz
    mz += dx * fy - dy * fx
    madx += dy * fadz - dz * fady
    mady += dz * fadx - dx * fadz
    madz += dx * fady - dy * fadx

    # --- engines: thrust along each axis at each position; rotor momentum --------------
    ep = model.engines
    hx = 0.0
    hy = 0.0
    hz = 0.0
    for i in range(ep.n):
        t = 0.0
        if running[i] > 0.0:
            # running < 1 is a partial power loss: the engine gives that fraction of its thrust
            t = min(running[i], 1.0) * propulsion.thrust(ep, i, power[i], alt, mach, scr.eng_var, scr.eng_idx, scr.eng_frac)
        scr.thrust[i] = t
        if running[i] <= 0.0 and ep.windmill_area[i] > 0.0:
            t = -qbar * ep.windmill_area[i]  # a dead engine windmills: drag = qbar * equivalent flat-plate area
        tx, ty, tz = t * ep.axis[i, 0], t * ep.axis[i, 1], t * ep.axis[i, 2]
        ex = ep.position[i, 0] - cgx
        ey = ep.position[i, 1] - cgy
        ez = ep.position[i, 2] - cgz
        fx += tx
        fy += ty
        fz += tz
        mx += ey * tz - ez * ty
        my += ez * tx - ex * tz
        mz += ex * ty - ey * tx
        h = ep.h_rotor[i] * running[i]
        hx += h * ep.axis[i, 0]
        hy += h * ep.axis[i, 1]
        hz += h * ep.axis[i, 2]

    # --- translational dynamics (alphadot solved exactly) ------------------------------
    m = massp[M_MASS]
    udot = fx / m + g * c13 + r * v - q * w
    vdot = fy / m + g * c23 + p * w - r * u
    wdot = fz / m + g * c33 + q * u - p * v
    alphadot = 0.0
    den = ua * ua + wa * wa
    if den > 1e-6 and (fadx != 0.0 or fadz != 0.0 or madx != 0.0 or mady != 0.0 or madz != 0.0):
        # d(v_air)/dt = dv/dt + omega x wind_b - C_bn dW/dt  (dW/dt: the wind's rate over the
        # last step, held over this one by the executive; zero for a steady wind)
        wrn, wre, wrd = env[E_WIND_RATE], env[E_WIND_RATE + 1], env[E_WIND_RATE + 2]
        cx = q * wbz - r * wby - (c11 * wrn + c12 * wre + c13 * wrd)
        cz = p * wby - q * wbx - (c31 * wrn + c32 * wre + c33 * wrd)
        ax, az = fadx / m, fadz / m
        num = ua * (wdot + cz) - wa * (udot + cx)
        alphadot = num / (den - (ua * az - wa * ax))
        udot += ax * alphadot
        vdot += fady / m * alphadot
        wdot += az * alphadot
        mx += madx * alphadot
        my += mady * alphadot
        mz += madz * alphadot
        fx += fadx * alphadot
        fy += fady * alphadot
        fz += fadz * alphadot
    xdot[U] = udot
    xdot[V] = vdot
    xdot[W] = wdot

    # --- rotational dynamics: J domega = M - omega x (J omega + h) ---------------------
    j = massp
    lx = j[M_J + 0] * p + j[M_J + 1] * q + j[M_J + 2] * r + hx
    ly = j[M_J + 3] * p + j[M_J + 4] * q + j[M_J + 5] * r + hy
    lz = j[M_J + 6] * p + j[M_J + 7] * q + j[M_J + 8] * r + hz
    rx = mx - (q * lz - r * ly)
    ry = my - (r * lx - p * lz)
    rz = mz - (p * ly - q * lx)
    xdot[P] = j[M_JINV + 0] * rx + j[M_JINV + 1] * ry + j[M_JINV + 2] * rz
    xdot[Q] = j[M_JINV + 3] * rx + j[M_JINV + 4] * ry + j[M_JINV + 5] * rz
    xdot[R] = j[M_JINV + 6] * rx + j[M_JINV + 7] * ry + j[M_JINV + 8] * rz

    # --- attitude kinematics -------------------------------------------------------------
    if mode == 0:
        qs_rc = q * sf + r * cf
        xdot[ATT] = p - qs_rc * c13 / ct  # tan(theta) = sin(theta) / cos(theta), sin(theta) = -c13
        xdot[ATT + 1] = q * cf - r * sf
        xdot[ATT + 2] = qs_rc / ct
    else:
        q0, q1, q2, q3 = x[ATT], x[ATT + 1], x[ATT + 2], x[ATT + 3]
        lam = QUAT_GAIN * (1.0 - (q0 * q0 + q1 * q1 + q2 * q2 + q3 * q3))
        xdot[ATT] = 0.5 * (-p * q1 - q * q2 - r * q3) + lam * q0
        xdot[ATT + 1] = 0.5 * (p * q0 + r * q2 - q * q3) + lam * q1
        xdot[ATT + 2] = 0.5 * (q * q0 - r * q1 + p * q3) + lam * q2
        xdot[ATT + 3] = 0.5 * (r * q0 + q * q1 - p * q2) + lam * q3

    # --- navigation ----------------------------------------------------------------------
    xdot[pos] = c11 * u + c21 * v + c31 * w
    xdot[pos + 1] = c12 * u + c22 * v + c32 * w
    xdot[pos + 2] = -(c13 * u + c23 * v + c33 * w)

    aux = scr.aux
    aux[A_ALPHA] = alpha
    aux[A_BETA] = beta
    aux[A_TAS] = vt
    aux[A_MACH] = mach
    aux[A_QBAR] = qbar
    aux[A_RHO] = rho
    aux[A_TEMP] = temp
    aux[A_PRESSURE] = pres
    aux[A_SOUND] = sound
    aux[A_FX] = fx
    aux[A_FY] = fy
    aux[A_FZ] = fz
    aux[A_ALPHADOT] = alphadot
    aux[A_WIND_N] = wn
    aux[A_WIND_E] = we
    aux[A_WIND_D] = wd


@kernel
def _to_body(force_axes: int, moment_axes: int, c: np.ndarray, ca: float, sa: float, cb: float, sb: float) -> tuple[float, ...]:
    """Coefficient vector -> body-axis force and moment coefficients.

    Stability axes are body axes turned by alpha about y: x_s = cos(a) x_b + sin(a) z_b,
    z_s = -sin(a) x_b + cos(a) z_b; drag acts along -x_s, lift along -z_s, side force along y_b.
    Wind axes turn the stability axes by beta about z_s: drag along -x_w (exactly against the
    relative wind), side force along y_w, lift along -z_w."""
    if force_axes == 0:
        fx, fy, fz = c[0], c[1], c[2]
    elif force_axes == 1:
        cd, cy, cl = c[0], c[1], c[2]
        fx = -cd * ca + cl * sa
        fy = cy
        fz = -cd * sa - cl * ca
    else:
        # wind axes: x_w = (ca cb, sb, sa cb), y_w = (-ca sb, cb, -sa sb), z_w = (-sa, 0, ca)
        cd, cc, cl = c[0], c[1], c[2]
        fx = -cd * ca * cb - cc * ca * sb + cl * sa
        fy = -cd * sb + cc * cb
        fz = -cd * sa * cb - cc * sa * sb - cl * ca
    if moment_axes == 0:
        mx, my, mz = c[3], c[4], c[5]
    else:
        mx = c[3] * ca - c[5] * sa
        my = c[4]
        mz = c[3] * sa + c[5] * ca
    return fx, fy, fz, mx, my, mz


derivatives = kernel_function(_derivatives)
